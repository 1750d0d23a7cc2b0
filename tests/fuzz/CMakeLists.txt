# Fuzz targets. With -DBLOCKFLOW_FUZZ=ON (clang): libFuzzer binaries, run by scripts/fuzz.
# In every build: the same targets with a replay driver, so ctest feeds them the seeds (the
# shipped diagrams) and every input kept in regressions/.
foreach(target diagram expression)
  if(BLOCKFLOW_FUZZ)
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp replay_main.cpp)
  endif()
  target_link_libraries(${target}_fuzzer PRIVATE blockflow::core blockflow::blocks)
  # Subsystem files named by a fuzzed diagram resolve as if it were in diagrams/.
  target_compile_definitions(${target}_fuzzer PRIVATE
                             BLOCKFLOW_FUZZ_FILE="${PROJECT_SOURCE_DIR}/diagrams/fuzz.xml")
endforeach()

if(NOT BLOCKFLOW_FUZZ)
  add_test(NAME "fuzz regressions: diagram"
           COMMAND diagram_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/regressions/diagram
                   ${PROJECT_SOURCE_DIR}/diagrams ${PROJECT_SOURCE_DIR}/tests/data)
  add_test(NAME "fuzz regressions: expression"
           COMMAND expression_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/regressions/expression
                   ${CMAKE_CURRENT_SOURCE_DIR}/seeds/expression)
endif()
