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

# The llvmpipe reference columns of bench_table and bench_depth: Mesa's
# OSMesa (Debian libosmesa6-dev, optional, bench only). Without it both
# print "llvmpipe: not built".
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  add_library(shadelab_gl_reference STATIC gl_reference.cpp)
  target_include_directories(shadelab_gl_reference PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(shadelab_gl_reference PUBLIC shadelab::core shadelab_flags PkgConfig::OSMESA)
  target_compile_definitions(shadelab_gl_reference PUBLIC SHADELAB_HAVE_OSMESA=1)
  foreach(target bench_table bench_depth)
    target_link_libraries(${target} PRIVATE shadelab_gl_reference)
  endforeach()
else()
  message(STATUS "OSMesa not found (apt install libosmesa6-dev): bench_table/bench_depth print no llvmpipe columns")
endif()
shadelab_bench(bench_golden golden.cpp)
shadelab_bench(bench_obj_load obj_load.cpp)
target_link_libraries(bench_obj_load PRIVATE tinyobjloader::tinyobjloader)
add_executable(scaling_probe scaling_probe.cpp)  # needs nothing of shadelab
target_link_libraries(scaling_probe PRIVATE shadelab_flags OpenMP::OpenMP_CXX)
