// Triangle setup runs its front end (rejection, orientation, top-left rule,
// edge values, tiny-piece coverage) in vector lanes, 32-bit, for triangles up
// to 117 pixels, and the scalar 64-bit Emitter otherwise. Checked here
// against an independent 64-bit evaluation written in the test, for every
// instruction-set variant, on random triangles from sub-pixel slivers to
// ~400 pixels (both sides of the threshold), both windings, culling on and
// off, vertices with w != 1 (so that q and depth vary), dropped triangles (a
// NaN vertex, an index out of range) mixed into the lane groups: every field
// of every record, and exactly the triangles setup must keep (a non-empty box
// of pixel centers; for boxes of at most 2x2 centers, at least one covered).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "shadelab/cpu_dispatch.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"

using namespace shadelab;

namespace {

struct Expected {
  std::int32_t X[3], Y[3], e[3];
  std::uint32_t v[3];
  int x0, y0, x1, y1;
  std::uint8_t top_left = 0, micro = 0;
  float z0 = 0, dz1 = 0, dz2 = 0, q[3] = {0, 0, 0};
  bool kept = false;
};

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

std::int64_t edge(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t px, std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);  // edge a->b at p
}

// What setup must produce for one unclipped triangle, from first principles.
Expected expect(const ScreenVertex* s, glm::uvec3 idx, int w, int h, bool cull) {
  Expected r;
  std::int64_t X[3] = {s[0].x, s[1].x, s[2].x}, Y[3] = {s[0].y, s[1].y, s[2].y};
  std::uint32_t v[3] = {idx.x, idx.y, idx.z};
  float Z[3] = {s[0].z, s[1].z, s[2].z}, Q[3] = {s[0].q, s[1].q, s[2].q};
  const std::int64_t area = edge(X[1], Y[1], X[2], Y[2], X[0], Y[0]);
  if (area == 0 || (cull && area > 0)) return r;
  if (area < 0) std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), std::swap(v[1], v[2]), std::swap(Z[1], Z[2]), std::swap(Q[1], Q[2]);
  const auto lo = [](std::int64_t c) { return static_cast<int>((c + 127) >> 8); };  // first center >= c
  const auto hi = [](std::int64_t c) { return static_cast<int>((c - 128) >> 8); };  // last center <= c
  r.x0 = std::max(lo(std::min({X[0], X[1], X[2]})), 0), r.x1 = std::min(hi(std::max({X[0], X[1], X[2]})), w - 1);
  r.y0 = std::max(lo(std::min({Y[0], Y[1], Y[2]})), 0), r.y1 = std::min(hi(std::max({Y[0], Y[1], Y[2]})), h - 1);
  if (r.x0 > r.x1 || r.y0 > r.y1) return r;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const std::int64_t dx = X[k2] - X[k1], dy = Y[k2] - Y[k1];
    if (dy < 0 || (dy == 0 && dx > 0)) r.top_left |= static_cast<std::uint8_t>(1u << k);
  }
  const auto inside = [&](int px, int py, std::int64_t* e_out) {
    bool in = true;
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const std::int64_t e = edge(X[k1], Y[k1], X[k2], Y[k2], px * 256 + 128, py * 256 + 128) - (((r.top_left >> k) & 1) ? 0 : 1);
      if (e_out) e_out[k] = e;
      in &= e >= 0;
    }
    return in;
  };
  std::int64_t e[3];
  inside(r.x0, r.y0, e);
  if (r.x1 - r.x0 <= 1 && r.y1 - r.y0 <= 1) {
    for (int j = 0; j <= r.y1 - r.y0; ++j)
      for (int i = 0; i <= r.x1 - r.x0; ++i)
        if (inside(r.x0 + i, r.y0 + j, nullptr)) r.micro |= static_cast<std::uint8_t>(1u << (i + 2 * j));
    if (!r.micro) return r;  // a tiny piece is kept only if it covers a center
  }
  // A larger piece is kept on its box alone (the rasterizer finds its centers).
  r.kept = true;
  for (int k = 0; k < 3; ++k) r.X[k] = static_cast<std::int32_t>(X[k]), r.Y[k] = static_cast<std::int32_t>(Y[k]), r.v[k] = v[k];
  for (int k = 0; k < 3; ++k) r.e[k] = static_cast<std::int32_t>(e[k]), r.q[k] = Q[k];
  // Window depth as a plane over the edge functions: z = z0 + (E_1 dz1 + E_2 dz2),
  // dz_k = (z_k - z0) / area, in double, rounded once to float.
  const double abs_area = static_cast<double>(area < 0 ? -area : area);
  r.z0 = Z[0];
  r.dz1 = static_cast<float>((static_cast<double>(Z[1]) - Z[0]) * (1.0 / abs_area));
  r.dz2 = static_cast<float>((static_cast<double>(Z[2]) - Z[0]) * (1.0 / abs_area));
  return r;
}

}  // namespace

