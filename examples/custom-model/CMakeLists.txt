# An illumination model outside shadelab's tree, built against an installed
# shadelab (find_package), two ways:
#   minnaert_demo                    a program with the model compiled in
#   libshadelab-model-minnaert.so    a plugin: shadelab --plugin ... --lighting minnaert
cmake_minimum_required(VERSION 3.25)
project(shadelab_custom_model LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(shadelab REQUIRED)

add_executable(minnaert_demo main.cpp minnaert.cpp)
target_link_libraries(minnaert_demo PRIVATE shadelab::core)

# The plugin links only the model headers: the rest of shadelab comes from
# the program that loads it (the shadelab CLI exports its symbols).
add_library(shadelab-model-minnaert MODULE minnaert.cpp)
set_target_properties(shadelab-model-minnaert PROPERTIES PREFIX "lib")
target_link_libraries(shadelab-model-minnaert PRIVATE shadelab::model_api)
