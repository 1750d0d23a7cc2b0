# The command-line runner: build/bin/blockflow.
add_executable(blockflow
  blocks_command.cpp
  diagram_options.cpp
  export_fmu_command.cpp
  external_tools.cpp
  output_file.cpp
  graph_command.cpp
  main.cpp
  plot.cpp
  plot_command.cpp
  run_command.cpp
  sweep.cpp
  sweep_command.cpp
  validate_command.cpp
)
target_link_libraries(blockflow PRIVATE blockflow::core blockflow::blocks CLI11::CLI11 Boost::graph
                      PkgConfig::BLOCKFLOW_FMI)
# export-fmu packs the FMU's binary, found beside the runner or where it is installed.
add_dependencies(blockflow blockflow_fmu)
target_compile_definitions(blockflow PRIVATE BLOCKFLOW_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
# -DBLOCKFLOW_MPI=ON: `blockflow sweep` under mpirun spreads its runs over the ranks.
if(BLOCKFLOW_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(blockflow PRIVATE sweep_mpi.cpp)
  target_link_libraries(blockflow PRIVATE MPI::MPI_CXX)
  target_compile_definitions(blockflow PRIVATE BLOCKFLOW_WITH_MPI)
endif()
install(TARGETS blockflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
