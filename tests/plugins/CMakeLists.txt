# Small plugins, most of them broken on purpose, for the tests of the plugin boundary.
set(test_plugins good wrong_abi missing_entry duplicate_type throwing_register throwing_blocks
    marker)
foreach(name ${test_plugins})
  add_library(${name}_plugin MODULE ${name}_plugin.cpp)
  target_link_libraries(${name}_plugin PRIVATE blockflow::core)
  set_target_properties(${name}_plugin PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
endforeach()
