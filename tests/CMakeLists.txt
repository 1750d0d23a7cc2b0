include(Catch)

# The FMUs tests/fmi_test.cpp imports, written for the project (tests/fmus/).
add_subdirectory(fmus)

add_executable(blockflow_tests
  ${PROJECT_SOURCE_DIR}/examples/blocks/first_order_lag.cpp
  adaptive_test.cpp
  algebraic_constraint_test.cpp
  algebraic_loop_test.cpp
  analytic_jacobian_test.cpp
  blocks_test.cpp
  continuous_blocks_test.cpp
  custom_block_test.cpp
  discrete_blocks_test.cpp
  discontinuities_test.cpp
  docs_test.cpp
  engine_test.cpp
  error_control_test.cpp
  expression_blocks_test.cpp
  fmi_reference_test.cpp
  fmu_export_api_test.cpp
  fmi_test.cpp
  errors_test.cpp
  events_test.cpp
  from_file_test.cpp
  hostile_input_test.cpp
  jacobian_sparsity_test.cpp
  logic_blocks_test.cpp
  lookup_blocks_test.cpp
  hierarchy_test.cpp
  name_index_test.cpp
  linear_blocks_test.cpp
  loader_test.cpp
  main.cpp
  mechanical_test.cpp
  memory_discontinuities_test.cpp
  noise_blocks_test.cpp
  matrix_parameters_test.cpp
  examples_test.cpp
  metrics_test.cpp
  paper_test.cpp
  pid_test.cpp
  prefault_test.cpp
  plugin_host_test.cpp
  run_layout_test.cpp
  run_plan_test.cpp
  solver_test.cpp
  stepped_run_test.cpp
  source_blocks_test.cpp
  support.cpp
  transport_delay_test.cpp
  triggered_test.cpp
  cvode_test.cpp
  ivp_test.cpp
)
# The static engine (after the blocks, which need it): the tests reach functions
# libblockflow.so does not export.
target_link_libraries(blockflow_tests PRIVATE blockflow::blocks blockflow_core_static blockflow_twins
                      Catch2::Catch2)
# The run plan is the engine's own (core/src/plan), tested without running a model.
target_include_directories(blockflow_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# BLOCKFLOW_BINARY: the runner, whose `blockflow blocks` pages tests/docs_test.cpp reads.
# BLOCKFLOW_FMU_LIBRARY: the exported FMUs' binary, whose FMI functions
# tests/fmu_export_api_test.cpp calls.
add_dependencies(blockflow_tests blockflow_fmu)
target_compile_definitions(blockflow_tests PRIVATE
                           BLOCKFLOW_FMU_LIBRARY="$<TARGET_FILE:blockflow_fmu>")
target_compile_definitions(blockflow_tests PRIVATE BLOCKFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   BLOCKFLOW_BINARY="$<TARGET_FILE:blockflow>")
add_dependencies(blockflow_tests blockflow)
# The plugins tests/plugin_host_test.cpp loads (tests/plugins/).
target_compile_definitions(blockflow_tests PRIVATE
                           BLOCKFLOW_TEST_PLUGINS="${CMAKE_BINARY_DIR}/test_plugins")
add_dependencies(blockflow_tests c_boundary_plugin failing_open_plugin)
target_compile_definitions(blockflow_tests PRIVATE BLOCKFLOW_TEST_FMUS="${BLOCKFLOW_TEST_FMUS_DIR}")
add_dependencies(blockflow_tests test_fmus)
# fmi_test.cpp writes broken archives of its own (minizip's zip.h).
target_link_libraries(blockflow_tests PRIVATE PkgConfig::BLOCKFLOW_FMI)
# --warn NoTests: a name that reaches Catch mangled (CMake reads an unbalanced '[' in a
# test's name as the start of a bracket argument) matches nothing, which must fail.
catch_discover_tests(blockflow_tests EXTRA_ARGS --warn NoTests)

# The runner, as a user meets it: exit statuses, messages and output files.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:blockflow>
         ${PROJECT_SOURCE_DIR})

# What the runner says: error prefixes, options, validate, warnings, grid times.
add_test(NAME cli_messages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_messages_test.sh
         $<TARGET_FILE:blockflow> ${PROJECT_SOURCE_DIR})

# Plots, the diagram's picture, metrics and sweeps, through the runner.
add_test(NAME pictures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pictures_test.sh
         $<TARGET_FILE:blockflow> ${PROJECT_SOURCE_DIR})
if(BLOCKFLOW_MPI)
  # The same sweep threaded and over 3 MPI ranks gives the same CSV.
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec REQUIRED)
  add_test(NAME mpi_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh
           $<TARGET_FILE:blockflow> ${PROJECT_SOURCE_DIR} ${MPIEXEC_PROGRAM})
