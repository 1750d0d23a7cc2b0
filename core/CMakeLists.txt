# The engine: knows no block type. A shared library, so that the runner, the built-in blocks
# and every plugin loaded at run time share one copy of it.
add_library(blockflow_core SHARED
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
add_library(blockflow::core ALIAS blockflow_core)
target_include_directories(blockflow_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The engine's own headers (plan/, run/) by their folder.
target_include_directories(blockflow_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(blockflow_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::graph EXPAT::EXPAT muparser::muparser Threads::Threads ${CMAKE_DL_LIBS}
          ${BLOCKFLOW_SUNDIALS_LIBRARIES})
target_include_directories(blockflow_core SYSTEM PRIVATE ${BLOCKFLOW_SUNDIALS_INCLUDE_DIR}
                                                        ${BLOCKFLOW_KLU_INCLUDE_DIR})
set_target_properties(blockflow_core PROPERTIES
  OUTPUT_NAME blockflow
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Calls inside the library bind inside it, as in a static one: no interposition to allow
# for, so the compiler may inline across the engine's own functions.
target_compile_options(blockflow_core PRIVATE -fno-semantic-interposition)

install(TARGETS blockflow_core EXPORT blockflowTargets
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
