// fuzz_raster: bytes -> a triangle soup (floats including extreme values,
// NaN and Inf positions, out-of-range indices and materials), a random but
// valid camera, lights, materials and settings -> Renderer at 32x32 in every
// mode. "Valid" means what resolve_scene accepts from a scene file or the
// CLI: eye != target, up not parallel to the view, 0 < near < far finite,
// 0 < fov < 180, finite non-negative colors, lights that pass its checks.
//
// The renderer must never crash, and every frame must have finite colors in
// [0,1] and depths in [0,1] (abort() otherwise).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fuzz_check.h"
#include "shadelab/render.h"

namespace {

using glm::vec3;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kMax = std::numeric_limits<float>::max();

// Any float: ordinary ones, lattice values, and the awkward ones.
float any_float(FuzzedDataProvider& p) {
  static constexpr float kSpecial[] = {0.0f,   -0.0f,  1.0f,   -1.0f, 0.5f,   1e-45f, -1e-45f, 1e-38f, 1e-20f,
                                       1e-7f,  1e7f,   1e15f,  -1e15f, 1e20f, 1e30f,  -1e30f,  kMax,   -kMax,
                                       kInf,   -kInf,  kNaN,   8388608.5f, 65535.75f, 16777216.0f, 0.49999997f};
  switch (p.ConsumeIntegralInRange<int>(0, 4)) {
    case 0: return p.ConsumeFloatingPointInRange<float>(-2.0f, 2.0f);
    case 1: return static_cast<float>(p.ConsumeIntegralInRange<int>(-8, 8)) * 0.25f;
    case 2: return p.PickValueInArray(kSpecial);
    case 3: return p.ConsumeFloatingPoint<float>();
    default: return p.ConsumeFloatingPointInRange<float>(-100.0f, 100.0f);
  }
}

float finite_float(FuzzedDataProvider& p, float fallback) {
  const float v = any_float(p);
  return std::isfinite(v) ? v : fallback;
}

vec3 any_vec(FuzzedDataProvider& p) { return {any_float(p), any_float(p), any_float(p)}; }
vec3 finite_vec(FuzzedDataProvider& p, vec3 fb) { return {finite_float(p, fb.x), finite_float(p, fb.y), finite_float(p, fb.z)}; }

// >= 0 and finite (what color_problem accepts), biased to ordinary values.
float coefficient(FuzzedDataProvider& p) {
  if (p.ConsumeBool()) return p.ConsumeFloatingPointInRange<float>(0.0f, 1.0f);
  const float v = std::abs(any_float(p));
  return std::isfinite(v) ? v : 1.0f;
}
vec3 color(FuzzedDataProvider& p) { return {coefficient(p), coefficient(p), coefficient(p)}; }

bool nonzero(vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && glm::dot(v, v) > 0.0f; }

vec3 nonzero_vec(FuzzedDataProvider& p, vec3 fb) {
  const vec3 v = finite_vec(p, fb);
  return nonzero(v) ? v : fb;
}

// scene_file.cpp's parallel(): |a x b| <= 1e-6 |a| |b|.
bool parallel(vec3 a, vec3 b) { return !(glm::length(glm::cross(a, b)) > 1e-6f * glm::length(a) * glm::length(b)); }

shadelab::Light make_light(FuzzedDataProvider& p) {
  using namespace shadelab;
  const vec3 att_fb{1.0f, 0.0f, 0.0f};
  auto attenuation = [&] {
    if (p.ConsumeBool()) return att_fb;
    const vec3 a = color(p);
    return a == vec3(0.0f) ? att_fb : a;
  };
  switch (p.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return DirectionalLight{nonzero_vec(p, {0, 0, 1}), color(p)};
    case 1: {
      PointLight l;
      l.position = finite_vec(p, {3, 4, 5});
      l.color = color(p);
      l.attenuation = attenuation();
      return l;
    }
    case 2: {
      SpotLight l;
      l.position = finite_vec(p, {0, 3, 0});
      l.axis = nonzero_vec(p, {0, -1, 0});
      l.color = color(p);
      l.cutoff_deg = p.ConsumeBool() ? 180.0f : p.ConsumeFloatingPointInRange<float>(1e-6f, 90.0f);
      l.exponent = std::abs(finite_float(p, 1.0f));
      l.attenuation = attenuation();
      return l;
    }
    default: {
      AreaLight l;
      l.center = finite_vec(p, {0, 3, 0});
      l.u = nonzero_vec(p, {1, 0, 0});
      l.v = nonzero_vec(p, {0, 0, 1});
      if (!nonzero(glm::cross(l.u, l.v))) l.u = {1, 0, 0}, l.v = {0, 0, 1};
      l.color = color(p);
      l.samples_u = p.ConsumeIntegralInRange<int>(1, 4);
      l.samples_v = p.ConsumeIntegralInRange<int>(1, 4);
      return l;
    }
  }
}

// SHADELAB_FUZZ_DUMP=1: print the decoded scene (to triage a crasher).
void dump(const shadelab::Scene& sc, const shadelab::RenderSettings& s) {
  using namespace shadelab;
  auto v = [](vec3 a) {
    static char b[4][96];
    static int i = 0;
    i = (i + 1) % 4;
    std::snprintf(b[i], sizeof b[i], "(%.9g, %.9g, %.9g)", a.x, a.y, a.z);
    return b[i];
  };
  const Mesh& m = sc.mesh;
  std::fprintf(stderr, "%zu positions, %zu triangles, %zu materials\n", m.positions.size(), m.triangles.size(),
               m.materials.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    std::fprintf(stderr, "  v%zu %s n %s mat %u\n", i, v(m.positions[i]), v(m.normals[i]),
                 m.vertex_material.empty() ? 0u : m.vertex_material[i]);
  for (const auto& t : m.triangles) std::fprintf(stderr, "  f %u %u %u\n", t.x, t.y, t.z);
  for (const Material& mat : m.materials)
    std::fprintf(stderr, "  material ka %s kd %s ks %s m %.9g\n", v(mat.ka), v(mat.kd), v(mat.ks), mat.shininess);
  const Camera& c = sc.camera;
  std::fprintf(stderr, "camera eye %s target %s up %s fov %.9g near %.9g far %.9g\n", v(c.eye), v(c.target), v(c.up),
               c.fov_y_deg, c.near, c.far);
  for (int r = 0; r < 4; ++r)
    std::fprintf(stderr, "model row %d: %.9g %.9g %.9g %.9g\n", r, sc.model[0][r], sc.model[1][r], sc.model[2][r], sc.model[3][r]);
  for (const Light& l : sc.lights) {
    if (auto* d = std::get_if<DirectionalLight>(&l)) std::fprintf(stderr, "  dir %s color %s\n", v(d->direction), v(d->color));
    if (auto* p = std::get_if<PointLight>(&l))
      std::fprintf(stderr, "  point %s color %s att %s\n", v(p->position), v(p->color), v(p->attenuation));
    if (auto* p = std::get_if<SpotLight>(&l))
      std::fprintf(stderr, "  spot %s axis %s color %s cutoff %.9g exp %.9g att %s\n", v(p->position), v(p->axis), v(p->color),
                   p->cutoff_deg, p->exponent, v(p->attenuation));
    if (auto* a = std::get_if<AreaLight>(&l))
      std::fprintf(stderr, "  area %s u %s v %s color %s %dx%d\n", v(a->center), v(a->u), v(a->v), v(a->color), a->samples_u,
                   a->samples_v);
  }
  std::fprintf(stderr, "ambient %s background %s size %dx%d lighting %s terms %d%d%d cull %d persp %d renorm %d tile %d\n",
               v(sc.ambient), v(sc.background), s.width, s.height, s.lighting.c_str(), s.terms.ambient, s.terms.diffuse,
               s.terms.specular, s.cull_back_faces, s.perspective_correct, s.renormalize, s.tile_size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadelab;
  FuzzedDataProvider p(data, size);
  Scene scene;
  Mesh& m = scene.mesh;

  const int nv = p.ConsumeIntegralInRange<int>(3, 40);
  for (int i = 0; i < nv; ++i) m.positions.push_back(any_vec(p));
  const int nt = p.ConsumeIntegralInRange<int>(1, 48);
  for (int i = 0; i < nt; ++i) {
    auto idx = [&] { return p.ConsumeIntegralInRange<std::uint32_t>(0, static_cast<std::uint32_t>(nv) + (p.ConsumeBool() ? 0 : 2)); };
    const std::uint32_t a = idx(), b = idx(), c = idx();
    m.triangles.emplace_back(a, b, c);
  }
  // Normals: unit vectors (the Mesh contract), from the file-like fuzzed
  // directions or the library's smooth normals.
  if (p.ConsumeBool()) {
    std::vector<glm::uvec3> keep = m.triangles;  // compute_smooth_normals needs in-range indices
    m.triangles.erase(std::remove_if(m.triangles.begin(), m.triangles.end(),
                                     [&](glm::uvec3 t) { return t.x >= unsigned(nv) || t.y >= unsigned(nv) || t.z >= unsigned(nv); }),
                      m.triangles.end());
    compute_smooth_normals(m);
    m.triangles = keep;
  } else {
    for (int i = 0; i < nv; ++i) {
      const vec3 d = any_vec(p);
      const double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
      m.normals.push_back(len > 0.0 && std::isfinite(len) ? vec3(glm::dvec3(d) / len) : vec3(0, 0, 1));
      if (!std::isfinite(m.normals.back().x) || !std::isfinite(m.normals.back().y) || !std::isfinite(m.normals.back().z))
        m.normals.back() = vec3(0, 0, 1);
    }
  }
  const int nmat = p.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < nmat; ++i) {
    Material mat;
    mat.ka = color(p);
    mat.kd = color(p);
    mat.ks = color(p);
    mat.shininess = p.ConsumeBool() ? p.PickValueInArray({0.0f, 1.0f, 1e4f, 0.5f}) : p.ConsumeFloatingPointInRange<float>(0.0f, 1e4f);
    m.materials.push_back(mat);
  }
  if (p.ConsumeBool())
    for (int i = 0; i < nv; ++i) m.vertex_material.push_back(p.ConsumeIntegralInRange<std::uint32_t>(0, 4));

  if (p.ConsumeBool()) {
    const vec3 t = finite_vec(p, vec3(0.0f));
    vec3 s = finite_vec(p, vec3(1.0f));
    for (int k = 0; k < 3; ++k) s[k] = std::abs(s[k]) > 0.0f ? std::abs(s[k]) : 1.0f;
    const vec3 r = finite_vec(p, vec3(0.0f));
    glm::mat4 mt = glm::translate(glm::mat4(1.0f), t);
    mt = glm::rotate(mt, glm::radians(r.z), vec3(0, 0, 1));
    mt = glm::rotate(mt, glm::radians(r.y), vec3(0, 1, 0));
    mt = glm::rotate(mt, glm::radians(r.x), vec3(1, 0, 0));
    scene.model = glm::scale(mt, s);
  }

  Camera& cam = scene.camera;
  cam.eye = finite_vec(p, {0, 0, 3});
  cam.target = finite_vec(p, vec3(0.0f));
  if (cam.eye == cam.target) cam.eye = cam.target + vec3(0, 0, 3);
  if (!std::isfinite(glm::length(cam.eye - cam.target))) cam.eye = {0, 0, 3}, cam.target = vec3(0.0f);
  cam.up = nonzero_vec(p, {0, 1, 0});
  if (parallel(cam.up, cam.target - cam.eye)) cam.up = {0, 1, 0};
  if (parallel(cam.up, cam.target - cam.eye)) cam.up = {1, 0, 0};
  cam.fov_y_deg = p.ConsumeBool() ? p.PickValueInArray({1e-6f, 0.001f, 45.0f, 179.0f, 179.999f})
                                  : p.ConsumeFloatingPointInRange<float>(1e-3f, 179.9f);
  cam.near = std::abs(finite_float(p, 0.1f));
  if (!(cam.near > 0.0f)) cam.near = 0.1f;
  cam.far = std::abs(finite_float(p, 100.0f));
  if (!(cam.far > cam.near)) cam.far = cam.near * 2.0f;
  if (!(cam.far > cam.near) || !std::isfinite(cam.far)) cam.near = 0.1f, cam.far = 100.0f;

  const int nl = p.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < nl; ++i) scene.lights.push_back(make_light(p));
  scene.ambient = color(p);
  scene.background = {p.ConsumeFloatingPointInRange<float>(0, 1), p.ConsumeFloatingPointInRange<float>(0, 1),
                      p.ConsumeFloatingPointInRange<float>(0, 1)};

  RenderSettings s;
  s.width = p.ConsumeIntegralInRange<int>(1, 32);
  s.height = p.ConsumeIntegralInRange<int>(1, 32);
  s.lighting = p.PickValueInArray({"blinn-phong", "phong", "lambert"});
  s.terms = {p.ConsumeBool(), p.ConsumeBool(), p.ConsumeBool()};
  s.cull_back_faces = p.ConsumeBool();
  s.perspective_correct = !p.ConsumeBool();
  s.renormalize = !p.ConsumeBool();
  s.tile_size = p.PickValueInArray({4, 8, 16, 64});
  s.threads = 1;
  if (const char* only = std::getenv("SHADELAB_FUZZ_TRI")) {  // triage: keep one triangle
    const std::size_t k = std::strtoul(only, nullptr, 10);
    if (k >= m.triangles.size()) return 0;
    m.triangles = {m.triangles[k]};
  }
  if (std::getenv("SHADELAB_FUZZ_DUMP")) dump(scene, s);
  Renderer renderer;  // one per input (reproducible), reused across the modes as --frames reuses it
  for (Shading mode : fuzz::kAllModes) {
    s.shading = mode;
    renderer.set_settings(s);
    fuzz::check_frame(renderer.render(scene), s.width, s.height, scene.background);
  }
  return 0;
}
