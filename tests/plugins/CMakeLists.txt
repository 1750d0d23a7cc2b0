# Small plugins, most of them broken on purpose, for the tests of the plugin boundary: C++
# ones over blockflow/plugin.h, C99 ones over blockflow/plugin_abi.h. Both compile against
# blockflow::plugin (headers) and link no blockflow library.
enable_language(C)
set(cxx_plugins good wrong_abi missing_entry former_interface duplicate_type throwing_register
    throwing_blocks marker lag)
set(c_plugins c_boundary null_output failing_open tiny_descriptor)
foreach(name ${cxx_plugins} ${c_plugins})
  if(name IN_LIST c_plugins)
    add_library(${name}_plugin MODULE ${name}_plugin.c)
    set_target_properties(${name}_plugin PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                     C_EXTENSIONS OFF)
  else()
    add_library(${name}_plugin MODULE ${name}_plugin.cpp)
  endif()
  target_link_libraries(${name}_plugin PRIVATE blockflow::plugin)
  set_target_properties(${name}_plugin PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
endforeach()
# The examples of examples/plugins/, as a user builds them.
add_library(thermostat_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/plugins/thermostat.c)
set_target_properties(thermostat_plugin PROPERTIES OUTPUT_NAME thermostat C_STANDARD 99
                      C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_library(friction_models_plugin MODULE
            ${PROJECT_SOURCE_DIR}/examples/plugins/stribeck_friction.cpp)
set_target_properties(friction_models_plugin PROPERTIES OUTPUT_NAME friction_models)
foreach(target thermostat_plugin friction_models_plugin)
  target_link_libraries(${target} PRIVATE blockflow::plugin)
  set_target_properties(${target} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
endforeach()
