cmake_minimum_required(VERSION 3.25)
project(shadelab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "CPU software rasterizer for comparing flat, Gouraud and Phong shading")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHADELAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHADELAB_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(SHADELAB_NATIVE "Compile for this machine's CPU (-march=native) instead of baseline x86-64" OFF)
option(SHADELAB_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(SHADELAB_BUILD_PYTHON "Build the Python module (when pybind11, python3-dev and numpy are found)" ON)

include(GNUInstallDirs)

# Dependencies: all from Debian packages, found, never downloaded.
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(meshoptimizer REQUIRED)  # levels of detail (Debian libmeshoptimizer-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Reproducible floating point: no fast-math, no FMA contraction (so SSE2, AVX2
# and AVX-512 builds round identically). The two -fno flags only drop errno
# and trap semantics, which lets the compiler vectorize sqrt and selects; they
# change no result.
add_library(shadelab_flags INTERFACE)
target_compile_options(shadelab_flags INTERFACE
  -Wall -Wextra -ffp-contract=off -fno-math-errno -fno-trapping-math)
if(SHADELAB_NATIVE)
  target_compile_options(shadelab_flags INTERFACE -march=native)
endif()

add_subdirectory(src)

if(SHADELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SHADELAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SHADELAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
