// Per-pixel outputs (issue 13): Frame::primitive against this file's own ray
// cast (double precision, the ray through the pixel center from the near
// plane, the nearest triangle hit), at pixels well inside the triangle hit;
// Frame::normal against the normal computed here from the hit's barycentrics
// (which are the perspective-correct ones); colors bit-identical with the
// outputs on and off; outputs bit-identical across threads, tiles and
// instruction sets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "frame_variants.h"
#include "shadelab/cpu_dispatch.h"
#include "shadelab/generators.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

using dvec3 = glm::dvec3;

constexpr int kW = 80, kH = 60;

struct ModeCase {
  Shading shading;
  const char* name;
};
constexpr ModeCase kModes[] = {
    {Shading::mask, "mask"}, {Shading::flat, "flat"}, {Shading::gouraud, "gouraud"}, {Shading::phong, "phong"}};

RenderSettings settings(Shading shading, bool outputs) {
  RenderSettings rs;
  rs.width = kW, rs.height = kH;
  rs.shading = shading;
  rs.threads = 1;
  rs.outputs.primitive = outputs;
  rs.outputs.normal = outputs;
  return rs;
}

Scene base_scene(Mesh mesh, glm::mat4 model) {
  Scene s;
  s.mesh = std::move(mesh);
  s.model = model;
  s.lights.push_back(DirectionalLight{glm::vec3(0.3f, 0.6f, 1.0f), glm::vec3(0.9f)});
  s.ambient = glm::vec3(0.2f);
  return s;
}

// A rotated, non-uniformly scaled sphere (the normal matrix matters).
Scene sphere_scene() {
  glm::mat4 m = glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(0.3f, 1.0f, 0.2f));
  m = glm::scale(m, glm::vec3(1.2f, 0.9f, 1.0f));
  return base_scene(make_uv_sphere(glm::vec3(0.0f), 1.0f, 16, 10), m);
}

// A torus seen at an angle: self-occlusion.
Scene torus_scene() {
  const glm::mat4 m = glm::rotate(glm::mat4(1.0f), 1.0f, glm::vec3(1.0f, 0.0f, 0.0f));
  Scene s = base_scene(make_torus(glm::vec3(0.0f), 1.0f, 0.4f, 24, 12), m);
  s.camera.eye = glm::vec3(0.0f, 0.4f, 3.2f);
  return s;
}

// A floor grid under a camera whose near plane it crosses: the triangles
// under the camera are clipped.
Scene floor_scene() {
  Mesh m;
  constexpr int kN = 12;
  for (int j = 0; j <= kN; ++j)
    for (int i = 0; i <= kN; ++i) {
      m.positions.emplace_back(-4.0f + 8.0f * i / kN, -0.3f, -6.0f + 8.0f * j / kN);
      // tilted normals, so Phong interpolation varies
      m.normals.push_back(glm::normalize(glm::vec3(0.3f * std::sin(1.3f * i), 1.0f, 0.3f * std::cos(0.7f * j))));
    }
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(j * (kN + 1) + i), b = a + 1, c = a + kN + 1, d = c + 1;
      m.triangles.emplace_back(a, c, b);
      m.triangles.emplace_back(b, c, d);
    }
  Scene s = base_scene(std::move(m), glm::mat4(1.0f));
  s.camera.eye = glm::vec3(0.0f, 0.0f, 0.0f);
  s.camera.target = glm::vec3(0.0f, -0.6f, -1.0f);
  s.camera.near = 0.5f;
  return s;
}

struct Hit {
  std::uint32_t tri = kNoPrimitive;
  double t = std::numeric_limits<double>::infinity();
  dvec3 bary{0.0};      // weights of the triangle's vertices x, y, z
  double margin = 0.0;  // smallest weight: how far inside the triangle
  double gap = std::numeric_limits<double>::infinity();  // to the next hit's t
};

// The nearest hit of the ray through pixel (x, y)'s center, in object space,
// starting at the near plane (what clipping keeps).
Hit cast(const Scene& s, int x, int y) {
  const glm::dmat4 mvp(s.camera.projection(static_cast<float>(kW) / kH) * s.camera.view() * s.model);
  const glm::dmat4 inv = glm::inverse(mvp);
  const double nx = (x + 0.5) / kW * 2.0 - 1.0, ny = 1.0 - (y + 0.5) / kH * 2.0;
  const glm::dvec4 p0 = inv * glm::dvec4(nx, ny, -1.0, 1.0), p1 = inv * glm::dvec4(nx, ny, 1.0, 1.0);
  const dvec3 o = dvec3(p0) / p0.w, d = dvec3(p1) / p1.w - o;
  Hit best;
  double second = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.mesh.triangles.size(); ++k) {
    const glm::uvec3 v = s.mesh.triangles[k];
    const dvec3 a(s.mesh.positions[v.x]), b(s.mesh.positions[v.y]), c(s.mesh.positions[v.z]);
    const dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::fabs(det) < 1e-18) continue;
    const dvec3 tv = o - a;
    const double u = glm::dot(tv, pv) / det;
    const dvec3 qv = glm::cross(tv, e1);
    const double w = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
    if (u < 0.0 || w < 0.0 || u + w > 1.0 || t < 0.0 || t > 1.0) continue;
    if (t < best.t) {
      second = best.t;
      best.tri = static_cast<std::uint32_t>(k), best.t = t, best.bary = dvec3(1.0 - u - w, u, w);
      best.margin = std::min({1.0 - u - w, u, w});
    } else if (t < second) {
      second = t;
    }
  }
  best.gap = second - best.t;
  return best;
}

