// How wrong each shading mode is, as the tessellation grows: every mode's
// render of a generated mesh against the ray-cast analytic shape it
// approximates, under the same camera, lights and material.
#pragma once
#include <string>
#include <vector>

#include "shadelab/analytic.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace shadelab {

struct ConvergenceRow {
  int level = 0;              // segments (sphere: rings = level/2; torus: minor = level/2; plane: subdivisions)
  std::size_t triangles = 0;
  Shading shading = Shading::phong;
  double rmse = 0, max_abs = 0, psnr_db = 0;
  std::size_t compared_pixels = 0, coverage_mismatch = 0;
};

// The mesh `shadelab gen` makes for `shape` at tessellation `level`.
Mesh tessellate(const AnalyticShape& shape, int level);

// `scene` gives camera, lights, ambient and material (its mesh is replaced).
std::vector<ConvergenceRow> measure_convergence(const AnalyticShape& shape, const std::vector<int>& levels,
                                                const Scene& scene, const RenderSettings& settings);

// The scene the benchmarks and the convergence table use (issue-5 scene):
// eye (0,0,3), fov 45, a white point light at (3,4,5), a blue-ish directional
// fill, k_a 0.1, k_d (0.8,0.3,0.2), k_s 0.6, m 40, I_a 1.
Scene reference_scene();

}  // namespace shadelab
