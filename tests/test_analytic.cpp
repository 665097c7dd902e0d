// Analytic ground truth: exactness of the ray-cast shapes, and the
// convergence of each shading mode toward them as tessellation grows.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/trigonometric.hpp>

#include "analytic/ray_shapes.h"
#include "shadelab/analytic.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "lecture_equation.h"
#include "shadelab/render.h"

using namespace shadelab;
using glm::dvec3;
using glm::vec3;

namespace {

Scene lit_scene() {
  Scene s;
  Material m;
  m.ka = vec3(0.1f), m.kd = vec3(0.8f, 0.3f, 0.2f), m.ks = vec3(0.6f), m.shininess = 40;
  s.mesh.materials = {m};
  s.camera.eye = vec3(0, 0, 3), s.camera.target = vec3(0);
  s.lights = {PointLight{vec3(3, 4, 5), vec3(1), vec3(1, 0, 0)}, DirectionalLight{vec3(-1, -0.2f, 0.3f), vec3(0.2f, 0.2f, 0.4f)}};
  return s;
}


Image to_image(const Frame& f) {
  Image im;
  im.width = f.width, im.height = f.height, im.rgb = f.color;
  return im;
}

}  // namespace

TEST(Analytic, ParsesShapes) {
  const AnalyticShape s = parse_shape("sphere:1,2,3,0.5");
  EXPECT_EQ(s.kind, AnalyticShape::Kind::sphere);
  EXPECT_EQ(s.center, vec3(1, 2, 3));
  EXPECT_EQ(s.radius, 0.5f);
  EXPECT_EQ(parse_shape("torus:0,0,0,1,0.25").minor_radius, 0.25f);
  EXPECT_EQ(shape_to_string(parse_shape("plane:0,-1,0,4")), "plane:0,-1,0,4");
  EXPECT_THROW(parse_shape("sphere:0,0,0"), UsageError);
  EXPECT_THROW(parse_shape("sphere:0,0,0,-1"), UsageError);
  EXPECT_THROW(parse_shape("cone:0,0,0,1"), UsageError);
  EXPECT_THROW(parse_shape("torus:0,0,0,1,2"), UsageError);
  EXPECT_THROW(parse_shape("sphere:0,0,0,1x"), UsageError);
}

TEST(Analytic, QuarticRootsAreFoundToFullPrecision) {
  // (t-1)(t-2)(t-3)(t-5) = t^4 - 11 t^3 + 41 t^2 - 61 t + 30
  const double c[5] = {30, -61, 41, -11, 1};
  double r[4];
  ASSERT_EQ(quartic_roots_in(c, 0, 10, r), 4);
  EXPECT_NEAR(r[0], 1, 1e-12);
  EXPECT_NEAR(r[1], 2, 1e-12);
  EXPECT_NEAR(r[2], 3, 1e-12);
  EXPECT_NEAR(r[3], 5, 1e-12);
  ASSERT_EQ(quartic_roots_in(c, 2.5, 4, r), 1);
  EXPECT_NEAR(r[0], 3, 1e-12);
  const double none[5] = {1, 0, 1, 0, 1};  // t^4 + t^2 + 1 > 0
  EXPECT_EQ(quartic_roots_in(none, -10, 10, r), 0);
}

TEST(Analytic, TorusHitsLieOnTheSurfaceWithPerpendicularNormals) {
  const AnalyticShape torus = parse_shape("torus:0,0,0,1,0.3");
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const double a = i * 0.0314;
    const dvec3 o(3 * std::cos(a), 0.7 * std::sin(3 * a), 3 * std::sin(a));
    const dvec3 d = glm::normalize(dvec3(0.1 * std::sin(7 * a), 0.05, 0) - o);
    RayHit h;
    if (!intersect(torus, o, d, 0, 100, h)) continue;
    ++hits;
    const dvec3 p = o + h.t * d;
    const double ring = std::sqrt(p.x * p.x + p.z * p.z);
    EXPECT_NEAR(std::hypot(ring - 1.0, p.y), double(0.3f), 1e-9);  // distance to the core circle = r (a float)
    EXPECT_NEAR(glm::length(h.n), 1.0, 1e-12);
    EXPECT_LT(glm::dot(h.n, d), 0.0);  // the first hit faces the ray
  }
  EXPECT_GT(hits, 150);
}

