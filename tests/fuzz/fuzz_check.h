// Shared by the fuzz targets: what every rendered frame must satisfy, and a
// loud abort() naming the broken rule (libFuzzer then saves the input).
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "shadelab/frame.h"
#include "shadelab/mesh.h"
#include "shadelab/texture.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace shadelab::fuzz {

[[noreturn]] inline void fail(const char* what, long a = -1, double v = 0.0) {
  std::fprintf(stderr, "FUZZ INVARIANT BROKEN: %s (index %ld, value %.9g)\n", what, a, v);
  std::abort();
}

// Colors are documented as clamped to [0,1]; Gouraud's interpolation may
// overshoot by float rounding of the weights, hence the small slack.
inline void check_frame(const Frame& f, int width, int height, const glm::vec3& background) {
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (f.width != width || f.height != height || f.color.size() != n || f.depth.size() != n || f.coverage.size() != n)
    fail("frame has the wrong size");
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = f.color[i][c];
      if (!std::isfinite(v)) fail("color is NaN or Inf", static_cast<long>(i), v);
      if (v < -1e-3f || v > 1.001f) fail("color outside [0,1]", static_cast<long>(i), v);
    }
    const float d = f.depth[i];
    // Exactly [0, 1]: near-clipped pieces of ~1e38-sized triangles used to
    // get -6e-8 (tests/fuzz/regressions/fuzz_raster/near_clip_*).
    if (!(d >= 0.0f && d <= 1.0f)) fail("depth outside [0,1] (or NaN)", static_cast<long>(i), d);
    if (f.coverage[i] > 1) fail("coverage is not 0 or 1", static_cast<long>(i), f.coverage[i]);
    if (!f.coverage[i]) {
      if (d != 1.0f) fail("uncovered pixel with depth != 1", static_cast<long>(i), d);
      if (f.color[i] != background) fail("uncovered pixel is not the background", static_cast<long>(i), f.color[i].r);
    }
  }
}

// The invariants load_obj promises (and the renderer relies on).
inline void check_mesh(const Mesh& m) {
  if (m.normals.size() != m.positions.size()) fail("normals and positions differ in count");
  if (m.vertex_material.size() != m.positions.size()) fail("vertex_material and positions differ in count");
  if (m.materials.empty()) fail("no materials");
  if (m.triangles.empty()) fail("no triangles after a successful load");
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) fail("uvs and positions differ in count");
  for (std::size_t v = 0; v < m.uvs.size(); ++v)
    for (int k = 0; k < 2; ++k)
      if (!(std::abs(m.uvs[v][k]) <= 1e15f)) fail("texture coordinate not finite or beyond 1e15", static_cast<long>(v));
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (m.triangles[t][k] >= m.positions.size()) fail("triangle index out of range", static_cast<long>(t));
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(m.positions[v][k]) <= 1e15f)) fail("position not finite or beyond 1e15", static_cast<long>(v));
      if (!std::isfinite(m.normals[v][k])) fail("normal not finite", static_cast<long>(v));
    }
    const float len = std::sqrt(m.normals[v].x * m.normals[v].x + m.normals[v].y * m.normals[v].y +
                                m.normals[v].z * m.normals[v].z);
    if (!(std::abs(len - 1.0f) < 1e-3f)) fail("normal not unit length", static_cast<long>(v), len);
    if (m.vertex_material[v] >= m.materials.size()) fail("vertex_material out of range", static_cast<long>(v));
  }
  for (const Material& mat : m.materials) {
    for (const glm::vec3& c : {mat.ka, mat.kd, mat.ks})
      for (int k = 0; k < 3; ++k)
        if (!(c[k] >= 0.0f && c[k] <= 1e3f)) fail("material coefficient outside [0, 1e3]", -1, c[k]);
    if (!(mat.shininess >= 0.0f && mat.shininess <= 1e4f)) fail("shininess outside [0, 1e4]", -1, mat.shininess);
    for (const auto* t : {mat.map_kd.get(), mat.map_ks.get()}) {
      if (!t) continue;
      if (m.uvs.empty()) fail("a texture map on a mesh without texture coordinates");
      if (t->levels.empty() || t->levels.back().width != 1 || t->levels.back().height != 1) fail("texture without its mip chain");
      for (const auto& level : t->levels)
        if (level.texels.size() != static_cast<std::size_t>(level.width) * level.height) fail("texture level size");
    }
  }
}

inline constexpr Shading kAllModes[] = {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong};

}  // namespace shadelab::fuzz
