// Exactness of perspective-correct interpolation against the closed form.
//
// One triangle whose three vertices carry pure red, green and blue (one
// ambient-only material each, I_a = 1), rendered in Gouraud mode: the color
// of a pixel is then exactly the triple of interpolation weights. The
// vertices project onto exact multiples of 1/256 pixel, so snapping adds no
// error, and the weights can be compared with the barycentrics of the point
// where the pixel center's ray meets the triangle.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>

#include "shadelab/render.h"

using namespace shadelab;
using glm::dvec3;
using glm::vec3;

namespace {

constexpr int kSize = 256;

Scene rgb_triangle() {
  Scene s;
  // Camera at the origin looking down -Z with a 90 degree fov: x_window = (x/-z + 1) * 128.
  s.camera.eye = vec3(0), s.camera.target = vec3(0, 0, -1), s.camera.fov_y_deg = 90, s.camera.near = 0.5f, s.camera.far = 20;
  s.mesh.positions = {vec3(-1, -1, -2), vec3(3, -1, -4), vec3(0, 3, -6)};  // window (64,192), (224,160), (128,64)
  s.mesh.normals.assign(3, vec3(0, 0, 1));
  s.mesh.vertex_material = {0, 1, 2};
  s.mesh.triangles = {{0, 1, 2}};
  for (vec3 c : {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}) {
    Material m;
    m.ka = c, m.kd = m.ks = vec3(0);
    s.mesh.materials.push_back(m);
  }
  s.ambient = vec3(1);
  return s;
}

// Barycentrics (w.r.t. vertices 0, 1, 2) of the hit of the ray through the
// center of pixel (x, y) with the triangle's plane.
dvec3 closed_form(const Scene& s, int x, int y) {
  const dvec3 d(((x + 0.5) / kSize) * 2 - 1, 1 - ((y + 0.5) / kSize) * 2, -1);  // tan(45) = 1
  const dvec3 a(s.mesh.positions[0]), b(s.mesh.positions[1]), c(s.mesh.positions[2]);
  const dvec3 n = glm::cross(b - a, c - a);
  const dvec3 p = d * (glm::dot(n, a) / glm::dot(n, d));
  const double area = glm::dot(n, n);
  return {glm::dot(glm::cross(c - b, p - b), n) / area, glm::dot(glm::cross(a - c, p - c), n) / area,
          glm::dot(glm::cross(b - a, p - a), n) / area};
}

}  // namespace

TEST(Interpolation, PerspectiveCorrectWeightsMatchTheClosedForm) {
  const Scene s = rgb_triangle();
  RenderSettings rs;
  rs.width = rs.height = kSize, rs.shading = Shading::gouraud;
  rs.terms = Terms{true, false, false};
  const Frame f = render(s, rs);
  int covered = 0;
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!f.coverage[f.index(x, y)]) continue;
      ++covered;
      const dvec3 want = closed_form(s, x, y);
      const vec3 got = f.color[f.index(x, y)];
      worst = std::max({worst, std::fabs(got.r - want.x), std::fabs(got.g - want.y), std::fabs(got.b - want.z)});
    }
  EXPECT_GT(covered, 8000);
  EXPECT_LT(worst, 2e-6) << "float rounding only";
}

TEST(Interpolation, AffineTeachingModeIsVisiblyWrong) {
  // Screen-space (affine) weights ignore the depth change from 2 to 6 along
  // the triangle: the error is large, which is what the teaching switch shows.
  const Scene s = rgb_triangle();
  RenderSettings rs;
  rs.width = rs.height = kSize, rs.shading = Shading::gouraud, rs.perspective_correct = false;
  rs.terms = Terms{true, false, false};
  const Frame f = render(s, rs);
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (f.coverage[f.index(x, y)]) {
        const dvec3 want = closed_form(s, x, y);
        worst = std::max(worst, std::fabs(f.color[f.index(x, y)].r - want.x));
      }
  EXPECT_GT(worst, 0.1);
}

TEST(Interpolation, DepthMatchesTheRayHitsWindowDepth) {
  // Window depth of a plane is affine in window coordinates: at a few pixel
  // centers it equals the exact window depth of the ray hit.
  const Scene s = rgb_triangle();
  RenderSettings rs;
  rs.width = rs.height = kSize, rs.shading = Shading::mask;
  const Frame f = render(s, rs);
  const double n = 0.5, fa = 20;
  for (auto [x, y] : {std::pair{128, 128}, std::pair{100, 150}, std::pair{180, 150}}) {
    ASSERT_TRUE(f.coverage[f.index(x, y)]) << x << "," << y;
    const dvec3 b = closed_form(s, x, y);
    const dvec3 p = b.x * dvec3(s.mesh.positions[0]) + b.y * dvec3(s.mesh.positions[1]) + b.z * dvec3(s.mesh.positions[2]);
    const double zndc = (fa + n) / (fa - n) + 2 * fa * n / ((fa - n) * p.z);
    EXPECT_NEAR(f.depth[f.index(x, y)], (zndc + 1) / 2, 1e-6) << x << "," << y;
  }
}

// Phong where the interpolated normal cancels out (here: every vertex normal
// is zero) shades with the true face normal, in every instruction-set
// variant: the same image, to 1/255, as vertex normals equal to the face
// normal, and nowhere black or NaN.
TEST(Interpolation, CancelledNormalsFallBackToTheFaceNormal) {
  Scene s = rgb_triangle();
  s.mesh.vertex_material.clear();
  s.mesh.materials = {Material{}};
  PointLight light;
  light.position = vec3(0.5f, 0.5f, 2.0f);
  s.lights = {Light{light}};
  const vec3 face = glm::normalize(glm::cross(s.mesh.positions[1] - s.mesh.positions[0],
                                              s.mesh.positions[2] - s.mesh.positions[0]));
  RenderSettings rs;
  rs.width = rs.height = 96, rs.shading = Shading::phong;
  s.mesh.normals.assign(3, face);
  const Frame ref = render(s, rs);
  s.mesh.normals.assign(3, vec3(0));
  const Frame f = render(s, rs);
  int covered = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    ASSERT_EQ(f.coverage[i], ref.coverage[i]);
    if (!f.coverage[i]) continue;
    ++covered;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(f.color[i][c]));
      EXPECT_NEAR(f.color[i][c], ref.color[i][c], 1.0f / 255.0f) << "pixel " << i;
    }
    EXPECT_GT(f.color[i].x, Material{}.ka.x) << "lit beyond ambient at pixel " << i;  // the light faces the front
  }
  EXPECT_GT(covered, 500);
}
