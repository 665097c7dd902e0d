// Texture maps in the pipeline (issue 14): a textured plane against an
// independent per-pixel computation written here in double precision (the
// ray from the pixel center, its hit on the plane, the exact UV, GL_LINEAR
// with GL_REPEAT at texel centers, the lecture's terms), in flat, Gouraud and
// Phong; trilinear minification against the sampler with this file's own
// lambda; bit-identity across threads, tiles and instruction sets; and the
// untextured paths unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "frame_variants.h"
#include "shadelab/cpu_dispatch.h"
#include "shadelab/render.h"
#include "shadelab/texture.h"

using namespace shadelab;

namespace {

using dvec2 = glm::dvec2;
using dvec3 = glm::dvec3;

constexpr int kW = 96, kH = 72;
constexpr int kCells = 4;  // the plane is kCells x kCells quads, two triangles each

// The plane z = 0, [-1, 1]^2, with uv = uv0 + uv_scale * (s, t) for
// s, t in [0, 1] along x and y.
struct Plane {
  dvec2 uv0{-0.75, -0.5};
  double uv_scale = 2.5;
  dvec3 point(double s, double t) const { return dvec3(-1.0 + 2.0 * s, -1.0 + 2.0 * t, 0.0); }
  dvec2 uv(double s, double t) const { return uv0 + uv_scale * dvec2(s, t); }
};

// A test texture, kept as bottom-up texels for the reference sampler here.
struct TestTexture {
  int w = 0, h = 0;
  std::vector<glm::vec4> texels;  // row 0 = bottom (t = 0)
  std::shared_ptr<const Texture> texture;
};

TestTexture checker(int w, int h, glm::vec3 a, glm::vec3 b) {
  TestTexture t;
  t.w = w, t.h = h;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      // a checker with a gentle ramp, so bilinear weights show in every texel
      const glm::vec3 c = ((i + j) % 2 == 0 ? a : b) * (0.8f + 0.2f * static_cast<float>(i) / static_cast<float>(w));
      t.texels.push_back(glm::vec4(c, 1.0f));
    }
  t.texture = std::make_shared<const Texture>(make_texture(w, h, t.texels, "checker"));
  return t;
}

TestTexture noise(int w, int h, unsigned seed) {
  TestTexture t;
  t.w = w, t.h = h;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int k = 0; k < w * h; ++k) t.texels.push_back(glm::vec4(u(rng), u(rng), u(rng), 1.0f));
  t.texture = std::make_shared<const Texture>(make_texture(w, h, t.texels, "noise"));
  return t;
}

// GL_LINEAR with GL_REPEAT on level 0, in double: texel (i, j) centered at
// ((i + 1/2) / W, (j + 1/2) / H).
dvec3 reference_bilinear(const TestTexture& t, dvec2 uv) {
  const double x = uv.x * t.w - 0.5, y = uv.y * t.h - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  const auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const auto texel = [&](long long i, long long j) {
    const glm::vec4& c = t.texels[static_cast<std::size_t>(wrap(j, t.h)) * t.w + wrap(i, t.w)];
    return dvec3(c.x, c.y, c.z);
  };
  const long long i0 = static_cast<long long>(fx), j0 = static_cast<long long>(fy);
  return (1 - ax) * (1 - ay) * texel(i0, j0) + ax * (1 - ay) * texel(i0 + 1, j0) + (1 - ax) * ay * texel(i0, j0 + 1) +
         ax * ay * texel(i0 + 1, j0 + 1);
}

struct Lighting {
  dvec3 ambient{0.3};                      // I_a
  dvec3 light_dir = glm::normalize(dvec3(0.3, -0.4, 1.0));  // toward the light
  dvec3 light_color{0.9};                  // I_j
  dvec3 ka{0.4}, kd{0.6}, ks{0.5};
  double m = 20.0;
  // The two parts at p with normal n: k_a I_a + I_j k_d max(n.l, 0) and
  // I_j k_s max(n.h, 0)^m (zero where n.l <= 0), Blinn-Phong with a local viewer.
  void parts(dvec3 p, dvec3 n, dvec3 eye, dvec3& diffuse, dvec3& specular) const {
    const dvec3 e = glm::normalize(eye - p);
    const double nl = glm::dot(n, light_dir);
    const dvec3 h = glm::normalize(light_dir + e);
    diffuse = ka * ambient + light_color * kd * std::max(nl, 0.0);
    specular = nl > 0 ? light_color * ks * std::pow(std::max(glm::dot(n, h), 0.0), m) : dvec3(0.0);
  }
};

