// triangulation: one quad mesh split along either diagonal; the per-pixel
// difference between the two splits per mode (docs/stability/triangulation.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "lab/study.h"
#include "report/image_grid.h"
#include "shadelab/generators.h"

namespace shadelab::lab {
namespace {

using glm::dvec3;
using glm::vec3;
using report::labelled_grid;

constexpr int kPatchW = 160, kPatchH = 120;

// A flat quad patch carrying the vertex normals of a sphere of radius 1.5
// that touches it at its center: a curved surface's normals on planar
// geometry, so the two splits cover exactly the same pixels and differ only
// in how they interpolate.
Mesh dome_patch(int subdiv, Diagonal diagonal) {
  Mesh m = make_plane(vec3(0), 2.0f, subdiv, diagonal);
  for (std::size_t i = 0; i < m.positions.size(); ++i) m.normals[i] = glm::normalize(m.positions[i] - vec3(0, -1.5f, 0));
  return m;
}

Scene patch_scene(int subdiv, Diagonal diagonal) {
  return make_scene(dome_patch(subdiv, diagonal), reference_material(), vec3(0, 2.6f, 1.6f), vec3(0),
                    {PointLight{vec3(0.4f, 0.9f, 0.6f), vec3(1.0f), vec3(1, 0, 0)}});
}

void study_triangulation(StudyContext& ctx, StudyResult& r) {
  r.columns = {"subdiv", "mode", "rmse", "mae", "max_abs", "over_1lsb_fraction"};
  std::vector<std::vector<Image>> rows;
  std::vector<std::pair<Frame, Frame>> shown;  // the headline level's two splits, per mode
  for (int subdiv : {2, 4, 8, 16}) {
    const Scene fwd = patch_scene(subdiv, Diagonal::forward), bwd = patch_scene(subdiv, Diagonal::backward);
    for (Shading mode : kModes) {
      const RenderSettings rs = ctx.settings(kPatchW, kPatchH, mode);
      Frame a = ctx.render(fwd, rs), b = ctx.render(bwd, rs);
      const DiffResult d = compare(a, b);
      row(r, {num(subdiv), shading_name(mode), num(d.rmse), num(d.mae), num(d.max_abs), num(d.over_threshold_fraction)});
      if (subdiv != 4) continue;
      const std::string key = std::string("subdiv4.") + shading_name(mode);
      put(r, key + ".rmse", d.rmse);
      put(r, key + ".max_abs", d.max_abs);
      put(r, key + ".over_1lsb_fraction", d.over_threshold_fraction);
      put(r, key + ".coverage_mismatch", static_cast<double>(d.coverage_mismatch));
      shown.emplace_back(std::move(a), std::move(b));
    }
  }
  // One heatmap scale for all modes (the largest difference), so the rows
  // compare at a glance.
  double scale = 1.0 / 255.0;
  for (const auto& [a, b] : shown) scale = std::max(scale, compare(a, b).max_abs);
  std::vector<std::string> modes;
  for (const auto& [a, b] : shown) rows.push_back({to_image(a), to_image(b), heat(a, b, scale)});
  for (Shading m : kModes) modes.push_back(shading_title(m));
  r.figures.push_back(png_figure("triangulation.png",
                                 labelled_grid(rows, modes, {"forward diagonals", "backward diagonals", "forward vs backward"},
                                               "4x4 quads, the two ways to split each into triangles")));
}

}  // namespace

SHADELAB_REGISTER_STUDY(2, "triangulation",
                        "one quad mesh split along either diagonal: per-pixel difference per mode",
                        study_triangulation)

}  // namespace shadelab::lab
