find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary; every tests/test_*.cpp is a part of it.
file(GLOB SHADELAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(shadelab_tests ${SHADELAB_TEST_SOURCES})
target_include_directories(shadelab_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_tests PRIVATE shadelab::core shadelab_flags GTest::gtest_main
                      tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json PkgConfig::STB OpenMP::OpenMP_CXX)
target_compile_definitions(shadelab_tests PRIVATE
  SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHADELAB_SHARED_MODELS="${PROJECT_SOURCE_DIR}/../shared/models"
  SHADELAB_CLI="$<TARGET_FILE:shadelab>")
add_dependencies(shadelab_tests shadelab)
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

# Regenerate the golden images after an intended change.
add_custom_target(update-goldens
  COMMAND ${CMAKE_COMMAND} -E env SHADELAB_UPDATE_GOLDENS=1 $<TARGET_FILE:shadelab_tests> --gtest_filter=All/Golden.*
  COMMAND git -C ${PROJECT_SOURCE_DIR} diff --stat -- tests/golden
  DEPENDS shadelab_tests
  COMMENT "Regenerating tests/golden (then: git diff --stat tests/golden)")

if(SHADELAB_FUZZ)
  add_subdirectory(fuzz)
endif()
