# shadelab::core — the library: geometry in, image out. No CLI in here.
add_library(shadelab_core
  core/mesh.cpp
  core/texture.cpp
  core/suggest.cpp
  core/strict_parse.cpp
  analytic/ray_shapes.cpp
  analytic/analytic_renderer.cpp
  illumination/lights.cpp
  illumination/registry.cpp
  pipeline/vertex_stage.cpp
  pipeline/clipper.cpp
  pipeline/triangle_setup.cpp
  pipeline/rasterizer.cpp
  pipeline/resolve.cpp
  pipeline/renderer.cpp
  pipeline/build_info.cpp
  core/camera.cpp
  io/obj_loader.cpp
  io/mtl_policy.cpp
  io/texture_file.cpp
  io/image_io.cpp
  io/scene_file.cpp
  gen/generators.cpp
  compare/diff.cpp
  compare/convergence.cpp
  compare/bench_sweep.cpp
  compare/svg_chart.cpp
  compare/contact_sheet.cpp
  study/studies.cpp
)
add_library(shadelab::core ALIAS shadelab_core)
set_target_properties(shadelab_core PROPERTIES OUTPUT_NAME shadelab EXPORT_NAME core)
target_include_directories(shadelab_core
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_core
  PUBLIC  glm::glm
  PRIVATE $<BUILD_INTERFACE:shadelab_flags> tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json
          PkgConfig::STB OpenMP::OpenMP_CXX)

# The command-line tool on top of the library.
add_executable(shadelab
  cli/main.cpp
  cli/cli_common.cpp
  cli/scene_flags.cpp
  cli/render_command.cpp
  cli/gen_command.cpp
  cli/diff_command.cpp
  cli/convergence_command.cpp
  cli/bench_command.cpp
  cli/compare_command.cpp
  cli/study_command.cpp
)
target_include_directories(shadelab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab PRIVATE shadelab::core shadelab_flags CLI11::CLI11 nlohmann_json::nlohmann_json)

# Install: `find_package(shadelab)` then link shadelab::core.
include(CMakePackageConfigHelpers)
install(TARGETS shadelab_core EXPORT shadelabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS shadelab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/shadelab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT shadelabTargets NAMESPACE shadelab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shadelab)
configure_package_config_file(shadelabConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/shadelabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shadelab)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/shadelabConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/shadelabConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/shadelabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shadelab)