TEST(Analytic, SphereMatchesTheEquationWithinOneLsbOnInteriorPixels) {
  // "Done when": the analytic sphere matches an independent evaluation of the
  // equation to within 1/255 on all covered interior pixels.
  Scene s = lit_scene();
  RenderSettings rs;
  rs.width = 160, rs.height = 120;
  Frame f;
  render_analytic(parse_shape("sphere:0,0,0,1"), s, rs, f);
  int compared = 0;
  double worst = 0;
  const double tan_half = std::tan(glm::radians(22.5)), aspect = 160.0 / 120.0;
  for (int y = 0; y < rs.height; ++y)
    for (int x = 0; x < rs.width; ++x) {
      // Independent ray: camera at (0,0,3) looking down -Z, so view = world shifted.
      const dvec3 d = glm::normalize(dvec3(((x + 0.5) / 160 * 2 - 1) * tan_half * aspect, (1 - (y + 0.5) / 120 * 2) * tan_half, -1));
      const dvec3 o(0, 0, 3);
      const double b = glm::dot(o, d), c = glm::dot(o, o) - 1, disc = b * b - c;
      const bool hit = disc > 0;
      ASSERT_EQ(f.coverage[f.index(x, y)] != 0, hit) << x << "," << y;
      if (!hit || disc < 0.01) continue;  // the silhouette ring is not "interior"
      const dvec3 p = o + (-b - std::sqrt(disc)) * d;
      const dvec3 want = lecture_equation(s, p, glm::normalize(p));
      const vec3 got = f.color[f.index(x, y)];
      worst = std::max({worst, std::fabs(got.r - want.r), std::fabs(got.g - want.g), std::fabs(got.b - want.b)});
      ++compared;
    }
  EXPECT_GT(compared, 4000);
  EXPECT_LT(worst, 1.0 / 255);
}

TEST(Analytic, DepthIsTheTrueWindowDepth) {
  Scene s = lit_scene();
  RenderSettings rs;
  rs.width = 9, rs.height = 9, rs.shading = Shading::mask;
  Frame f;
  render_analytic(parse_shape("sphere:0,0,0,1"), s, rs, f);
  // The center pixel's ray hits the sphere at z = 1, view depth 2.
  const double n = s.camera.near, fa = s.camera.far, ze = -2.0;
  const double zndc = (fa + n) / (fa - n) + 2 * fa * n / ((fa - n) * ze);
  EXPECT_NEAR(f.depth[f.index(4, 4)], (zndc + 1) / 2, 1e-6);
  EXPECT_EQ(f.depth[f.index(0, 0)], 1.0f);
}

TEST(Analytic, MeshModesConvergeTowardTheTruth) {
  // RMSE against the analytic sphere over the pixels both cover. Phong's
  // error must fall as the tessellation grows; at equal tessellation Gouraud
  // is worse than Phong, and flat worse than both.
  Scene s = lit_scene();
  RenderSettings rs;
  rs.width = 200, rs.height = 150;
  Frame truth;
  render_analytic(parse_shape("sphere:0,0,0,1"), s, rs, truth);
  const Image ti = to_image(truth);
  const Coverage tc(truth.coverage.begin(), truth.coverage.end());
  double previous_phong = 1e9;
  for (int seg : {8, 16, 32, 64}) {
    s.mesh = make_uv_sphere(vec3(0), 1.0f, seg, seg / 2);
    s.mesh.materials = lit_scene().mesh.materials;
    double rmse[3];
    int k = 0;
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      rs.shading = mode;
      const Frame f = render(s, rs);
      rmse[k++] = diff_images(to_image(f), ti, Coverage(f.coverage.begin(), f.coverage.end()), tc).rmse;
    }
    EXPECT_GT(rmse[0], rmse[1]) << "flat vs gouraud at " << seg;
    EXPECT_GT(rmse[1], rmse[2]) << "gouraud vs phong at " << seg;
    EXPECT_LT(rmse[2], previous_phong) << "phong must improve at " << seg;
    previous_phong = rmse[2];
  }
  EXPECT_LT(previous_phong, 0.01);  // 64x32 segments: phong within 1% RMSE of the truth
}
