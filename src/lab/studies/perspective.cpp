// perspective: perspective-correct against affine interpolation on a large
// tilted plane (docs/stability/perspective.md).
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

constexpr int kPerspW = 200, kPerspH = 150;
constexpr float kPlaneSize = 16.0f;

// A large plane seen at a grazing angle, lit by a point light close to it,
// so the shading depends strongly on the interpolated position.
Scene perspective_scene(int subdiv) {
  Scene s = make_scene(make_plane(vec3(0), kPlaneSize, subdiv), reference_material(), vec3(0, 1.5f, 4), vec3(0, 0, -2),
                       {PointLight{vec3(0.5f, 0.6f, 0.5f), vec3(1.0f), vec3(1, 0, 0)}});
  s.camera.fov_y_deg = 60;
  return s;
}

void study_perspective(StudyContext& ctx, StudyResult& r) {
  r.columns = {"subdiv", "mode", "correct_rmse", "correct_max", "affine_rmse", "affine_max", "affine_vs_correct_rmse",
               "affine_vs_correct_max"};
  AnalyticShape plane;
  plane.kind = AnalyticShape::Kind::plane, plane.size = kPlaneSize;
  RenderSettings rs = ctx.settings(kPerspW, kPerspH, Shading::phong);
  const Frame truth = ctx.truth(plane, perspective_scene(1), rs);
  LineChart c{"RMSE against the exact plane", "log2 subdivisions", "RMSE",
          {{"Gouraud, perspective-correct", {}, {}}, {"Gouraud, affine", {}, {}}, {"Phong, perspective-correct", {}, {}}, {"Phong, affine", {}, {}}}, {}};
  std::vector<std::vector<Image>> rows;
  for (int subdiv : {1, 2, 4, 8, 16}) {
    const Scene s = perspective_scene(subdiv);
    for (Shading mode : kModes) {
      rs.shading = mode;
      rs.perspective_correct = true;
      const Frame good = ctx.render(s, rs);
      rs.perspective_correct = false;
      const Frame affine = ctx.render(s, rs);
      const DiffResult dg = compare(good, truth), da = compare(affine, truth), dd = compare(affine, good);
      row(r, {num(subdiv), shading_name(mode), num(dg.rmse), num(dg.max_abs), num(da.rmse), num(da.max_abs), num(dd.rmse),
              num(dd.max_abs)});
      if (mode != Shading::flat) {
        const std::size_t k = mode == Shading::gouraud ? 0 : 2;
        c.series[k].x.push_back(std::log2(subdiv)), c.series[k].y.push_back(dg.rmse);
        c.series[k + 1].x.push_back(std::log2(subdiv)), c.series[k + 1].y.push_back(da.rmse);
      }
      if (subdiv == 1 || subdiv == 8) {
        const std::string key = "subdiv" + std::to_string(subdiv) + "." + shading_name(mode);
        put(r, key + ".correct_rmse", dg.rmse);
        put(r, key + ".affine_rmse", da.rmse);
        put(r, key + ".affine_vs_correct_rmse", dd.rmse);
        put(r, key + ".affine_vs_correct_max", dd.max_abs);
      }
      // Phong with the two triangles of the undivided plane; Gouraud, whose
      // two-triangle image is nearly black (the corners are far from the
      // light), at 4 x 4 quads.
      if ((subdiv == 1 && mode == Shading::phong) || (subdiv == 4 && mode == Shading::gouraud))
        rows.push_back({to_image(good), to_image(affine), heat(affine, good, std::max(dd.max_abs, 1e-3))});
    }
  }
  r.figures.push_back(png_figure("perspective.png",
                                 labelled_grid(rows, {"Phong, 1 quad", "Gouraud, 4x4 quads"},
                                               {"perspective-correct", "affine (screen space)", "affine vs correct"},
                                               "Interpolation on a plane seen at an angle")));
  r.figures.push_back(svg_figure("perspective-rmse.svg", c));
}

}  // namespace

SHADELAB_REGISTER_STUDY(6, "perspective",
                        "perspective-correct against affine interpolation on a large tilted plane",
                        study_perspective)

}  // namespace shadelab::lab