dvec3 clamp01(dvec3 c) { return glm::clamp(c, dvec3(0.0), dvec3(1.0)); }

struct PlaneScene {
  Plane plane;
  Lighting light;
  Camera camera;
  PlaneScene() {
    camera.eye = glm::vec3(0.0f, -1.6f, 1.6f);
    camera.target = glm::vec3(0.0f, 0.1f, 0.0f);
    camera.up = glm::vec3(0.0f, 0.0f, 1.0f);
    camera.fov_y_deg = 60.0f;
    camera.near = 0.1f, camera.far = 10.0f;
  }

  // The plane as kCells x kCells quads; `split_material` gives the left half
  // (s < 1/2) material 1, which has no maps.
  Scene scene(const TestTexture* kd_map, const TestTexture* ks_map, bool split_material = false) const {
    Scene sc;
    Mesh& m = sc.mesh;
    const auto vid = [](int i, int j) { return static_cast<std::uint32_t>(j * (kCells + 1) + i); };
    // Left-half cells get their own vertices so the material can differ (provoking vertex).
    for (int half = 0; half < (split_material ? 2 : 1); ++half)
      for (int j = 0; j <= kCells; ++j)
        for (int i = 0; i <= kCells; ++i) {
          const double s = static_cast<double>(i) / kCells, t = static_cast<double>(j) / kCells;
          m.positions.push_back(glm::vec3(plane.point(s, t)));
          m.normals.push_back(glm::vec3(0.0f, 0.0f, 1.0f));
          m.uvs.push_back(glm::vec2(plane.uv(s, t)));
          if (split_material) m.vertex_material.push_back(static_cast<std::uint32_t>(half));
        }
    const std::uint32_t stride = (kCells + 1) * (kCells + 1);
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        const std::uint32_t o = split_material && i < kCells / 2 ? stride : 0;
        const std::uint32_t a = vid(i, j) + o, b = vid(i + 1, j) + o, c = vid(i + 1, j + 1) + o, d = vid(i, j + 1) + o;
        m.triangles.push_back({a, b, c});  // s_local >= t_local
        m.triangles.push_back({a, c, d});
      }
    Material mat;
    mat.ka = glm::vec3(light.ka), mat.kd = glm::vec3(light.kd), mat.ks = glm::vec3(light.ks);
    mat.shininess = static_cast<float>(light.m);
    Material plain = mat;
    if (kd_map) mat.map_kd = kd_map->texture;
    if (ks_map) mat.map_ks = ks_map->texture;
    m.materials = {mat};
    if (split_material) m.materials.push_back(plain);
    sc.camera = camera;
    sc.ambient = glm::vec3(light.ambient);
    sc.lights = {DirectionalLight{glm::vec3(light.light_dir), glm::vec3(light.light_color)}};
    return sc;
  }

  // The ray through the center of pixel (x + dx, y + dy) hits the plane at
  // (s, t); false if it misses [0, 1]^2.
  bool hit(double x, double y, double& s, double& t) const {
    const dvec3 eye(camera.eye), target(camera.target), up(camera.up);
    const dvec3 f = glm::normalize(target - eye), r = glm::normalize(glm::cross(f, up)), u = glm::cross(r, f);
    const double th = std::tan(camera.fov_y_deg * 3.14159265358979323846 / 360.0), aspect = double{kW} / kH;
    const double nx = 2.0 * (x + 0.5) / kW - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / kH;  // row 0 at the top
    const dvec3 dir = f + nx * th * aspect * r + ny * th * u;
    if (!(dir.z < 0.0)) return false;
    const double k = -eye.z / dir.z;
    const dvec3 p = eye + k * dir;
    s = (p.x + 1.0) / 2.0, t = (p.y + 1.0) / 2.0;
    // In front of the near plane (with a margin: clipped pieces have a new edge there).
    if (glm::dot(p - eye, f) < camera.near * 1.02) return false;
    return s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0;
  }

  // Triangle index of (s, t) and its barycentrics over the triangle's vertices.
  int triangle(double s, double t, dvec3& bary, dvec2 (&st)[3]) const {
    const int i = std::min(kCells - 1, static_cast<int>(s * kCells)), j = std::min(kCells - 1, static_cast<int>(t * kCells));
    const double fs = s * kCells - i, ft = t * kCells - j;
    const dvec2 a(i, j), b(i + 1, j), c(i + 1, j + 1), d(i, j + 1);
    if (fs >= ft) {
      bary = dvec3(1 - fs, fs - ft, ft);
      st[0] = a, st[1] = b, st[2] = c;
      return 2 * (j * kCells + i);
    }
    bary = dvec3(1 - ft, fs, ft - fs);  // over a, c, d
    st[0] = a, st[1] = c, st[2] = d;
    return 2 * (j * kCells + i) + 1;
  }

  // Pixels whose center and 8 neighbours all hit the plane inside one
  // triangle (or, when `same_triangle` is false, just the plane): at least a
  // pixel from every silhouette (and edge, for flat's per-face parts).
  bool interior(int x, int y, bool same_triangle) const {
    int tri = -1;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        double s = 0, t = 0;
        if (!hit(x + dx, y + dy, s, t)) return false;
        if (s < 1e-3 || s > 1 - 1e-3 || t < 1e-3 || t > 1 - 1e-3) return false;
        dvec3 b;
        dvec2 st[3];
        const int k = triangle(s, t, b, st);
        if (same_triangle && tri >= 0 && k != tri) return false;
        tri = k;
      }
    return true;
  }
};

