find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary; every tests/test_*.cpp is a part of it.
file(GLOB SHADELAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(shadelab_tests ${SHADELAB_TEST_SOURCES})
target_include_directories(shadelab_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_tests PRIVATE shadelab::core shadelab_serve shadelab_cli_flags shadelab_flags GTest::gtest_main
                      tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json PkgConfig::STB OpenMP::OpenMP_CXX)
target_compile_definitions(shadelab_tests PRIVATE
  SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHADELAB_SHARED_MODELS="${PROJECT_SOURCE_DIR}/../shared/models"
  SHADELAB_CLI="$<TARGET_FILE:shadelab>")
add_dependencies(shadelab_tests shadelab)

# Plugins the tests load: the example's Minnaert model (so every registry
# test covers an out-of-tree model too), one claiming another shadelab
# version, and a shared object that is no plugin. The test binary exports
# shadelab's symbols to them, as the CLI does.
add_library(shadelab-model-minnaert MODULE ${PROJECT_SOURCE_DIR}/examples/custom-model/minnaert.cpp)
add_library(shadelab_test_other_version MODULE plugins/other_version.cpp)
add_library(shadelab_test_not_a_plugin MODULE plugins/not_a_plugin.cpp)
foreach(t shadelab-model-minnaert shadelab_test_other_version shadelab_test_not_a_plugin)
  target_link_libraries(${t} PRIVATE shadelab::model_api)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
endforeach()
set_target_properties(shadelab-model-minnaert PROPERTIES PREFIX "lib")
set_target_properties(shadelab_tests PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(shadelab_tests shadelab-model-minnaert shadelab_test_other_version shadelab_test_not_a_plugin)
target_compile_definitions(shadelab_tests PRIVATE
  SHADELAB_TEST_PLUGIN="$<TARGET_FILE:shadelab-model-minnaert>"
  SHADELAB_TEST_PLUGIN_OTHER_VERSION="$<TARGET_FILE:shadelab_test_other_version>"
  SHADELAB_TEST_NOT_A_PLUGIN="$<TARGET_FILE:shadelab_test_not_a_plugin>")
gtest_discover_tests(shadelab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# find_package(shadelab) after `cmake --install`: install into a scratch
# prefix, build a separate consumer project against it, run it.
set(SHADELAB_CONSUMER_DIR ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME Install.FindPackageConsumerBuildsAndRuns
  COMMAND sh -c "rm -rf '${SHADELAB_CONSUMER_DIR}' && \
    '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${SHADELAB_CONSUMER_DIR}/prefix' >/dev/null && \
    '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${SHADELAB_CONSUMER_DIR}/build' -G '${CMAKE_GENERATOR}' \
      -DCMAKE_PREFIX_PATH='${SHADELAB_CONSUMER_DIR}/prefix' >/dev/null && \
    '${CMAKE_COMMAND}' --build '${SHADELAB_CONSUMER_DIR}/build' >/dev/null && \
    '${SHADELAB_CONSUMER_DIR}/build/consumer'")
set_tests_properties(Install.FindPackageConsumerBuildsAndRuns PROPERTIES TIMEOUT 300)

# examples/custom-model against the installed shadelab: the program with the
# model compiled in, and the plugin through the installed CLI.
set(SHADELAB_EXAMPLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/custom-model)
add_test(NAME Install.CustomModelExampleBuildsAndRuns
  COMMAND sh -c "set -e; rm -rf '${SHADELAB_EXAMPLE_DIR}'; \
    '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${SHADELAB_EXAMPLE_DIR}/prefix' >/dev/null; \
    '${CMAKE_COMMAND}' -S '${PROJECT_SOURCE_DIR}/examples/custom-model' -B '${SHADELAB_EXAMPLE_DIR}/build' -G '${CMAKE_GENERATOR}' \
      -DCMAKE_PREFIX_PATH='${SHADELAB_EXAMPLE_DIR}/prefix' >/dev/null; \
    '${CMAKE_COMMAND}' --build '${SHADELAB_EXAMPLE_DIR}/build' >/dev/null; \
    '${SHADELAB_EXAMPLE_DIR}/build/minnaert_demo' '${SHADELAB_EXAMPLE_DIR}/demo.png' 1.8; \
    test -s '${SHADELAB_EXAMPLE_DIR}/demo.png'; \
    '${SHADELAB_EXAMPLE_DIR}/prefix/bin/shadelab' --plugin '${SHADELAB_EXAMPLE_DIR}/build/libshadelab-model-minnaert.so' \
      render --lighting minnaert --param k=1.8 --size 64x48 -o '${SHADELAB_EXAMPLE_DIR}/plugin.png'; \
    test -s '${SHADELAB_EXAMPLE_DIR}/plugin.png'; \
    '${SHADELAB_EXAMPLE_DIR}/prefix/bin/shadelab' --plugin '${SHADELAB_EXAMPLE_DIR}/build/libshadelab-model-minnaert.so' models \
      | grep -q 'param k=1.5'")
set_tests_properties(Install.CustomModelExampleBuildsAndRuns PROPERTIES TIMEOUT 300)

# Regenerate the golden images after an intended change.
add_custom_target(update-goldens
  COMMAND ${CMAKE_COMMAND} -E env SHADELAB_UPDATE_GOLDENS=1 $<TARGET_FILE:shadelab_tests> --gtest_filter=All/Golden.*
  COMMAND git -C ${PROJECT_SOURCE_DIR} diff --stat -- tests/golden
  DEPENDS shadelab_tests
  COMMENT "Regenerating tests/golden (then: git diff --stat tests/golden)")

if(SHADELAB_FUZZ)
  add_subdirectory(fuzz)
else()
  # Without libFuzzer: each fuzz target with a plain main() that replays its
  # seed corpus and saved crashers (tests/fuzz/regressions/) once.
  # fuzz_raster needs FuzzedDataProvider.h (Debian: libclang-rt-14-dev).
  find_path(SHADELAB_FUZZED_DATA_PROVIDER fuzzer/FuzzedDataProvider.h
            PATHS /usr/lib/llvm-16/lib/clang/16/include /usr/lib/llvm-15/lib/clang/15.0.6/include
                  /usr/lib/llvm-14/lib/clang/14.0.6/include /usr/lib/llvm-14/lib/clang/14/include
            NO_DEFAULT_PATH)
  foreach(name fuzz_obj fuzz_scene_json fuzz_raster)
    set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${name})
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${name})
    endif()
    if(name STREQUAL "fuzz_raster" AND NOT SHADELAB_FUZZED_DATA_PROVIDER)
      message(STATUS "fuzzer/FuzzedDataProvider.h not found (apt install libclang-rt-14-dev): FuzzReplay.fuzz_raster will skip")
      add_test(NAME FuzzReplay.${name} COMMAND sh -c "echo 'SKIPPED: FuzzedDataProvider.h not found at configure time (libclang-rt-14-dev)'; exit 77")
      set_tests_properties(FuzzReplay.${name} PROPERTIES SKIP_RETURN_CODE 77)
      continue()
    endif()
    add_executable(${name}_replay fuzz/${name}.cpp fuzz/replay_main.cpp)
    target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/src)
    if(name STREQUAL "fuzz_raster")
      # Only this header, not clang's include folder (its stddef.h breaks g++).
      configure_file(${SHADELAB_FUZZED_DATA_PROVIDER}/fuzzer/FuzzedDataProvider.h
                     ${CMAKE_CURRENT_BINARY_DIR}/fdp/fuzzer/FuzzedDataProvider.h COPYONLY)
      target_include_directories(${name}_replay SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/fdp)
    endif()
    target_link_libraries(${name}_replay PRIVATE shadelab::core shadelab_flags OpenMP::OpenMP_CXX)
    add_test(NAME FuzzReplay.${name} COMMAND ${name}_replay ${dirs})
    set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# `shadelab serve` in headless Chromium (tests/browser, puppeteer-core):
# every control of the page; skips with a message without Chromium or node.
add_test(NAME Browser.ServePage
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:shadelab> ${CMAKE_CURRENT_BINARY_DIR}/serve-page.png)
set_tests_properties(Browser.ServePage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
