# The engine: knows no block type. Compiled once, into a shared library (libblockflow.so,
# what the runner and a program embedding blockflow link) and a static one (the tests',
# which reach the engine's own functions). Built with hidden visibility: libblockflow.so
# exports the declarations of the public headers only (blockflow/export.h), listed in
# exported_symbols.txt, which a test compares.
add_library(blockflow_core_objects OBJECT
  src/block.cpp
  src/block_arena.cpp
  src/compiler.cpp
  src/cvode_solver.cpp
  src/csv_writer.cpp
  src/log_sink.cpp
  src/metrics.cpp
  src/algebraic_loop_solver.cpp
  src/algebraic_loops.cpp
  src/dependence.cpp
  src/execution_order.cpp
  src/ida_solver.cpp
  src/analytic_jacobian.cpp
  src/jacobian_sparsity.cpp
  src/expression.cpp
  src/flatten.cpp
  src/loader.cpp
  src/parameter_evaluation.cpp
  src/parameters.cpp
  src/plugin_host.cpp
  src/plugin_loader.cpp
  src/registry.cpp
  src/sample_time.cpp
  src/simulation_settings.cpp
  src/plan/run_plan.cpp
  src/plan/stage_parts.cpp
  src/run/executor.cpp
  src/run/faults.cpp
  src/run/inside_step.cpp
  src/run/conditional.cpp
  src/run/simulation.cpp
  src/rosenbrock.cpp
  src/runge_kutta.cpp
  src/solver.cpp
  src/step_control.cpp
  src/text.cpp
  src/error.cpp
  src/double_to_chars.cpp
)
set_target_properties(blockflow_core_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# Calls inside the library bind inside it, as in a static one: no interposition to allow
# for, so the compiler may inline across the engine's own functions.
target_compile_options(blockflow_core_objects PRIVATE -fno-semantic-interposition)
# The engine's own headers (plan/, run/) by their folder.
target_include_directories(blockflow_core_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(blockflow_core_objects SYSTEM PRIVATE
  ${BLOCKFLOW_SUNDIALS_INCLUDE_DIR} ${BLOCKFLOW_KLU_INCLUDE_DIR})

# The public headers, for what links one of the two libraries or is linked into a program
# that does (the built-in blocks).
add_library(blockflow_core_api INTERFACE)
target_include_directories(blockflow_core_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(blockflow_core_api INTERFACE Eigen3::Eigen)
set_target_properties(blockflow_core_api PROPERTIES EXPORT_NAME core_headers)
target_link_libraries(blockflow_core_objects PUBLIC blockflow_core_api
  PRIVATE Boost::graph EXPAT::EXPAT muparser::muparser)

set(engine_libraries Boost::graph EXPAT::EXPAT muparser::muparser Threads::Threads
    ${CMAKE_DL_LIBS} ${BLOCKFLOW_SUNDIALS_LIBRARIES})
add_library(blockflow_core SHARED $<TARGET_OBJECTS:blockflow_core_objects>)
add_library(blockflow::core ALIAS blockflow_core)
target_link_libraries(blockflow_core PUBLIC blockflow_core_api PRIVATE ${engine_libraries})
set_target_properties(blockflow_core PROPERTIES
  OUTPUT_NAME blockflow
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
add_library(blockflow_core_static STATIC $<TARGET_OBJECTS:blockflow_core_objects>)
target_link_libraries(blockflow_core_static PUBLIC blockflow_core_api ${engine_libraries})

install(TARGETS blockflow_core blockflow_core_api EXPORT blockflowTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# What a plugin compiles against: blockflow/plugin.h (C++, over Eigen) or
# blockflow/plugin_abi.h (C). Headers only: a plugin links no blockflow library, and so
# depends on none of its layout (docs/plugins.md).
add_library(blockflow_plugin INTERFACE)
add_library(blockflow::plugin ALIAS blockflow_plugin)
target_include_directories(blockflow_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(blockflow_plugin INTERFACE Eigen3::Eigen)
set_target_properties(blockflow_plugin PROPERTIES EXPORT_NAME plugin)
install(TARGETS blockflow_plugin EXPORT blockflowTargets)
install(DIRECTORY include/blockflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