enum class Ref { flat, gouraud, phong };

// The textured color the pipeline should produce at pixel (x, y).
dvec3 expected(const PlaneScene& su, Ref mode, const TestTexture& kd_map, const TestTexture* ks_map, int x, int y) {
  double s = 0, t = 0;
  EXPECT_TRUE(su.hit(x, y, s, t));
  const dvec3 eye(su.camera.eye), n(0, 0, 1);
  const dvec3 T = reference_bilinear(kd_map, su.plane.uv(s, t));
  const dvec3 Ts = ks_map ? reference_bilinear(*ks_map, su.plane.uv(s, t)) : dvec3(1.0);
  dvec3 d(0.0), sp(0.0);
  const auto at = [&](dvec2 cell) { return su.plane.point(cell.x / kCells, cell.y / kCells); };
  dvec3 bary;
  dvec2 st[3];
  su.triangle(s, t, bary, st);
  switch (mode) {
    case Ref::phong: su.light.parts(su.plane.point(s, t), n, eye, d, sp); break;
    case Ref::gouraud: {  // parts clamped per vertex, interpolated (perspective-correct = exact on the plane)
      d = sp = dvec3(0.0);
      for (int k = 0; k < 3; ++k) {
        dvec3 dk, sk;
        su.light.parts(at(st[k]), n, eye, dk, sk);
        d += bary[k] * clamp01(dk);
        sp += bary[k] * clamp01(sk);
      }
      break;
    }
    case Ref::flat:  // parts at the centroid, face normal
      su.light.parts((at(st[0]) + at(st[1]) + at(st[2])) / 3.0, n, eye, d, sp);
      break;
  }
  return clamp01(T * d + Ts * sp);
}

// The largest difference from the reference over interior pixels, and how many were compared.
double max_error(const PlaneScene& su, Ref mode, const Frame& f, const TestTexture& kd_map, const TestTexture* ks_map,
                 int& compared, std::string& worst) {
  double err = 0;
  compared = 0;
  for (int y = 1; y + 1 < kH; ++y)
    for (int x = 1; x + 1 < kW; ++x) {
      if (!su.interior(x, y, mode == Ref::flat)) continue;
      const dvec3 want = expected(su, mode, kd_map, ks_map, x, y);
      const glm::vec3 got = f.color[f.index(x, y)];
      const double e = std::max({std::fabs(got.x - want.x), std::fabs(got.y - want.y), std::fabs(got.z - want.z)});
      if (e > err) {
        err = e;
        worst = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): got " + std::to_string(got.x) + " " +
                std::to_string(got.y) + " " + std::to_string(got.z) + ", want " + std::to_string(want.x) + " " +
                std::to_string(want.y) + " " + std::to_string(want.z);
      }
      ++compared;
    }
  return err;
}

