# A separate project that uses an installed shadelab, as a user would.
cmake_minimum_required(VERSION 3.25)
project(shadelab_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(shadelab REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE shadelab::core)
