# Test FMUs for blockflow's FMU import, written for the project: each model's C source is
# compiled for FMI 2.0 or 3.0 and packed with its modelDescription as NAME.fmu in this build
# directory, with broken variants for the import's error tests. The target `test_fmus` builds
# them all; each FMU also has its own target NAME_fmu, whose property FMU_FILE is its path.
enable_language(C)

# The platform folder of binaries/ for the machine built on (FMI 2.0: linux64, FMI 3.0:
# x86_64-linux).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_fmu_arch x86_64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_fmu_arch aarch64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(i[3-6]86|x86)$")
  set(_fmu_arch x86)
else()
  set(_fmu_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()
if(WIN32)
  set(_fmi2_system win)
  set(_fmi3_system windows)
elseif(APPLE)
  set(_fmi2_system darwin)
  set(_fmi3_system darwin)
else()
  set(_fmi2_system linux)
  set(_fmi3_system linux)
endif()
math(EXPR _fmu_bits "${CMAKE_SIZEOF_VOID_P} * 8")
set(BLOCKFLOW_FMI2_PLATFORM ${_fmi2_system}${_fmu_bits})
set(BLOCKFLOW_FMI3_PLATFORM ${_fmu_arch}-${_fmi3_system})

add_custom_target(test_fmus)

# blockflow_test_fmu(NAME VERSION SOURCE XML [BAD_GUID] [NO_BINARY] [CS_ONLY] [ONCE])
# Builds SOURCE (with fmu_common.c) for FMI VERSION (2 or 3) as the shared library the
# modelDescription XML names (its modelIdentifier), with the guid / instantiationToken that XML
# holds, and packs both as ${CMAKE_CURRENT_BINARY_DIR}/NAME.fmu. The variants change what is
# packed, never the binary: BAD_GUID packs a modelDescription whose guid / token is not the
# binary's, NO_BINARY packs no binaries/ folder, CS_ONLY packs a modelDescription without
# <ModelExchange>, ONCE one whose <CoSimulation> can be instantiated only once per process.
function(blockflow_test_fmu NAME VERSION SOURCE XML)
  cmake_parse_arguments(PARSE_ARGV 4 arg "BAD_GUID;NO_BINARY;CS_ONLY;ONCE" "" "")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "blockflow_test_fmu(${NAME}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(VERSION STREQUAL "2")
    set(token_attribute guid)
    set(platform ${BLOCKFLOW_FMI2_PLATFORM})
  elseif(VERSION STREQUAL "3")
    set(token_attribute instantiationToken)
    set(platform ${BLOCKFLOW_FMI3_PLATFORM})
  else()
    message(FATAL_ERROR "blockflow_test_fmu(${NAME}): VERSION must be 2 or 3, not ${VERSION}")
  endif()

  # The modelDescription is the one source of the token and the identifier: re-run CMake when
  # it changes.
  cmake_path(ABSOLUTE_PATH XML BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} OUTPUT_VARIABLE xml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${xml})
  file(READ ${xml} description)
  if(NOT description MATCHES "${token_attribute}=\"([^\"]+)\"")
    message(FATAL_ERROR "blockflow_test_fmu(${NAME}): no ${token_attribute} in ${xml}")
  endif()
  set(token "${CMAKE_MATCH_1}")
  if(NOT description MATCHES "modelIdentifier=\"([A-Za-z_][A-Za-z0-9_]*)\"")
    message(FATAL_ERROR "blockflow_test_fmu(${NAME}): no modelIdentifier in ${xml}")
  endif()
  set(identifier "${CMAKE_MATCH_1}")

  set(packed_xml ${xml})
  if(arg_BAD_GUID OR arg_CS_ONLY OR arg_ONCE)
    if(arg_BAD_GUID)
      string(REPLACE "${token_attribute}=\"${token}\""
                     "${token_attribute}=\"{00000000-0000-0000-0000-000000000000}\"" description
                     "${description}")
    endif()
    if(arg_ONCE)
      string(REPLACE "<CoSimulation" "<CoSimulation canBeInstantiatedOnlyOncePerProcess=\"true\""
                     description "${description}")
    endif()
    if(arg_CS_ONLY)
      string(REGEX REPLACE "[ \t]*<ModelExchange[^>]*/>[ \t]*\n?" "" description "${description}")
    endif()
    # Written through configure_file so that an unchanged variant keeps its time stamp.
    set(packed_xml ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.modelDescription.xml)
    file(WRITE ${packed_xml}.in "${description}")
    configure_file(${packed_xml}.in ${packed_xml} COPYONLY)
  endif()

  set(stage ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.contents)
  set(fmu ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.fmu)
  set(pack_commands
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage} ${fmu}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}
      COMMAND ${CMAKE_COMMAND} -E copy ${packed_xml} ${stage}/modelDescription.xml)
  set(contents modelDescription.xml)
  set(depends ${packed_xml})

  if(NOT arg_NO_BINARY)
    set(binary ${NAME}_binary)
    add_library(${binary} MODULE ${SOURCE} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fmu_common.c)
    target_compile_definitions(${binary} PRIVATE FMI_VERSION=${VERSION} "MODEL_GUID=\"${token}\"")
    # Each library in its own folder: all of a model's share one file name.
    set_target_properties(${binary} PROPERTIES
      PREFIX "" OUTPUT_NAME ${identifier} SUFFIX ${CMAKE_SHARED_LIBRARY_SUFFIX}
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.lib
      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
      C_VISIBILITY_PRESET hidden) # fmi_api.h exports the FMI functions
    if(UNIX AND NOT APPLE)
      target_link_libraries(${binary} PRIVATE m)
    endif()
    list(APPEND pack_commands
         COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/${platform}
         COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${binary}> ${stage}/binaries/${platform}/)
    list(APPEND contents binaries)
    list(APPEND depends ${binary}) # the target: rebuilt first, and repacked when it changes
  endif()

  add_custom_command(
    OUTPUT ${fmu}
    ${pack_commands}
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${fmu} --format=zip
            ${contents}
    DEPENDS ${depends}
    COMMENT "Packing test FMU ${NAME}.fmu"
    VERBATIM)
  add_custom_target(${NAME}_fmu DEPENDS ${fmu})
  set_target_properties(${NAME}_fmu PROPERTIES FMU_FILE ${fmu})
  add_dependencies(test_fmus ${NAME}_fmu)
endfunction()

blockflow_test_fmu(TestLag2 2 test_lag.c TestLag.fmi2.xml)
blockflow_test_fmu(TestLag3 3 test_lag.c TestLag.fmi3.xml)
blockflow_test_fmu(TestBall2 2 test_ball.c TestBall.fmi2.xml)
blockflow_test_fmu(TestBall3 3 test_ball.c TestBall.fmi3.xml)
# For the import's error tests.
blockflow_test_fmu(TestLag2_badguid 2 test_lag.c TestLag.fmi2.xml BAD_GUID)
blockflow_test_fmu(TestLag3_nobinary 3 test_lag.c TestLag.fmi3.xml NO_BINARY)
blockflow_test_fmu(TestLag2_csonly 2 test_lag.c TestLag.fmi2.xml CS_ONLY)
blockflow_test_fmu(TestLag3_once 3 test_lag.c TestLag.fmi3.xml ONCE)

# Where the .fmu files are, for the tests that load them.
set(BLOCKFLOW_TEST_FMUS_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
