# The built-in block library: one header/source pair per family.
add_library(blockflow_blocks
  adaptive.cpp
  algebraic.cpp
  choice.cpp
  arithmetic.cpp
  continuous.cpp
  discontinuities.cpp
  discrete.cpp
  elementwise.cpp
  events.cpp
  expression_blocks.cpp
  expression_derivatives.cpp
  fmi/export/exported_description.cpp
  fmi/export/exported_model.cpp
  fmi/fmu_archive.cpp
  fmi/fmu_block.cpp
  fmi/fmu_instance.cpp
  fmi/model_description.cpp
  from_file.cpp
  library.cpp
  linear.cpp
  logic.cpp
  lookup.cpp
  mechanical.cpp
  memory_discontinuities.cpp
  noise.cpp
  pid.cpp
  routing.cpp
  sources.cpp
  state_initial.cpp
  transport_delay.cpp
  waveforms.cpp
)
add_library(blockflow::blocks ALIAS blockflow_blocks)
target_include_directories(blockflow_blocks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# muParser: the expression blocks (Fcn, ODE) compile their own expressions.
# The engine's headers only: a program links the block library with one of the engine's
# two libraries (core/CMakeLists.txt), the runner the shared one, the tests the static one.
target_link_libraries(blockflow_blocks PUBLIC blockflow_core_api PRIVATE muparser::muparser
                      PkgConfig::BLOCKFLOW_FMI ${CMAKE_DL_LIBS})
set_target_properties(blockflow_blocks PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The random sources promise the same numbers on every platform: each operation of theirs one
# IEEE-754 rounding, never fused into an FMA (GCC contracts by default where FMA exists).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(noise.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()

# The binary of the FMUs `blockflow export-fmu` writes: the engine, the built-in blocks and
# the FMI functions in one shared library that exports those functions only (no dependency
# on an installed blockflow).
add_library(blockflow_fmu SHARED fmi/export/exported_instance.cpp fmi/export/fmi2_export.cpp
            fmi/export/fmi3_export.cpp)
target_link_libraries(blockflow_fmu PRIVATE blockflow_blocks blockflow_core_static)
target_link_options(blockflow_fmu PRIVATE
                    "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmi/export/fmu_export.map")
set_target_properties(blockflow_fmu PROPERTIES LINK_DEPENDS
                      ${CMAKE_CURRENT_SOURCE_DIR}/fmi/export/fmu_export.map)
install(TARGETS blockflow_fmu LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/blockflow)
