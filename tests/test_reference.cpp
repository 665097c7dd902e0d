// Per-pixel reference tests: the renderer against an independent evaluation
// written here (double precision ray casting + the lecture's equation), not
// the renderer's own code path.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "shadelab/generators.h"
#include "lecture_equation.h"
#include "shadelab/render.h"

using namespace shadelab;
using glm::dvec3;
using glm::vec3;

namespace {

constexpr int kW = 96, kH = 80;

Scene sphere_scene(int segments, int rings) {
  Scene s;
  s.mesh = make_uv_sphere(vec3(0), 1.0f, segments, rings);
  Material m;
  m.ka = vec3(0.1f), m.kd = vec3(0.8f, 0.3f, 0.2f), m.ks = vec3(0.6f), m.shininess = 40;
  s.mesh.materials = {m};
  s.camera.eye = vec3(0, 0, 3), s.camera.target = vec3(0), s.camera.fov_y_deg = 45, s.camera.near = 0.1f, s.camera.far = 100;
  s.lights = {PointLight{vec3(3, 4, 5), vec3(1), vec3(1, 0, 0)}, DirectionalLight{vec3(-1, -0.2f, 0.3f), vec3(0.2f, 0.2f, 0.4f)}};
  s.ambient = vec3(1);
  return s;
}


struct Hit {
  bool hit = false;
  std::uint32_t tri = 0;
  double u = 0, v = 0, t = 1e300;  // barycentrics of vertices 1 and 2
};

// The ray through the center of pixel (x, y), in world space.
void pixel_ray(const Scene& s, int x, int y, dvec3& origin, dvec3& dir) {
  const double aspect = double(kW) / kH;
  const double tan_half = std::tan(glm::radians(double(s.camera.fov_y_deg)) / 2);
  const double sx = ((x + 0.5) / kW * 2 - 1) * tan_half * aspect;
  const double sy = (1 - (y + 0.5) / kH * 2) * tan_half;
  const glm::dmat4 inv_view = glm::inverse(glm::lookAt(dvec3(s.camera.eye), dvec3(s.camera.target), dvec3(s.camera.up)));
  origin = dvec3(s.camera.eye);
  dir = glm::normalize(dvec3(inv_view * glm::dvec4(sx, sy, -1, 0)));
}

Hit cast(const Mesh& m, dvec3 o, dvec3 d) {  // Moller-Trumbore over every triangle
  Hit best;
  for (std::uint32_t i = 0; i < m.triangles.size(); ++i) {
    const auto t = m.triangles[i];
    const dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
    const dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::fabs(det) < 1e-14) continue;
    const dvec3 tv = o - a;
    const double u = glm::dot(tv, pv) / det;
    const dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    const double dist = glm::dot(e2, qv) / det;
    if (u < 0 || v < 0 || u + v > 1 || dist <= 0 || dist >= best.t) continue;
    best = {true, i, u, v, dist};
  }
  return best;
}

struct Comparison {
  int compared = 0;
  double max_err = 0, sum_err = 0;
};

// Compares the interior pixels (ray hit well inside a triangle and the
// rasterizer covered the pixel) against `expected(hit)`.
template <class Expected>
Comparison compare(const Scene& s, const Frame& f, Expected expected) {
  Comparison c;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      dvec3 o, d;
      pixel_ray(s, x, y, o, d);
      const Hit h = cast(s.mesh, o, d);
      const bool covered = f.coverage[f.index(x, y)] != 0;
      if (!h.hit || !covered) continue;
      if (std::min({h.u, h.v, 1 - h.u - h.v}) < 0.01) continue;  // near an edge: either triangle may own it
      const dvec3 want = expected(h);
      const vec3 got = f.color[f.index(x, y)];
      const double e = std::max({std::fabs(got.r - want.r), std::fabs(got.g - want.g), std::fabs(got.b - want.b)});
      c.max_err = std::max(c.max_err, e);
      c.sum_err += e;
      ++c.compared;
    }
  return c;
}

}  // namespace

TEST(Reference, PhongMatchesIndependentPerPixelEvaluation) {
  const Scene s = sphere_scene(24, 12);
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.shading = Shading::phong;
  const Frame f = render(s, rs);
  const Comparison c = compare(s, f, [&](const Hit& h) {
    const auto t = s.mesh.triangles[h.tri];
    const double w0 = 1 - h.u - h.v;
    const dvec3 p = w0 * dvec3(s.mesh.positions[t.x]) + h.u * dvec3(s.mesh.positions[t.y]) + h.v * dvec3(s.mesh.positions[t.z]);
    const dvec3 n = glm::normalize(w0 * dvec3(s.mesh.normals[t.x]) + h.u * dvec3(s.mesh.normals[t.y]) + h.v * dvec3(s.mesh.normals[t.z]));
    return lecture_equation(s, p, n);
  });
  ASSERT_GT(c.compared, 1500);
  // Stated tolerance: the only differences are float rounding and the 1/256
  // pixel snapping of vertices, far below one 8-bit step.
  EXPECT_LT(c.max_err, 1.0 / 255) << "compared " << c.compared;
  EXPECT_LT(c.sum_err / c.compared, 1e-4);
}

