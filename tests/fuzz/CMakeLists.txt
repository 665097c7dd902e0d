# libFuzzer targets (clang only): `cmake --preset fuzz && cmake --build --preset fuzz`,
# then `.ci/fuzz` runs each for a bounded time. See tests/fuzz/README.md.
#
# The library and everything else is compiled with -fsanitize=fuzzer-no-link
# (coverage instrumentation, from the preset's CMAKE_CXX_FLAGS); only these
# binaries link libFuzzer's main with -fsanitize=fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SHADELAB_FUZZ needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

set(SHADELAB_FUZZERS fuzz_obj fuzz_scene_json fuzz_raster)
foreach(name IN LISTS SHADELAB_FUZZERS)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE shadelab::core shadelab_flags OpenMP::OpenMP_CXX)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)

  # Replay: the seed corpus plus every saved crasher, each input run once
  # (libFuzzer given files, not folders, runs them and exits).
  file(GLOB inputs CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*
       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(inputs)
    add_test(NAME Fuzz.${name}.ReplayCorpus COMMAND ${name} -rss_limit_mb=4096 -timeout=10 ${inputs})
    set_tests_properties(Fuzz.${name}.ReplayCorpus PROPERTIES TIMEOUT 300)
  endif()
endforeach()
