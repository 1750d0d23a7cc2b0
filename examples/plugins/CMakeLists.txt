# An out-of-tree blockflow plugin: builds against an installed blockflow.
#
#   cmake -S examples/plugins -B build-plugin -DCMAKE_PREFIX_PATH=$HOME/.local
#   cmake --build build-plugin
#   blockflow run examples/plugins/coulomb_servo.xml --plugin build-plugin/friction_models.so
cmake_minimum_required(VERSION 3.25)
project(friction_models LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(blockflow 0.1 REQUIRED)

# MODULE: a library to dlopen(), not to link against. No "lib" prefix: the file is named
# after the plugin.
add_library(friction_models MODULE stribeck_friction.cpp)
set_target_properties(friction_models PROPERTIES PREFIX "")
target_link_libraries(friction_models PRIVATE blockflow::core)