TEST(Reference, GouraudMatchesIndependentPerVertexEvaluation) {
  const Scene s = sphere_scene(24, 12);
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.shading = Shading::gouraud;
  const Frame f = render(s, rs);
  const Comparison c = compare(s, f, [&](const Hit& h) {
    const auto t = s.mesh.triangles[h.tri];
    auto vertex_color = [&](unsigned i) { return lecture_equation(s, dvec3(s.mesh.positions[i]), dvec3(s.mesh.normals[i])); };
    const double w0 = 1 - h.u - h.v;  // clamped per vertex, then interpolated
    return w0 * vertex_color(t.x) + h.u * vertex_color(t.y) + h.v * vertex_color(t.z);
  });
  ASSERT_GT(c.compared, 1500);
  EXPECT_LT(c.max_err, 1.0 / 255) << "compared " << c.compared;
  EXPECT_LT(c.sum_err / c.compared, 1e-4);
}

TEST(Reference, FlatUsesCentroidAndFaceNormal) {
  const Scene s = sphere_scene(12, 6);
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.shading = Shading::flat;
  const Frame f = render(s, rs);
  const Comparison c = compare(s, f, [&](const Hit& h) {
    const auto t = s.mesh.triangles[h.tri];
    const dvec3 a(s.mesh.positions[t.x]), b(s.mesh.positions[t.y]), cc(s.mesh.positions[t.z]);
    return lecture_equation(s, (a + b + cc) / 3.0, glm::normalize(glm::cross(b - a, cc - a)));
  });
  ASSERT_GT(c.compared, 1000);
  EXPECT_LT(c.max_err, 1.0 / 255);
}

TEST(Reference, MaskCoverageMatchesProjectedSphereArea) {
  // A sphere of radius R at distance D subtends a cone of half-angle asin(R/D);
  // centered on the axis its image is a disk of radius f tan(asin(R/D)) pixels.
  Scene s = sphere_scene(256, 128);
  RenderSettings rs;
  rs.width = 200, rs.height = 200, rs.shading = Shading::mask;
  const Frame f = render(s, rs);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < f.coverage.size(); ++i) {
    covered += f.coverage[i];
    if (f.coverage[i]) EXPECT_EQ(f.color[i], vec3(1.0f));
    else EXPECT_EQ(f.color[i], vec3(0.0f));
  }
  const double focal = 100.0 / std::tan(glm::radians(22.5));
  const double r = focal * std::tan(std::asin(1.0 / 3.0));
  const double area = M_PI * r * r;
  // The inscribed mesh is slightly smaller than the sphere (by ~(pi/256)^2/2 in radius).
  EXPECT_NEAR(static_cast<double>(covered), area, 0.01 * area) << "analytic " << area;
}

TEST(Reference, ImageIsIdenticalForAnyThreadCountAndTileSize) {
  for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
    const Scene s = sphere_scene(40, 20);
    RenderSettings rs;
    rs.width = 123, rs.height = 77, rs.shading = mode, rs.threads = 1, rs.tile_size = 64;
    const Frame ref = render(s, rs);
    for (int threads : {2, 3}) {
      for (int tile : {8, 13, 32, 128}) {
        rs.threads = threads, rs.tile_size = tile;
        const Frame f = render(s, rs);
        ASSERT_EQ(f.color, ref.color) << shading_name(mode) << " threads " << threads << " tile " << tile;
        ASSERT_EQ(f.depth, ref.depth);
        ASSERT_EQ(f.coverage, ref.coverage);
      }
    }
  }
}