endif()

# Every shipped diagram validates against the format's schema. CONFIGURE_DEPENDS: a diagram
# added (say to examples/models/) is picked up by the next build, without rerunning cmake.
find_program(XMLLINT xmllint REQUIRED)
file(GLOB_RECURSE shipped_diagrams CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/diagrams/*.xml
     ${PROJECT_SOURCE_DIR}/examples/*.xml ${PROJECT_SOURCE_DIR}/tests/data/*.xml)
list(FILTER shipped_diagrams EXCLUDE REGEX "/invalid/")
foreach(diagram ${shipped_diagrams})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${diagram})
  add_test(NAME "schema: ${name}"
           COMMAND ${XMLLINT} --noout --schema ${PROJECT_SOURCE_DIR}/docs/diagram.xsd ${diagram})
endforeach()
add_test(NAME "schema rejects an unknown element"
         COMMAND ${XMLLINT} --noout --schema ${PROJECT_SOURCE_DIR}/docs/diagram.xsd
                 ${PROJECT_SOURCE_DIR}/tests/data/invalid/unknown_element.xml)
set_tests_properties("schema rejects an unknown element" PROPERTIES WILL_FAIL TRUE)

if(BLOCKFLOW_SANITIZE)
  # GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s <regex> (used by
  # Catch2) when sanitizers are on; our own code keeps the warning.
  target_compile_options(blockflow_tests PRIVATE -Wno-maybe-uninitialized)
endif()

# The fuzz targets, replaying their seeds and regressions.
add_subdirectory(fuzz)

# The plugin boundary, with the small plugins of tests/plugins/.
add_subdirectory(plugins)
add_test(NAME plugins COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh $<TARGET_FILE:blockflow>
         ${CMAKE_BINARY_DIR}/test_plugins)
# The same plugins built by clang over libstdc++ and libc++, and the C one by cc and clang.
# The FMU block against the Reference-FMUs of ../shared, when it is there (else skipped),
# built once into the cache directory (CI shares one between its builds).
set(BLOCKFLOW_REFERENCE_FMU_CACHE ${CMAKE_BINARY_DIR}/reference-fmus CACHE PATH
    "where tests/fmi_reference_test.sh builds the Reference-FMUs")
add_test(NAME reference_fmus
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fmi_reference_test.sh $<TARGET_FILE:blockflow_tests>
                 ${PROJECT_SOURCE_DIR} ${BLOCKFLOW_REFERENCE_FMU_CACHE})
set_tests_properties(reference_fmus PROPERTIES SKIP_RETURN_CODE 77)
# blockflow export-fmu: FMUs of the example and paper diagrams, imported back; and run by
# fmusim (../shared/fmusim, external: skipped without it).
add_test(NAME fmu_export
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fmu_export_test.sh $<TARGET_FILE:blockflow>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fmu_export)
add_test(NAME fmu_export_fmusim
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fmu_export_test.sh $<TARGET_FILE:blockflow>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fmu_export_fmusim --fmusim)
set_tests_properties(fmu_export_fmusim PROPERTIES SKIP_RETURN_CODE 77)
if(BLOCKFLOW_SANITIZE)
  # fmusim is not instrumented: the sanitizers' runtime must come first into it to load the
  # exported FMU's instrumented binary (its leaks are fmusim's; ours are checked by the
  # tests binary, which calls the same functions).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set_tests_properties(fmu_export_fmusim PROPERTIES ENVIRONMENT
                       "BLOCKFLOW_FMUSIM_PRELOAD=${asan_runtime}")
endif()
add_test(NAME plugin_compilers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_compilers_test.sh $<TARGET_FILE:blockflow>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_plugins)
set_tests_properties(plugin_compilers PROPERTIES SKIP_RETURN_CODE 77)  # no clang++

# libblockflow.so exports its public headers' declarations, and only those. The list is
# GCC's over libstdc++ (the names' std:: types are the standard library's).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME exported_symbols
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols_test.sh
                   $<TARGET_FILE:blockflow_core> ${PROJECT_SOURCE_DIR}/core/exported_symbols.txt)
endif()

# Install, then build examples/plugins/ out of tree against the installed package.
add_test(NAME install_and_build_example_plugin
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Soak: 10^7 steps of Figure 1 without memory growth. Label "soak": scripts/test leaves it
# out, .ci/run runs it.
add_executable(soak_test soak_test.cpp)
target_link_libraries(soak_test PRIVATE blockflow::blocks blockflow_core_static)
add_test(NAME soak COMMAND soak_test ${PROJECT_SOURCE_DIR}/diagrams/rbf_pid_lugre.xml 1e7)
set_tests_properties(soak PROPERTIES LABELS soak)
