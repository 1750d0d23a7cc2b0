cmake_minimum_required(VERSION 3.25)
project(blockflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(BLOCKFLOW_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(BLOCKFLOW_BUILD_TESTS "Build the test suite" ON)
option(BLOCKFLOW_FUZZ "Build the libFuzzer targets (clang; see scripts/fuzz)" OFF)
option(BLOCKFLOW_MPI "blockflow sweep runs over MPI ranks under mpirun (OpenMPI)" OFF)

include(GNUInstallDirs)
# The installed runner finds the installed core library next to it.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic)
if(BLOCKFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BLOCKFLOW_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BLOCKFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(EXPAT REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# SUNDIALS 6.4 (Debian's libsundials-dev) for the cvode solvers. By its libraries, not its
# CMake package, which asks for PETSc, hypre and MPI that blockflow does not use.
find_path(BLOCKFLOW_SUNDIALS_INCLUDE_DIR cvode/cvode.h)
if(NOT BLOCKFLOW_SUNDIALS_INCLUDE_DIR)
  message(FATAL_ERROR "SUNDIALS not found: run scripts/setup (it installs libsundials-dev)")
endif()
file(STRINGS ${BLOCKFLOW_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h _sundials_version
     REGEX "#define SUNDIALS_VERSION \"")
string(REGEX MATCH "[0-9]+\\.[0-9]+(\\.[0-9]+)?" BLOCKFLOW_SUNDIALS_VERSION "${_sundials_version}")
if(BLOCKFLOW_SUNDIALS_VERSION VERSION_LESS 6.4 OR NOT BLOCKFLOW_SUNDIALS_VERSION VERSION_LESS 7)
  message(FATAL_ERROR "SUNDIALS ${BLOCKFLOW_SUNDIALS_VERSION} found; blockflow needs 6.4 to 6.x")
endif()
set(BLOCKFLOW_SUNDIALS_LIBRARIES)
foreach(_library sundials_cvode sundials_ida sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense
                 sundials_sunmatrixsparse sundials_sunlinsolklu sundials_sunnonlinsolfixedpoint)
  find_library(_path_${_library} ${_library} REQUIRED)
  list(APPEND BLOCKFLOW_SUNDIALS_LIBRARIES ${_path_${_library}})
endforeach()
# KLU (SuiteSparse's sparse LU, libsuitesparse-dev), behind SUNDIALS' sunlinsol_klu.
find_path(BLOCKFLOW_KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
if(NOT BLOCKFLOW_KLU_INCLUDE_DIR)
  message(FATAL_ERROR "KLU not found: run scripts/setup (it installs libsuitesparse-dev)")
endif()
message(STATUS "SUNDIALS ${BLOCKFLOW_SUNDIALS_VERSION}: ${BLOCKFLOW_SUNDIALS_INCLUDE_DIR}")
# The FMU block: an FMU is a zip (minizip, over zlib) holding modelDescription.xml (tinyxml2).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BLOCKFLOW_FMI REQUIRED IMPORTED_TARGET minizip tinyxml2)

add_subdirectory(core)
add_subdirectory(blocks)
add_subdirectory(runner)
if(NOT BLOCKFLOW_FUZZ)
  add_subdirectory(bench)
endif()

# The package a plugin finds with find_package(blockflow): blockflow::core and the headers.
include(CMakePackageConfigHelpers)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/blockflow)
install(EXPORT blockflowTargets NAMESPACE blockflow:: DESTINATION ${config_dir})
configure_package_config_file(cmake/blockflowConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/blockflowConfig.cmake INSTALL_DESTINATION ${config_dir}
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/blockflowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/blockflowConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/blockflowConfigVersion.cmake
        DESTINATION ${config_dir})

if(BLOCKFLOW_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BLOCKFLOW_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