// With more than one thread setup writes its pieces with streaming stores
// into buffers that grow without a zero-fill; with one, plain stores. The
// two must give the same frame wherever pieces are more than a chunk's
// input triangles (every triangle crossing the near plane becomes two
// pieces), are clipped (their references carry remaps), are lit two-sided
// (the per-piece back-face flags), and when the per-pixel outputs are on.
TEST(Reference, StreamedAndPlainPiecesGiveTheSameFrame) {
  Scene s;
  // 6,000 long triangles, each from behind the eye to the far floor, in
  // rows of alternating winding; their normals point up, so half of them
  // oppose their winding (two-sided automatic turns those).
  for (int i = 0; i < 6000; ++i) {
    const float x = -3.0f + 6.0f * static_cast<float>(i % 100) / 100.0f, y = -1.0f - 0.02f * static_cast<float>(i / 100);
    const auto b = static_cast<unsigned>(s.mesh.positions.size());
    s.mesh.positions.push_back(vec3(x, y, 1.0f));
    s.mesh.positions.push_back(vec3(x - 0.3f, y, -8.0f));
    s.mesh.positions.push_back(vec3(x + 0.3f, y, -8.0f));
    for (int k = 0; k < 3; ++k) s.mesh.normals.push_back(vec3(0, 1, 0));
    s.mesh.triangles.push_back((i / 100) % 2 ? glm::uvec3(b, b + 2, b + 1) : glm::uvec3(b, b + 1, b + 2));
  }
  Material m;
  m.ka = vec3(0.1f), m.kd = vec3(0.7f, 0.5f, 0.3f), m.ks = vec3(0.5f), m.shininess = 20;
  s.mesh.materials = {m};
  s.camera.eye = vec3(0), s.camera.target = vec3(0, -0.3f, -1), s.camera.near = 0.1f, s.camera.far = 50;
  s.lights = {PointLight{vec3(0, 2, -2), vec3(1), vec3(1, 0, 0)}, DirectionalLight{vec3(0.3f, 1, 0.2f), vec3(0.3f)}};
  for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
    RenderSettings rs;
    rs.width = 160, rs.height = 120, rs.shading = mode, rs.two_sided = TwoSided::automatic;
    rs.outputs.primitive = rs.outputs.normal = true;
    rs.threads = 1;
    Renderer plain(rs);
    const Frame ref = plain.render(s);
    EXPECT_EQ(plain.stats().triangles_clipped, 6000u);
    EXPECT_GT(plain.stats().triangles_setup, 2u * 4096u) << plain.stats().triangles_setup;  // the first chunk's pieces outgrow its first buffer
    for (int threads : {2, 3}) {
      rs.threads = threads;
      Renderer streamed(rs);
      for (int frame = 0; frame < 2; ++frame) {  // the second frame reuses the grown buffers
        const Frame& f = streamed.render(s);
        ASSERT_EQ(f.color, ref.color) << shading_name(mode) << " threads " << threads << " frame " << frame;
        ASSERT_EQ(f.depth, ref.depth);
        ASSERT_EQ(f.coverage, ref.coverage);
        ASSERT_EQ(f.primitive, ref.primitive);
        ASSERT_EQ(f.normal, ref.normal);
      }
    }
  }
}

TEST(Reference, NearPlaneClippingKeepsTheVisiblePart) {
  // A large floor quad that passes under and behind the eye: it crosses the
  // near plane, so it must be clipped (not dropped) and cover the lower half.
  Scene s;
  s.mesh = make_plane(vec3(0, -1, 0), 40.0f, 1);
  s.camera.eye = vec3(0), s.camera.target = vec3(0, 0, -1), s.camera.near = 0.1f, s.camera.far = 100;
  s.lights = {DirectionalLight{vec3(0, 1, 0), vec3(1)}};
  RenderSettings rs;
  rs.width = 64, rs.height = 64, rs.shading = Shading::mask;
  Renderer renderer(rs);
  const Frame& f = renderer.render(s);
  EXPECT_EQ(renderer.stats().triangles_clipped, 2u);
  for (int y = 0; y < 64; ++y) {
    // The ray through row y's center descends with slope (y + 0.5 - 32) / focal
    // and meets the floor (1 below the eye) within its far edge at z = -20.
    const double focal = 32.0 / std::tan(glm::radians(22.5));
    const double slope = (y + 0.5 - 32.0) / focal;
    if (std::fabs(slope - 1.0 / 20.0) < 0.01) continue;  // the far edge's own row
    EXPECT_EQ(f.coverage[f.index(32, y)] != 0, slope > 1.0 / 20.0) << "row " << y;
  }
}

TEST(Reference, TrianglesBehindTheEyeVanish) {
  Scene s;
  s.mesh = make_plane(vec3(0, 0, 5), 2.0f, 1);  // behind a camera at the origin looking down -Z
  s.camera.eye = vec3(0), s.camera.target = vec3(0, 0, -1);
  RenderSettings rs;
  rs.width = 32, rs.height = 32, rs.shading = Shading::mask;
  const Frame f = render(s, rs);
  for (auto c : f.coverage) ASSERT_EQ(c, 0);
}