// Interior: well inside the hit triangle and clear of whatever lies behind.
bool interior(const Hit& h) { return h.tri != kNoPrimitive && h.margin > 0.06 && h.gap > 1e-3; }

// The pipeline's barycentrics of pixel (x, y) in triangle `tri`: its
// vertices snapped to 1/256 pixel as the vertex stage snaps them (the
// rasterizer's triangle, not the exact one: the difference is ~1e-4 on a
// normal across a few-pixel triangle), then (E_k / w_k) / sum_j (E_j / w_j)
// at the pixel center, in double. False where this file cannot be sure of
// the snap (a vertex within 1/50 of a rounding step) or the triangle
// crosses the near plane (clipped: its pieces have other vertices).
bool pipeline_bary(const Scene& s, std::uint32_t tri, int x, int y, dvec3& bary) {
  const glm::dmat4 mvp(s.camera.projection(static_cast<float>(kW) / kH) * s.camera.view() * s.model);
  const glm::uvec3 v = s.mesh.triangles[tri];
  double sx[3], sy[3], q[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec4 c = mvp * glm::dvec4(dvec3(s.mesh.positions[v[k]]), 1.0);
    if (!(c.z > -c.w) || !(c.w > 0.0)) return false;
    q[k] = 1.0 / c.w;
    const double fx = (c.x * q[k] * 0.5 + 0.5) * kW * 256.0 + 0.5, fy = (0.5 - c.y * q[k] * 0.5) * kH * 256.0 + 0.5;
    if (std::fabs(fx - std::round(fx)) < 0.02 || std::fabs(fy - std::round(fy)) < 0.02) return false;
    sx[k] = std::floor(fx), sy[k] = std::floor(fy);
  }
  const double px = x * 256.0 + 128.0, py = y * 256.0 + 128.0;
  double w[3], sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    w[k] = ((sx[a] - px) * (sy[b] - py) - (sy[a] - py) * (sx[b] - px)) * q[k];
    sum += w[k];
  }
  bary = dvec3(w[0], w[1], w[2]) / sum;
  return true;
}

dvec3 world_normal(const Scene& s, glm::vec3 n) {
  const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(glm::mat3(s.model))));
  return glm::normalize(nm * dvec3(n));
}

// The normal this file expects at a hit: flat the face normal, Gouraud and
// Phong the world vertex normals interpolated (at the hit's barycentrics
// `h.bary`) and renormalized.
dvec3 expected_normal(const Scene& s, const Hit& h, Shading shading) {
  const glm::uvec3 v = s.mesh.triangles[h.tri];
  if (shading == Shading::mask) return dvec3(0.0);
  if (shading == Shading::flat) {
    const glm::dmat4 m(s.model);
    const auto w = [&](std::uint32_t i) { return dvec3(m * glm::dvec4(dvec3(s.mesh.positions[i]), 1.0)); };
    return glm::normalize(glm::cross(w(v.y) - w(v.x), w(v.z) - w(v.x)));
  }
  return glm::normalize(h.bary.x * world_normal(s, s.mesh.normals[v.x]) + h.bary.y * world_normal(s, s.mesh.normals[v.y]) +
                        h.bary.z * world_normal(s, s.mesh.normals[v.z]));
}

struct NamedScene {
  const char* name;
  Scene scene;
};
std::vector<NamedScene> scenes() { return {{"sphere", sphere_scene()}, {"torus", torus_scene()}, {"floor", floor_scene()}}; }

bool same_bytes(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

}  // namespace

TEST(PixelOutputs, PrimitiveIsTheRayCastTriangleAndNormalTheInterpolatedOne) {
  for (const NamedScene& ns : scenes())
    for (const ModeCase& mc : kModes) {
      SCOPED_TRACE(std::string(ns.name) + " " + mc.name);
      Renderer r(settings(mc.shading, true));
      const Frame& f = r.render(ns.scene);
      if (std::string(ns.name) == "floor") {
        EXPECT_GT(r.stats().triangles_clipped, 0u) << "the floor must cross the near plane";
      }
      ASSERT_EQ(f.primitive.size(), f.color.size());
      ASSERT_EQ(f.normal.size(), f.color.size());
      int checked = 0, background = 0, normals = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const std::size_t i = f.index(x, y);
          const Hit h = cast(ns.scene, x, y);
          if (h.tri == kNoPrimitive && f.coverage[i] == 0) {  // background both ways
            EXPECT_EQ(f.primitive[i], kNoPrimitive) << x << "," << y;
            EXPECT_EQ(f.normal[i], glm::vec3(0.0f)) << x << "," << y;
            ++background;
          }
          if (!interior(h)) continue;
          ++checked;
          ASSERT_EQ(f.primitive[i], h.tri) << "pixel " << x << "," << y;
          Hit at = h;
          if (mc.shading == Shading::gouraud || mc.shading == Shading::phong) {
            if (!pipeline_bary(ns.scene, h.tri, x, y, at.bary)) continue;
          }
          ++normals;
          const dvec3 e = expected_normal(ns.scene, at, mc.shading);
          const dvec3 got(f.normal[i]);
          EXPECT_LE(glm::length(got - e), 1e-5) << "pixel " << x << "," << y << " got " << got.x << " " << got.y << " "
                                                << got.z << " expected " << e.x << " " << e.y << " " << e.z;
        }
      EXPECT_GT(checked, 300) << "too few interior pixels to say anything";
      EXPECT_GT(normals, 200) << "too few normals checked";
      if (std::string(ns.name) != "floor") {
        EXPECT_GT(background, 100);
      }
    }
}

