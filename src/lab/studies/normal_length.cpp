// normal-length: the interpolated normal's length across a triangle, and
// Phong's error without renormalization (docs/stability/normal-length.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "lab/study.h"
#include "report/image_grid.h"
#include "shadelab/generators.h"
#include "shadelab/lab/convergence.h"

namespace shadelab::lab {
namespace {

using glm::dvec3;
using glm::vec3;
using report::labelled_grid;
using report::caption_above;

constexpr int kTriW = 160, kTriH = 120, kSphereW = 160, kSphereH = 120;

// One triangle facing the camera whose vertex normals are the three axes,
// mutually 90 degrees apart; vertex 0 and 1 span the bottom edge.
Mesh axes_triangle() {
  Mesh m;
  m.positions = {vec3(-1.2f, -0.8f, 0), vec3(1.2f, -0.8f, 0), vec3(0, 1.0f, 0)};
  m.normals = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
  m.triangles = {glm::uvec3(0, 1, 2)};
  return m;
}

// Component `axis` of the renderer's own interpolated normal, per pixel (NaN
// where uncovered): Phong without renormalization, diffuse only with k_d = 1
// under a directional light along the axis, gives max(n.axis, 0) = n.axis,
// since every vertex normal has non-negative components.
std::vector<double> normal_component(StudyContext& ctx, int axis) {
  vec3 dir(0.0f);
  dir[axis] = 1.0f;
  const Scene s = make_scene(axes_triangle(), make_material(vec3(0), vec3(1), vec3(0), 1.0f), vec3(0, 0, 3), vec3(0),
                             {DirectionalLight{dir, vec3(1.0f)}});
  RenderSettings rs = ctx.settings(kTriW, kTriH, Shading::phong);
  rs.renormalize = false;
  const Frame f = ctx.render(s, rs);
  std::vector<double> c(f.color.size(), kNaN);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (f.coverage[i]) c[i] = f.color[i].r;
  return c;
}

// Length of the interpolated normal across the triangle; returns the map of
// its shortfall 1 - |n| as a figure panel.
Image normal_length_triangle(StudyContext& ctx, StudyResult& r) {
  const std::vector<double> n0 = normal_component(ctx, 0), n1 = normal_component(ctx, 1), n2 = normal_component(ctx, 2);
  DiffResult shrink;  // 1 - |n| per pixel, drawn with the heatmap's legend
  shrink.width = kTriW, shrink.height = kTriH;
  shrink.error.assign(n0.size(), 0.0f);
  shrink.state.assign(n0.size(), PixelState::kUncovered);
  double min_len = 1e30, sum_err = 0;
  std::size_t min_at = 0;
  int bottom = -1;  // the lowest covered row: just inside the edge between the normals (1,0,0) and (0,1,0)
  for (std::size_t i = 0; i < n0.size(); ++i) {
    if (!std::isfinite(n0[i])) continue;
    const double len = std::sqrt(n0[i] * n0[i] + n1[i] * n1[i] + n2[i] * n2[i]);
    shrink.error[i] = static_cast<float>(1.0 - len), shrink.state[i] = PixelState::kCompared;
    sum_err = std::max(sum_err, std::abs(n0[i] + n1[i] + n2[i] - 1.0));  // the weights must sum to 1
    if (len < min_len) min_len = len, min_at = i;
    bottom = std::max(bottom, static_cast<int>(i / kTriW));
  }
  put(r, "triangle.min_length", min_len);
  put(r, "triangle.min_length_expected", 1.0 / std::sqrt(3.0));
  put(r, "triangle.third_weight_at_min", n2[min_at]);
  put(r, "triangle.weight_sum_error_max", sum_err);
  double best = 1e30, mid_len = kNaN, mid_w2 = kNaN;
  for (int x = 0; x < kTriW; ++x) {
    const std::size_t i = static_cast<std::size_t>(bottom) * kTriW + static_cast<std::size_t>(x);
    if (!std::isfinite(n0[i])) continue;
    const double t = n1[i] / (n0[i] + n1[i]);  // position along the edge, from vertex 0 to vertex 1
    const double len = std::sqrt(n0[i] * n0[i] + n1[i] * n1[i] + n2[i] * n2[i]);
    row(r, {"edge_profile", num(t), "length", num(len)});
    row(r, {"edge_profile", num(t), "formula", num(std::hypot(1 - t, t))});
    if (std::abs(t - 0.5) < best) best = std::abs(t - 0.5), mid_len = len, mid_w2 = n2[i];
  }
  put(r, "edge.midpoint_length", mid_len);
  put(r, "edge.midpoint_length_expected", std::sqrt(0.5));
  put(r, "edge.midpoint_weight_of_third_vertex", mid_w2);
  return render_heatmap(shrink, 0.5);
}

// Phong against the exact sphere with and without renormalization; returns
// the figure row for the coarsest level.
std::vector<Image> normal_length_sphere(StudyContext& ctx, StudyResult& r) {
  Scene s = reference_scene();
  const Material mat = s.mesh.materials[0];
  RenderSettings rs = ctx.settings(kSphereW, kSphereH, Shading::phong);
  const Frame truth = ctx.truth(AnalyticShape{}, s, rs);
  std::vector<Image> panels;
  for (int level : {16, 32, 64}) {
    s.mesh = make_uv_sphere(vec3(0), 1.0f, level, level / 2);
    s.mesh.materials = {mat};
    rs.renormalize = true;
    const Frame good = ctx.render(s, rs);
    rs.renormalize = false;
    const Frame raw = ctx.render(s, rs);
    const DiffResult dg = compare(good, truth), dr = compare(raw, truth);
    const std::string key = "sphere" + std::to_string(level);
    put(r, key + ".renormalized.rmse", dg.rmse);
    put(r, key + ".renormalized.max_abs", dg.max_abs);
    put(r, key + ".raw.rmse", dr.rmse);
    put(r, key + ".raw.max_abs", dr.max_abs);
    for (const auto& [name, d] : {std::pair{"renormalized", dg}, std::pair{"raw", dr}}) {
      row(r, {"sphere", num(level), std::string(name) + "_rmse", num(d.rmse)});
      row(r, {"sphere", num(level), std::string(name) + "_max_abs", num(d.max_abs)});
    }
    if (level == 16) panels = {to_image(good), to_image(raw), heat(raw, truth, dr.max_abs)};
  }
  return panels;
}

void study_normal_length(StudyContext& ctx, StudyResult& r) {
  r.columns = {"part", "param", "quantity", "value"};
  Image map = normal_length_triangle(ctx, r);
  std::vector<Image> sphere = normal_length_sphere(ctx, r);
  const char* captions[] = {"Phong, renormalized", "Phong, not renormalized", "difference from exact"};
  for (std::size_t i = 0; i < sphere.size() && i < std::size(captions); ++i) sphere[i] = caption_above(sphere[i], captions[i]);
  r.figures.push_back(png_figure("normal-length.png", labelled_grid({{caption_above(map, "1 - |n| of the interpolated normal")}, sphere},
                                                                    {"one triangle", "sphere 16x8"}, {},
                                                                    "Interpolated normals are shorter than 1")));
}

}  // namespace

SHADELAB_REGISTER_STUDY(4, "normal-length",
                        "the interpolated normal's length, and Phong's error without renormalization",
                        study_normal_length)

}  // namespace shadelab::lab