RenderSettings settings(Shading mode) {
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.shading = mode, rs.threads = 1;
  return rs;
}

struct ModeCase {
  Shading shading;
  Ref ref;
  const char* name;
};
const ModeCase kModes[] = {{Shading::flat, Ref::flat, "flat"}, {Shading::gouraud, Ref::gouraud, "gouraud"},
                           {Shading::phong, Ref::phong, "phong"}};

// lambda of the magnified plane, from the exact UV's finite differences: the
// reference above samples level 0 only, so the scene must be magnified.
double reference_lambda(const PlaneScene& su, int texels, int x, int y) {
  const double h = 1e-3;
  double s0 = 0, t0 = 0, s1 = 0, t1 = 0, s2 = 0, t2 = 0;
  su.hit(x, y, s0, t0), su.hit(x + h, y, s1, t1), su.hit(x, y + h, s2, t2);
  const dvec2 uv = su.plane.uv(s0, t0);
  const dvec2 dx = (su.plane.uv(s1, t1) - uv) / h * double(texels), dy = (su.plane.uv(s2, t2) - uv) / h * double(texels);
  return std::log2(std::max(glm::length(dx), glm::length(dy)));
}

}  // namespace

TEST(TextureRender, MagnifiedCheckerMatchesAnIndependentPerPixelComputation) {
  const PlaneScene su;
  const TestTexture kd = checker(8, 8, glm::vec3(0.95f, 0.3f, 0.1f), glm::vec3(0.1f, 0.35f, 0.9f));
  const TestTexture ks = noise(4, 4, 7);  // map_Ks: scales the specular part only
  double max_lambda = -1e9;
  for (int y = 1; y + 1 < kH; ++y)
    for (int x = 1; x + 1 < kW; ++x)
      if (su.interior(x, y, false)) max_lambda = std::max(max_lambda, reference_lambda(su, 8, x, y));
  ASSERT_LT(max_lambda, 0.0) << "the scene must be magnified everywhere for a level-0 reference";
  // UVs run from -0.75 to 1.75 and -0.5 to 2.0: wrapping in both directions.
  for (const ModeCase& mc : kModes)
    for (const TestTexture* ks_map : {static_cast<const TestTexture*>(nullptr), &ks}) {
      SCOPED_TRACE(std::string(mc.name) + (ks_map ? " with map_Ks" : ""));
      const Frame f = render(su.scene(&kd, ks_map), settings(mc.shading));
      int compared = 0;
      std::string worst;
      const double err = max_error(su, mc.ref, f, kd, ks_map, compared, worst);
      // (flat compares only pixels a pixel away from every triangle edge)
      EXPECT_GT(compared, kW * kH / (mc.ref == Ref::flat ? 8 : 4)) << "the plane should fill a good part of the frame";
      std::printf("  %s%s: max error %.2e over %d interior pixels\n", mc.name, ks_map ? " with map_Ks" : "", err, compared);
      EXPECT_LE(err, 1.0 / 255.0) << "worst " << worst;
      if (mc.ref == Ref::gouraud) {  // the references tell the modes apart: Gouraud's highlight is not Phong's
        EXPECT_GT(max_error(su, Ref::phong, f, kd, ks_map, compared, worst), 2.0 / 255.0);
      }
    }
}

// The same with the near plane cutting through the plane: the clipped pieces'
// UVs (and their derivatives) come from the clip weights.
TEST(TextureRender, NearClippedPlaneMatchesTheReference) {
  PlaneScene su;
  su.camera.near = 1.9f;
  const TestTexture kd = checker(8, 8, glm::vec3(0.95f, 0.3f, 0.1f), glm::vec3(0.1f, 0.35f, 0.9f));
  for (const ModeCase& mc : kModes) {
    SCOPED_TRACE(mc.name);
    Renderer r(settings(mc.shading));
    const Frame& f = r.render(su.scene(&kd, nullptr));
    EXPECT_GT(r.stats().triangles_clipped, 0u) << "the near plane should cut the plane";
    int compared = 0;
    std::string worst;
    const double err = max_error(su, mc.ref, f, kd, nullptr, compared, worst);
    EXPECT_GT(compared, kW * kH / 16);
    EXPECT_LE(err, 1.0 / 255.0) << "worst " << worst;
  }
}

