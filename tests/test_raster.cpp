// Rasterization rules: fill rule and watertightness by hit counting (as the
// conformance suites do), depth test, clipping, determinism.
#include <gtest/gtest.h>

#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "hit_counts.h"
#include "pipeline/rasterizer.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

using shadelab::testing::hit_counts;

// A grid of (n+1)^2 shared vertices spanning NDC [-s, s]^2 at depth 0, with
// interior vertices jittered, split into 2 n^2 triangles with random diagonals.
Mesh jittered_grid(int n, float s, float jitter, std::mt19937& rng, bool snap_to_centers, int w, int h) {
  Mesh m;
  std::uniform_real_distribution<float> u(-jitter, jitter);
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      float x = -s + 2.0f * s * static_cast<float>(i) / static_cast<float>(n);
      float y = -s + 2.0f * s * static_cast<float>(j) / static_cast<float>(n);
      if (i > 0 && i < n && j > 0 && j < n) x += u(rng), y += u(rng);
      if (snap_to_centers) {  // put vertices exactly on pixel centers: the hardest case for the fill rule
        const float px = std::floor((x * 0.5f + 0.5f) * static_cast<float>(w)) + 0.5f;
        const float py = std::floor((y * 0.5f + 0.5f) * static_cast<float>(h)) + 0.5f;
        x = px / static_cast<float>(w) * 2.0f - 1.0f;
        y = py / static_cast<float>(h) * 2.0f - 1.0f;
      }
      m.positions.emplace_back(x, y, 0.0f);
      m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
  auto id = [n](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (coin(rng)) {
        m.triangles.emplace_back(a, b, c);
        m.triangles.emplace_back(a, c, d);
      } else {
        m.triangles.emplace_back(a, b, d);
        m.triangles.emplace_back(b, c, d);
      }
    }
  // A valid test mesh never folds over: every triangle keeps its CCW winding.
  for (const auto& t : m.triangles) {
    const glm::vec3 e1 = m.positions[t.y] - m.positions[t.x], e2 = m.positions[t.z] - m.positions[t.x];
    EXPECT_GT(e1.x * e2.y - e1.y * e2.x, 0.0f) << "jitter too large for a valid mesh";
  }
  return m;
}

}  // namespace

TEST(Raster, JitteredGridHitsEveryPixelExactlyOnce) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 61 + trial, h = 47 + 2 * trial;
    // The grid spans past the image, so every pixel is inside the mesh.
    const int n = 7 + trial % 5;
    const Mesh m = jittered_grid(n, 1.2f, 0.2f * 2.4f / static_cast<float>(n), rng, false, w, h);
    const auto hits = hit_counts(m, w, h);
    for (int i = 0; i < w * h; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "trial " << trial << " pixel " << i % w << "," << i / w;
  }
}

TEST(Raster, VerticesOnPixelCentersStillWatertight) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 40 + trial, h = 33 + trial;
    const Mesh m = jittered_grid(6, 1.3f, 0.2f * 2.6f / 6.0f, rng, true, w, h);
    const auto hits = hit_counts(m, w, h);
    for (int i = 0; i < w * h; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "trial " << trial << " pixel " << i % w << "," << i / w;
  }
}

