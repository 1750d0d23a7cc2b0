# The engine: knows no block type.
add_library(blockflow_core
  src/block.cpp
  src/compiler.cpp
  src/csv_writer.cpp
  src/execution_order.cpp
  src/expression.cpp
  src/flatten.cpp
  src/loader.cpp
  src/parameter_evaluation.cpp
  src/parameters.cpp
  src/registry.cpp
  src/sample_time.cpp
  src/simulator.cpp
  src/rosenbrock.cpp
  src/runge_kutta.cpp
  src/solver.cpp
  src/step_control.cpp
  src/text.cpp
)
add_library(blockflow::core ALIAS blockflow_core)
target_include_directories(blockflow_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(blockflow_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::graph tinyxml2::tinyxml2 muparser::muparser)
set_target_properties(blockflow_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