TEST(SetupLanes, EveryRecordMatchesAnIndependent64BitSetupInEveryIsa) {
  const int w = 640, h = 480;
  std::mt19937 rng(20261214);
  Mesh mesh;
  std::vector<std::uint32_t> dropped;  // triangles with a NaN vertex or an index out of range
  // Triangles around the image, sizes log-uniform from 1/16 pixel to ~400
  // pixels, so both the lane path (<= 117 px) and the scalar one run; some
  // reach off screen. Every 13th is followed by one setup must drop (a NaN
  // vertex, or an index out of range), so such lanes share groups with live ones.
  std::uniform_real_distribution<float> pos(-1.1f, 1.1f), unit(0.0f, 1.0f);
  for (int t = 0; t < 6000; ++t) {
    const glm::vec3 c(pos(rng), pos(rng), 0.0f);
    const float size = std::pow(2.0f, -4.0f + 12.7f * unit(rng)) * 2.0f / w;  // NDC units
    const auto u = static_cast<std::uint32_t>(mesh.positions.size());
    for (int k = 0; k < 3; ++k)
      mesh.positions.push_back(c + glm::vec3(size * (unit(rng) - 0.5f), size * (unit(rng) - 0.5f), 0.3f * unit(rng)));
    mesh.triangles.push_back({u, u + 1, u + 2});
    if (t % 13 == 0) {
      const auto n = static_cast<std::uint32_t>(mesh.positions.size());
      if (t % 26 == 0) {
        mesh.positions.push_back({std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f});
        mesh.triangles.push_back({u, n, u + 2});
      } else {
        mesh.triangles.push_back({u, u + 1, n + 1000000});
      }
      dropped.push_back(static_cast<std::uint32_t>(mesh.triangles.size() - 1));
    }
  }
  // Exactly snapped and degenerate ones: a shared vertex on a pixel center, a collinear triple.
  const auto u = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.push_back({0.0f, 0.0f, 0.0f});
  mesh.positions.push_back({4.0f / w, 0.0f, 0.0f});
  mesh.positions.push_back({8.0f / w, 0.0f, 0.0f});
  mesh.triangles.push_back({u, u + 1, u + 2});
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));

  VertexBuffers vb;
  const Viewport vp(w, h);
  // w = 1 + z (z in [0, 0.3)): a projective matrix, so that q = 1/w and the
  // window depth differ from vertex to vertex.
  glm::mat4 clip(1.0f);
  clip[2][3] = 1.0f;
  VertexStageInput vin{&mesh, glm::mat4(1.0f), clip, vp, &shading_mode(Shading::mask), nullptr, nullptr, nullptr};
  run_vertex_stage(vin, vb);
  const KernelIsa saved = kernel_isa();
  std::size_t checked_lanes = 0, checked_scalar = 0, q_differs = 0;
  for (bool cull : {false, true}) {
    std::vector<Expected> want(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (std::find(dropped.begin(), dropped.end(), t) != dropped.end()) continue;  // want[t].kept is false
      const glm::uvec3 idx = mesh.triangles[t];
      const ScreenVertex s[3] = {vb.screen[idx.x], vb.screen[idx.y], vb.screen[idx.z]};
      ASSERT_EQ((vb.outcode[idx.x] | vb.outcode[idx.y] | vb.outcode[idx.z]) & (kClipBits | kInvalid), 0) << "no clipping in this test";
      want[t] = expect(s, idx, w, h, cull);
    }
    for (KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512})
    for (bool stream : {false, true}) {  // records written with plain or streaming stores
      if (static_cast<int>(isa) > static_cast<int>(best_kernel_isa())) continue;
      set_kernel_isa(isa);
      SCOPED_TRACE(std::string(kernel_isa_name(isa)) + (cull ? " cull" : "") + (stream ? " streaming" : ""));
      SetupInput sin{&mesh, &vb, vp, cull, &shading_mode(Shading::mask), nullptr, nullptr, nullptr, nullptr};
      sin.stream_records = stream;
      SetupChunk chunk;
      std::vector<bool> seen(mesh.triangles.size(), false);
      for (std::uint32_t b = 0; b < mesh.triangles.size(); b += kChunkTriangles) {
        setup_chunk(sin, b, std::min<std::uint32_t>(static_cast<std::uint32_t>(mesh.triangles.size()), b + kChunkTriangles), chunk);
        std::uint32_t prev = 0;
        ASSERT_EQ(chunk.refs.size(), chunk.tris.size());
        for (std::size_t i = 0; i < chunk.tris.size(); ++i) {
          const TriSetup& t = chunk.tris[i];
          const PieceRef& ref = chunk.refs[i];
          ASSERT_LT(ref.tri, want.size());
          ASSERT_GE(ref.tri, prev) << "records out of input order";
          prev = ref.tri;
          const Expected& e = want[ref.tri];
          ASSERT_TRUE(e.kept) << "triangle " << ref.tri << " kept but should be dropped (empty box, no covered center, zero area or culled)";
          seen[ref.tri] = true;
          for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(t.X[k], e.X[k]) << ref.tri;
            EXPECT_EQ(t.Y[k], e.Y[k]) << ref.tri;
            EXPECT_EQ(ref.v[k], e.v[k]) << ref.tri;
            if (!t.wide) {  // what the rasterizer starts from
              EXPECT_EQ(static_cast<std::int32_t>(edge_at_box(t, k)), e.e[k]) << ref.tri << " edge " << k;
            }
          }
          EXPECT_EQ(t.x0, e.x0) << ref.tri;
          EXPECT_EQ(t.x1, e.x1) << ref.tri;
          EXPECT_EQ(t.y0, e.y0) << ref.tri;
          EXPECT_EQ(t.y1, e.y1) << ref.tri;
          EXPECT_EQ(t.top_left, e.top_left) << ref.tri;
          EXPECT_EQ(t.micro, e.micro) << ref.tri;
          EXPECT_EQ(bits(t.z0), bits(e.z0)) << ref.tri;
          EXPECT_EQ(bits(t.dz1), bits(e.dz1)) << ref.tri;
          EXPECT_EQ(bits(t.dz2), bits(e.dz2)) << ref.tri;
          for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(t.q[k]), bits(e.q[k])) << ref.tri << " q" << k;
          q_differs += t.q[1] != t.q[2] ? 1 : 0;
          EXPECT_EQ(ref.remap, kNoRemap);
          const std::int32_t ext = std::max({std::max({t.X[0], t.X[1], t.X[2]}) - std::min({t.X[0], t.X[1], t.X[2]}),
                                             std::max({t.Y[0], t.Y[1], t.Y[2]}) - std::min({t.Y[0], t.Y[1], t.Y[2]})});
          if (ext <= 30000) {
            EXPECT_EQ(t.wide, 0) << ref.tri << ": edge values of a small piece fit 32 bits";
          }
          (ext <= 30000 ? checked_lanes : checked_scalar) += 1;
        }
      }
      for (std::size_t t = 0; t < want.size(); ++t) EXPECT_EQ(seen[t], want[t].kept) << "triangle " << t;
    }
  }
  set_kernel_isa(saved);
  // Both paths were exercised.
  EXPECT_GT(checked_lanes, 1000u);
  EXPECT_GT(q_differs, 1000u) << "the vertices' q must differ for the q checks to mean anything";
  EXPECT_GT(dropped.size(), 400u);
  EXPECT_GT(checked_scalar, 100u);
}