// Two-sided lighting lights the side seen from the camera with -n: the
// normal output is that flipped normal.
TEST(PixelOutputs, TwoSidedBackFacesReportTheFlippedNormal) {
  Scene s = floor_scene();
  s.camera.eye = glm::vec3(0.0f, -2.0f, 0.5f);  // below the floor, whose normals point up
  s.camera.target = glm::vec3(0.0f, 0.0f, -2.0f);
  s.camera.near = 0.1f;
  for (const ModeCase& mc : kModes) {
    if (mc.shading == Shading::mask) continue;
    SCOPED_TRACE(mc.name);
    RenderSettings rs = settings(mc.shading, true);
    rs.two_sided = TwoSided::on;
    const Frame f = render(s, rs);
    int checked = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const Hit h = cast(s, x, y);
        if (!interior(h)) continue;
        const std::size_t i = f.index(x, y);
        ASSERT_EQ(f.primitive[i], h.tri);
        Hit at = h;
        if (mc.shading != Shading::flat && !pipeline_bary(s, h.tri, x, y, at.bary)) continue;
        ++checked;
        EXPECT_LE(glm::length(dvec3(f.normal[i]) + expected_normal(s, at, mc.shading)), 1e-5) << x << "," << y;
        EXPECT_LT(f.normal[i].y, 0.0f) << x << "," << y;
      }
    EXPECT_GT(checked, 300);
  }
}

TEST(PixelOutputs, OffByDefaultAndColorsBitIdenticalWithOutputsOnOrOff) {
  for (const NamedScene& ns : scenes())
    for (const ModeCase& mc : kModes)
      for (TwoSided two : {TwoSided::off, TwoSided::on}) {
        SCOPED_TRACE(std::string(ns.name) + " " + mc.name + (two == TwoSided::on ? " two-sided" : ""));
        RenderSettings off = settings(mc.shading, false);
        off.two_sided = two;
        const Frame a = render(ns.scene, off);
        EXPECT_TRUE(a.primitive.empty());
        EXPECT_TRUE(a.normal.empty());
        for (int which = 0; which < 3; ++which) {
          RenderSettings on = off;
          on.outputs.primitive = which != 1;
          on.outputs.normal = which != 0;
          const Frame b = render(ns.scene, on);
          EXPECT_EQ(b.primitive.size(), on.outputs.primitive ? b.color.size() : 0u);
          EXPECT_EQ(b.normal.size(), on.outputs.normal ? b.color.size() : 0u);
          EXPECT_TRUE(same_bytes(a.color.data(), b.color.data(), a.color.size() * sizeof(a.color[0])));
          EXPECT_TRUE(same_bytes(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)));
          EXPECT_EQ(a.coverage, b.coverage);
        }
      }
}

// A reused Renderer drops outputs no longer asked for.
TEST(PixelOutputs, ReusedRendererEmptiesOutputsTurnedOff) {
  const Scene s = sphere_scene();
  Renderer r(settings(Shading::phong, true));
  EXPECT_FALSE(r.render(s).primitive.empty());
  r.set_settings(settings(Shading::phong, false));
  const Frame& f = r.render(s);
  EXPECT_TRUE(f.primitive.empty());
  EXPECT_TRUE(f.normal.empty());
}

TEST(PixelOutputs, OutputsAreBitIdenticalAcrossThreadsTilesAndIsa) {
  for (const NamedScene& ns : scenes())
    for (const ModeCase& mc : kModes) {
      SCOPED_TRACE(std::string(ns.name) + " " + mc.name);
      RenderSettings rs = settings(mc.shading, true);
      rs.two_sided = TwoSided::automatic;
      const KernelIsa saved = kernel_isa();
      set_kernel_isa(KernelIsa::baseline);
      const Frame ref = render(ns.scene, rs);
      set_kernel_isa(saved);
      shadelab::testing::for_each_frame_variant(ns.scene, rs, mc.name, [&](const Frame& f, const std::string& where) {
        EXPECT_EQ(f.primitive, ref.primitive) << where;
        EXPECT_TRUE(same_bytes(f.normal.data(), ref.normal.data(), ref.normal.size() * sizeof(ref.normal[0]))) << where;
      });
    }
}
