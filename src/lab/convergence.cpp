#include "shadelab/lab/convergence.h"

#include "shadelab/diff.h"
#include "shadelab/generators.h"

namespace shadelab {

Mesh tessellate(const AnalyticShape& s, int level) {
  switch (s.kind) {
    case AnalyticShape::Kind::sphere: return make_uv_sphere(s.center, s.radius, level, std::max(2, level / 2));
    case AnalyticShape::Kind::torus: return make_torus(s.center, s.radius, s.minor_radius, level, std::max(3, level / 2));
    case AnalyticShape::Kind::plane: return make_plane(s.center, s.size, level);
  }
  return {};
}

Scene reference_scene() {
  Scene s;
  Material m;
  m.ka = glm::vec3(0.1f), m.kd = glm::vec3(0.8f, 0.3f, 0.2f), m.ks = glm::vec3(0.6f), m.shininess = 40;
  s.mesh.materials = {m};
  s.camera.eye = glm::vec3(0, 0, 3), s.camera.target = glm::vec3(0), s.camera.fov_y_deg = 45;
  s.camera.near = 0.1f, s.camera.far = 100;
  s.lights = {PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)},
              DirectionalLight{glm::vec3(-1, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.4f)}};
  s.ambient = glm::vec3(1);
  return s;
}

std::vector<ConvergenceRow> measure_convergence(const AnalyticShape& shape, const std::vector<int>& levels,
                                                const Scene& scene, const RenderSettings& settings) {
  Frame truth;
  render_analytic(shape, scene, settings, truth);
  Image ti;
  ti.width = truth.width, ti.height = truth.height, ti.rgb = truth.color;
  const Coverage tc(truth.coverage.begin(), truth.coverage.end());

  std::vector<ConvergenceRow> rows;
  Scene s = scene;
  Renderer renderer(settings);
  for (int level : levels) {
    const std::vector<Material> materials = s.mesh.materials;
    s.mesh = tessellate(shape, level);
    s.mesh.materials = materials;
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      RenderSettings rs = settings;
      rs.shading = mode;
      renderer.set_settings(rs);
      const Frame& f = renderer.render(s);
      Image fi;
      fi.width = f.width, fi.height = f.height, fi.rgb = f.color;
      const DiffResult d = diff_images(fi, ti, Coverage(f.coverage.begin(), f.coverage.end()), tc);
      ConvergenceRow r;
      r.level = level, r.triangles = s.mesh.triangle_count(), r.shading = mode;
      r.rmse = d.rmse, r.max_abs = d.max_abs, r.psnr_db = d.psnr_db;
      r.compared_pixels = d.compared_pixels, r.coverage_mismatch = d.coverage_mismatch;
      rows.push_back(r);
    }
  }
  return rows;
}

}  // namespace shadelab