TEST(Raster, FanAroundPixelCenterHitsOnce) {
  // 16 triangles meeting at a vertex placed exactly on a pixel center, and
  // every outer vertex on a pixel edge or center: the shared center pixel and
  // all pixels along the spokes must be owned by exactly one triangle.
  const int w = 32, h = 32;
  Mesh m;
  auto ndc = [&](float px, float py) { return glm::vec3(px / w * 2 - 1, py / h * 2 - 1, 0); };
  m.positions.push_back(ndc(16.5f, 16.5f));
  const int spokes = 16;
  for (int k = 0; k < spokes; ++k) {
    const float a = 6.2831853f * static_cast<float>(k) / spokes;
    m.positions.push_back(ndc(16.5f + std::round(40 * std::cos(a)), 16.5f + std::round(40 * std::sin(a))));
  }
  m.normals.assign(m.positions.size(), glm::vec3(0, 0, 1));
  for (int k = 0; k < spokes; ++k)
    m.triangles.emplace_back(0u, static_cast<unsigned>(1 + k), static_cast<unsigned>(1 + (k + 1) % spokes));
  const auto hits = hit_counts(m, w, h);
  for (int i = 0; i < w * h; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "pixel " << i % w << "," << i / w;
}

TEST(Raster, TopLeftRuleOnAxisAlignedSquare) {
  // A square whose edges lie exactly on pixel centers, x in [2.5, 6.5], y in [1.5, 4.5]
  // (window coordinates, y down): the top and left edges own their centers,
  // the bottom and right ones do not -> columns 2..5, rows 1..3.
  const int w = 10, h = 8;
  Mesh m;
  auto ndc = [&](float px, float py) { return glm::vec3(px / w * 2 - 1, 1 - py / h * 2, 0); };
  m.positions = {ndc(2.5f, 1.5f), ndc(6.5f, 1.5f), ndc(6.5f, 4.5f), ndc(2.5f, 4.5f)};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto hits = hit_counts(m, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int expect = (x >= 2 && x <= 5 && y >= 1 && y <= 3) ? 1 : 0;
      EXPECT_EQ(hits[static_cast<std::size_t>(y * w + x)], expect) << x << "," << y;
    }
}

TEST(Raster, HugeTrianglesUseExactWideEdges) {
  // Triangles far larger than the image (through the guard band): the
  // 64-bit path must agree with the fill rule as exactly as the 32-bit one.
  std::mt19937 rng(7);
  const int w = 50, h = 40;
  for (float extent : {60.0f, 5000.0f}) {  // inside the guard band, then clipped by it
    Mesh m = jittered_grid(2, extent, extent / 12, rng, false, w, h);
    const auto hits = hit_counts(m, w, h);
    for (int i = 0; i < w * h; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "extent " << extent << " pixel " << i;
  }
}

// ---- through the whole renderer ----------------------------------------

namespace {

Scene quad_scene(float z_near_quad, float z_far_quad) {
  // Two overlapping screen-filling quads at different view depths, given in
  // world space in front of a camera at the origin looking down -Z.
  Scene s;
  s.camera.eye = glm::vec3(0.0f);
  s.camera.target = glm::vec3(0, 0, -1);
  s.camera.near = 0.5f;
  s.camera.far = 50.0f;
  auto add_quad = [&](float z, unsigned mat) {
    const unsigned b = static_cast<unsigned>(s.mesh.positions.size());
    const float e = 10.0f * -z;
    for (glm::vec3 p : {glm::vec3(-e, -e, z), glm::vec3(e, -e, z), glm::vec3(e, e, z), glm::vec3(-e, e, z)}) {
      s.mesh.positions.push_back(p);
      s.mesh.normals.emplace_back(0, 0, 1);
      s.mesh.vertex_material.push_back(mat);
    }
    s.mesh.triangles.emplace_back(b, b + 1, b + 2);
    s.mesh.triangles.emplace_back(b, b + 2, b + 3);
  };
  add_quad(z_far_quad, 0);
  add_quad(z_near_quad, 1);
  Material red, green;
  red.ka = glm::vec3(1, 0, 0), red.kd = red.ks = glm::vec3(0);
  green.ka = glm::vec3(0, 1, 0), green.kd = green.ks = glm::vec3(0);
  s.mesh.materials = {red, green};
  return s;
}

}  // namespace

TEST(Raster, DepthTestLessKeepsNearestWhateverTheOrder) {
  RenderSettings rs;
  rs.width = 16, rs.height = 12, rs.shading = Shading::flat;
  Frame a = render(quad_scene(-2.0f, -5.0f), rs);  // far drawn first, near (green) second
  Frame b = render(quad_scene(-5.0f, -2.0f), rs);  // near (red... now far) drawn second
  for (std::size_t i = 0; i < a.color.size(); ++i) {
    EXPECT_EQ(a.color[i], glm::vec3(0, 1, 0));
    EXPECT_EQ(b.color[i], glm::vec3(1, 0, 0));
    EXPECT_TRUE(a.coverage[i]);
  }
}

TEST(Raster, EqualDepthFirstDrawnWins) {
  RenderSettings rs;
  rs.width = 16, rs.height = 12, rs.shading = Shading::flat;
  Frame f = render(quad_scene(-3.0f, -3.0f), rs);  // same plane: LESS keeps the first (red)
  for (const auto& c : f.color) EXPECT_EQ(c, glm::vec3(1, 0, 0));
}

TEST(Raster, WindowDepthMatchesOpenGL) {
  RenderSettings rs;
  rs.width = 8, rs.height = 8, rs.shading = Shading::mask;
  Scene s = quad_scene(-2.0f, -5.0f);
  Frame f = render(s, rs);
  // gluPerspective: z_ndc = (f+n)/(f-n) + 2fn/((f-n) z_eye), window z = (z_ndc+1)/2
  const double n = 0.5, fa = 50.0, ze = -2.0;
  const double zndc = (fa + n) / (fa - n) + 2 * fa * n / ((fa - n) * ze);
  for (float d : f.depth) EXPECT_NEAR(d, (zndc + 1) / 2, 1e-6);
}
