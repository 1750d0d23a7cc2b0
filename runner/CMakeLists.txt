# The command-line runner: build/bin/blockflow.
add_executable(blockflow
  blocks_command.cpp
  diagram_options.cpp
  external_tools.cpp
  graph_command.cpp
  main.cpp
  plot.cpp
  plot_command.cpp
  run_command.cpp
  validate_command.cpp
)
target_link_libraries(blockflow PRIVATE blockflow::core blockflow::blocks CLI11::CLI11 Boost::graph)
install(TARGETS blockflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