// The check above can fail: affine (screen-space) UVs on the tilted plane are
// far off the exact perspective-correct ones.
TEST(TextureRender, AffineInterpolationIsCaughtByTheReference) {
  const PlaneScene su;
  const TestTexture kd = checker(8, 8, glm::vec3(0.95f, 0.3f, 0.1f), glm::vec3(0.1f, 0.35f, 0.9f));
  RenderSettings rs = settings(Shading::phong);
  rs.perspective_correct = false;
  const Frame f = render(su.scene(&kd, nullptr), rs);
  int compared = 0;
  std::string worst;
  const double err = max_error(su, Ref::phong, f, kd, nullptr, compared, worst);
  EXPECT_GT(err, 0.1) << "affine UVs should be visibly wrong; worst " << worst;
}

// Minified: trilinear, against shadelab's sampler given this test's own lambda
// (log2 of the larger screen-space UV derivative in texels, from the exact UV).
TEST(TextureRender, MinifiedUsesTrilinearAtOpenGLsLambda) {
  PlaneScene su;
  su.plane.uv0 = dvec2(0.1, 0.2);
  su.plane.uv_scale = 6.0;
  const TestTexture kd = noise(64, 64, 3);
  const Frame f = render(su.scene(&kd, nullptr), settings(Shading::phong));
  int compared = 0, minified = 0;
  double err = 0;
  for (int y = 1; y + 1 < kH; ++y)
    for (int x = 1; x + 1 < kW; ++x) {
      if (!su.interior(x, y, false)) continue;
      double s = 0, t = 0;
      su.hit(x, y, s, t);
      const double lambda = reference_lambda(su, 64, x, y);
      minified += lambda > 0.5 ? 1 : 0;
      const glm::vec4 T = sample_texture(*kd.texture, glm::vec2(su.plane.uv(s, t)), static_cast<float>(lambda));
      dvec3 d(0.0), sp(0.0);
      su.light.parts(su.plane.point(s, t), dvec3(0, 0, 1), dvec3(su.camera.eye), d, sp);
      const dvec3 want = clamp01(dvec3(T.x, T.y, T.z) * d + sp);
      const glm::vec3 got = f.color[f.index(x, y)];
      err = std::max({err, std::fabs(got.x - want.x), std::fabs(got.y - want.y), std::fabs(got.z - want.z)});
      ++compared;
    }
  EXPECT_GT(minified, compared / 2) << "most of the plane should be minified";
  EXPECT_LE(err, 1.0 / 255.0);
  // Level 0 alone (no mipmapping) would be far off on random texels.
  double err0 = 0;
  for (int y = 1; y + 1 < kH; ++y)
    for (int x = 1; x + 1 < kW; ++x) {
      if (!su.interior(x, y, false) || reference_lambda(su, 64, x, y) < 2.0) continue;
      double s = 0, t = 0;
      su.hit(x, y, s, t);
      dvec3 d(0.0), sp(0.0);
      su.light.parts(su.plane.point(s, t), dvec3(0, 0, 1), dvec3(su.camera.eye), d, sp);
      const dvec3 want0 = clamp01(reference_bilinear(kd, su.plane.uv(s, t)) * d + sp);
      const glm::vec3 got = f.color[f.index(x, y)];
      err0 = std::max({err0, std::fabs(got.x - want0.x), std::fabs(got.y - want0.y), std::fabs(got.z - want0.z)});
    }
  EXPECT_GT(err0, 0.05) << "minified pixels should not match level 0";
}

TEST(TextureRender, TexturedFramesAreBitIdenticalAcrossThreadsTilesAndIsa) {
  const PlaneScene su;
  const TestTexture kd = noise(32, 32, 11);
  const TestTexture ks = checker(4, 4, glm::vec3(1.0f), glm::vec3(0.2f));
  const Scene scene = su.scene(&kd, &ks, true);
  for (const ModeCase& mc : kModes)
    for (TwoSided two : {TwoSided::off, TwoSided::on}) {
      SCOPED_TRACE(std::string(mc.name) + " two-sided " + two_sided_name(two));
      RenderSettings rs = settings(mc.shading);
      rs.two_sided = two;
      const KernelIsa saved = kernel_isa();
      set_kernel_isa(KernelIsa::baseline);
      const Frame ref = render(scene, rs);
      set_kernel_isa(saved);
      shadelab::testing::for_each_frame_variant(scene, rs, mc.name, [&](const Frame& f, const std::string& where) {
        EXPECT_EQ(0, std::memcmp(f.color.data(), ref.color.data(), ref.color.size() * sizeof(ref.color[0]))) << where;
      });
    }
}

