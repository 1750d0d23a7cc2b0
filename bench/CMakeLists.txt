# Hand-written twins of the shipped diagrams (plain C++, no engine): the tests check the
# engine against them; the benchmarks time the engine against them.
add_library(blockflow_twins paper_twins.cpp)
target_include_directories(blockflow_twins PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Benchmarks (run by scripts/bench, not by ctest: wall times have no place in tests).
add_executable(solvers_bench solvers_bench.cpp)
target_link_libraries(solvers_bench PRIVATE blockflow::core blockflow::blocks)
target_compile_definitions(solvers_bench PRIVATE BLOCKFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(engine_bench engine_bench.cpp)
# fmt: `engine_bench w4-format` times its shortest round trip against double_to_chars.
find_package(fmt 9 REQUIRED)
target_link_libraries(engine_bench PRIVATE blockflow::core blockflow::blocks blockflow_twins fmt::fmt)
target_compile_definitions(engine_bench PRIVATE BLOCKFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ivp_bench ivp_bench.cpp)
target_link_libraries(ivp_bench PRIVATE blockflow::core blockflow::blocks)
