# Out-of-tree blockflow plugins: build against an installed blockflow.
#
#   cmake -S examples/plugins -B build-plugin -DCMAKE_PREFIX_PATH=$HOME/.local
#   cmake --build build-plugin
#   blockflow run examples/plugins/coulomb_servo.xml --plugin build-plugin/friction_models.so
#   blockflow run examples/plugins/thermostat_room.xml --plugin build-plugin/thermostat.so
cmake_minimum_required(VERSION 3.25)
project(blockflow_example_plugins LANGUAGES C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# A plugin exports its entry point only (BF_PLUGIN_EXPORT marks it).
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

find_package(blockflow 0.1 REQUIRED)

# MODULE: a library to dlopen(), not to link against. No "lib" prefix: the file is named
# after the plugin. blockflow::plugin is headers only: a plugin links no blockflow library.
add_library(friction_models MODULE stribeck_friction.cpp)
add_library(thermostat MODULE thermostat.c)
foreach(plugin friction_models thermostat)
  set_target_properties(${plugin} PROPERTIES PREFIX "")
  target_link_libraries(${plugin} PRIVATE blockflow::plugin)
endforeach()