// textures = false, a mesh without UVs, and a material without maps all give
// exactly the untextured image.
TEST(TextureRender, UntexturedPathsAreUnchangedBitForBit) {
  const PlaneScene su;
  const TestTexture kd = checker(8, 8, glm::vec3(0.95f, 0.3f, 0.1f), glm::vec3(0.1f, 0.35f, 0.9f));
  const TestTexture ks = noise(4, 4, 5);
  const auto same = [](const Frame& a, const Frame& b) {
    return std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(a.color[0])) == 0;
  };
  for (const ModeCase& mc : kModes)
    for (TwoSided two : {TwoSided::off, TwoSided::on}) {
      SCOPED_TRACE(std::string(mc.name) + " two-sided " + two_sided_name(two));
      RenderSettings rs = settings(mc.shading);
      rs.two_sided = two;
      const Frame plain = render(su.scene(nullptr, nullptr), rs);
      RenderSettings off = rs;
      off.textures = false;
      const Frame textured = render(su.scene(&kd, &ks), rs);
      EXPECT_FALSE(same(textured, plain)) << "the maps should change the image";
      EXPECT_TRUE(same(render(su.scene(&kd, &ks), off), plain)) << "textures = false";
      Scene no_uvs = su.scene(&kd, &ks);
      no_uvs.mesh.uvs.clear();
      EXPECT_TRUE(same(render(no_uvs, rs), plain)) << "a mesh without UVs";
      // Left half without maps: its pixels equal the untextured render's.
      const Frame mixed = render(su.scene(&kd, &ks, true), rs);
      const Frame mixed_plain = render(su.scene(&kd, &ks, true), off);
      int left = 0, differ = 0, right_changed = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          double s = 0, t = 0;
          if (!su.interior(x, y, false) || !su.hit(x, y, s, t)) continue;
          const std::size_t i = mixed.index(x, y);
          if (s < 0.5 - 0.02) {
            ++left;
            differ += std::memcmp(&mixed.color[i], &mixed_plain.color[i], sizeof(glm::vec3)) != 0 ? 1 : 0;
          } else if (s > 0.5 + 0.02) {
            right_changed += std::memcmp(&mixed.color[i], &mixed_plain.color[i], sizeof(glm::vec3)) != 0 ? 1 : 0;
          }
        }
      EXPECT_GT(left, 100);
      EXPECT_EQ(differ, 0) << "pixels of the material without maps changed";
      EXPECT_GT(right_changed, 100) << "the textured half should be textured";
    }
}

TEST(TextureRender, UvCountMismatchIsRejected) {
  const PlaneScene su;
  const TestTexture kd = checker(2, 2, glm::vec3(1.0f), glm::vec3(0.0f));
  Scene sc = su.scene(&kd, nullptr);
  sc.mesh.uvs.pop_back();
  EXPECT_THROW(render(sc, settings(Shading::phong)), std::invalid_argument);
}

// Non-finite and huge texture coordinates: finite colors in [0, 1], no crash.
TEST(TextureRender, HostileUvsGiveFiniteColors) {
  const PlaneScene su;
  const TestTexture kd = noise(16, 16, 9);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e30f, -3e9f})
    for (const ModeCase& mc : kModes) {
      SCOPED_TRACE(std::string(mc.name) + " uv " + std::to_string(bad));
      Scene sc = su.scene(&kd, &kd);
      for (std::size_t i = 0; i < sc.mesh.uvs.size(); i += 3) sc.mesh.uvs[i] = glm::vec2(bad, 0.25f);
      const Frame f = render(sc, settings(mc.shading));
      int covered = 0;
      bool ok = true;
      for (std::size_t i = 0; i < f.color.size(); ++i) {
        covered += f.coverage[i];
        for (int c = 0; c < 3; ++c) ok &= f.color[i][c] >= 0.0f && f.color[i][c] <= 1.0f;  // false for NaN
      }
      EXPECT_TRUE(ok);
      EXPECT_GT(covered, 0);
    }
}
