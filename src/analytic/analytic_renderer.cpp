// Ray casts an analytic shape through every pixel center: the exact
// reference the mesh renders are measured against.
#include <omp.h>

#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "analytic/ray_shapes.h"
#include "core/strict_parse.h"
#include "illumination/lights.h"
#include "shadelab/analytic.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"

namespace shadelab {

AnalyticShape parse_shape(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--shape '" + text + "': expected KIND:NUMBERS, e.g. sphere:0,0,0,1");
  const std::string kind = text.substr(0, colon);
  const std::vector<float> v = parse_float_list(text.substr(colon + 1), "--shape " + kind);
  AnalyticShape s;
  auto need = [&](std::size_t n, const char* form) {
    if (v.size() != n) throw UsageError("--shape " + kind + " takes " + form);
  };
  if (kind == "sphere") {
    need(4, "CX,CY,CZ,R");
    s.kind = AnalyticShape::Kind::sphere;
    s.radius = v[3];
  } else if (kind == "plane") {
    need(4, "CX,CY,CZ,SIZE");
    s.kind = AnalyticShape::Kind::plane;
    s.size = v[3];
  } else if (kind == "torus") {
    need(5, "CX,CY,CZ,R,r");
    s.kind = AnalyticShape::Kind::torus;
    s.radius = v[3];
    s.minor_radius = v[4];
    if (!(s.minor_radius > 0.0f && s.minor_radius < s.radius))
      throw UsageError("--shape torus needs 0 < r < R");
  } else {
    throw UsageError("--shape: unknown kind '" + kind + "' (sphere, plane, torus)");
  }
  s.center = glm::vec3(v[0], v[1], v[2]);
  if (!(s.radius > 0.0f) || !(s.size > 0.0f)) throw UsageError("--shape " + kind + ": size must be positive");
  return s;
}

std::string shape_to_string(const AnalyticShape& s) {
  auto f = [](float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", static_cast<double>(x));
    return std::string(buf);
  };
  const std::string c = f(s.center.x) + "," + f(s.center.y) + "," + f(s.center.z) + ",";
  switch (s.kind) {
    case AnalyticShape::Kind::sphere: return "sphere:" + c + f(s.radius);
    case AnalyticShape::Kind::plane: return "plane:" + c + f(s.size);
    case AnalyticShape::Kind::torus: return "torus:" + c + f(s.radius) + "," + f(s.minor_radius);
  }
  return "";
}

void render_analytic(const AnalyticShape& shape, const Scene& scene, const RenderSettings& settings, Frame& frame) {
  if (settings.width < 1 || settings.height < 1) throw std::invalid_argument("image size must be positive");
  const IlluminationModel* model = find_illumination_model(settings.lighting);
  if (!model) throw std::invalid_argument("unknown illumination model '" + settings.lighting + "'");
  frame.resize(settings.width, settings.height);

  const Camera& cam = scene.camera;
  const double aspect = static_cast<double>(settings.width) / settings.height;
  const glm::dmat4 view = glm::lookAt(glm::dvec3(cam.eye), glm::dvec3(cam.target), glm::dvec3(cam.up));
  const CameraRays rays(cam, settings.width, settings.height);
  const glm::dmat4 proj = glm::perspective(glm::radians(double(cam.fov_y_deg)), aspect, double(cam.near), double(cam.far));

  const Material mat = scene.mesh.materials.empty() ? Material{} : scene.mesh.materials[0];
  ShadeMaterial sm;
  sm.ambient = settings.terms.ambient ? mat.ka * scene.ambient : glm::vec3(0.0f);
  sm.kd = settings.terms.diffuse ? mat.kd : glm::vec3(0.0f);
  sm.ks = settings.terms.specular ? mat.ks : glm::vec3(0.0f);
  sm.m = mat.shininess;
  sm.params = model_param_values(*model, mat.params);
  ShadeEnv env;
  env.eye = cam.eye;
  prepare_lights(scene.lights, env.lights);

  const int W = settings.width, H = settings.height;
  // RenderSettings::threads, as the rasterizer (0 = all cores); the host's
  // OpenMP setting is left alone.
  if (settings.threads < 0 || settings.threads > kMaxThreads)
    throw std::invalid_argument("threads must be in [0, " + std::to_string(kMaxThreads) + "] (0 = all)");
  const int threads = settings.threads > 0 ? settings.threads : omp_get_num_procs();
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads)
  for (int y = 0; y < H; ++y) {
    ShadeBatch batch;
    std::size_t pixel[kShadeBatch];
    int n = 0;
    auto flush = [&] {
      if (n == 0) return;
      model->shade(env, sm, batch, n);
      for (int k = 0; k < n; ++k) frame.color[pixel[k]] = glm::vec3(batch.r[k], batch.g[k], batch.b[k]);
      n = 0;
    };
    for (int x = 0; x < W; ++x) {
      const std::size_t fi = frame.index(x, y);
      // The pixel center's ray; its parameter equals -z_view, so the
      // near/far planes bound it directly.
      const glm::dvec3 dir = rays.direction(x, y);
      const glm::dvec3& origin = rays.origin;
      RayHit hit;
      if (!intersect(shape, origin, dir, double(cam.near), double(cam.far), hit)) {
        frame.color[fi] = scene.background;
        frame.depth[fi] = 1.0f;
        frame.coverage[fi] = 0;
        continue;
      }
      const glm::dvec3 p = origin + hit.t * dir;
      const glm::dvec4 clip = proj * view * glm::dvec4(p, 1.0);
      frame.depth[fi] = static_cast<float>(0.5 * clip.z / clip.w + 0.5);
      frame.coverage[fi] = 1;
      if (settings.shading == Shading::mask) {
        frame.color[fi] = glm::vec3(1.0f);
        continue;
      }
      batch.px[n] = float(p.x), batch.py[n] = float(p.y), batch.pz[n] = float(p.z);
      batch.nx[n] = float(hit.n.x), batch.ny[n] = float(hit.n.y), batch.nz[n] = float(hit.n.z);
      pixel[n++] = fi;
      if (n == kShadeBatch) flush();
    }
    flush();
  }
}

}  // namespace shadelab
