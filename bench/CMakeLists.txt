# Benchmarks (never run as tests): Google Benchmark microbenchmarks of the
# pipeline kernels, the issue-5 table runner, a single-frame driver for
# profilers and the bit-exactness hash tool.
find_package(benchmark)  # Debian: libbenchmark-dev

function(shadelab_bench name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE shadelab::core shadelab_flags OpenMP::OpenMP_CXX)
  target_compile_definitions(${name} PRIVATE SHADELAB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
endfunction()

if(benchmark_FOUND)
  shadelab_bench(shadelab_microbench microbench.cpp)
  target_link_libraries(shadelab_microbench PRIVATE benchmark::benchmark)
else()
  message(STATUS "Google Benchmark not found (apt install libbenchmark-dev): skipping shadelab_microbench")
endif()
shadelab_bench(bench_table bench_table.cpp)
shadelab_bench(bench_frame bench_frame.cpp)
shadelab_bench(bench_depth bench_depth.cpp)
shadelab_bench(bench_golden golden.cpp)
shadelab_bench(bench_obj_load obj_load.cpp)
target_link_libraries(bench_obj_load PRIVATE tinyobjloader::tinyobjloader)
add_executable(scaling_probe scaling_probe.cpp)  # needs nothing of shadelab
target_link_libraries(scaling_probe PRIVATE shadelab_flags OpenMP::OpenMP_CXX)
