#include "pipeline/rasterizer.h"

#include <algorithm>
#include <cstring>

#include "shadelab/cpu_dispatch.h"

// The lane helpers below pass vector values; they are always inlined, so the
// ABI note about vector arguments without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace shadelab {

void TileBuffers::reset(int tile_x0, int tile_y0, int width, int height, int capacity_side) {
  x0 = tile_x0, y0 = tile_y0, w = width, h = height;
  // Padding: the rasterizer reads and writes back whole lane groups, up to
  // kRasterLanes - 1 pixels past a row's end (into the next row, or here).
  const std::size_t cap =
      static_cast<std::size_t>(capacity_side) * static_cast<std::size_t>(capacity_side) + kRasterLanes;
  if (depth.size() < cap) {
    depth.resize(cap);
    vis.resize(cap);
    w0.resize(cap);
    w1.resize(cap);
    w2.resize(cap);
  }
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::fill_n(depth.begin(), n + kRasterLanes, 1.0f);
  std::fill_n(vis.begin(), n + kRasterLanes, 0u);
}

namespace {

struct Span {
  int px0, py0, px1, py1;
};

// Pieces whose edge values provably fit in 32 bits (nearly all): a row is
// processed in groups of L pixels, as GCC vector-extension values (lowered to
// SSE2, AVX2 or AVX-512 instructions by the function's target; the same IEEE
// operations in every case). Every lane computes its edge values, the depth
// and the barycentric numerators, and the depth test selects, per lane,
// between the new and the old values. Edge values are accumulated in
// uint32_t lanes (exact: setup proved every value met fits in int32; wrapping
// is well defined).
template <int L>
struct Lanes;
template <>
struct Lanes<4> {
  typedef float F __attribute__((vector_size(16)));
  typedef std::int32_t I __attribute__((vector_size(16)));
  typedef std::uint32_t U __attribute__((vector_size(16)));
  static constexpr I index = {0, 1, 2, 3};
};
template <>
struct Lanes<8> {
  typedef float F __attribute__((vector_size(32)));
  typedef std::int32_t I __attribute__((vector_size(32)));
  typedef std::uint32_t U __attribute__((vector_size(32)));
  static constexpr I index = {0, 1, 2, 3, 4, 5, 6, 7};
};

template <class V, class T>
[[gnu::always_inline]] inline V load_lanes(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
[[gnu::always_inline]] inline void store_lanes(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

// Adds each lane's count of depth-test passes to `lane_passes` (summed by
// the caller once per chunk, not per piece).
template <int L, bool Persp>
[[gnu::always_inline]] inline void raster_narrow(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s,
                                                 typename Lanes<L>::U& lane_passes) {
  using F = typename Lanes<L>::F;
  using I = typename Lanes<L>::I;
  using U = typename Lanes<L>::U;
  std::uint32_t sx[3], sy[3], row[3], bias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
    sx[k] = static_cast<std::uint32_t>(t.Y[k1] - t.Y[k2]) * static_cast<std::uint32_t>(kSubpixel);  // dE/dx
    sy[k] = static_cast<std::uint32_t>(t.X[k2] - t.X[k1]) * static_cast<std::uint32_t>(kSubpixel);  // dE/dy
    bias[k] = ((t.top_left >> k) & 1u) ? 0u : 0xffffffffu;                                            // -1
    row[k] = edge_at_box(t, k) + static_cast<std::uint32_t>(s.px0 - t.x0) * sx[k] +
             static_cast<std::uint32_t>(s.py0 - t.y0) * sy[k];
  }
  const I lane_index = Lanes<L>::index;
  const U lane_u = (U)lane_index;
  const U lane0 = lane_u * sx[0], lane1 = lane_u * sx[1], lane2 = lane_u * sx[2];
  const std::uint32_t gx0 = static_cast<std::uint32_t>(L) * sx[0], gx1 = static_cast<std::uint32_t>(L) * sx[1],
                      gx2 = static_cast<std::uint32_t>(L) * sx[2];
  const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  const float q0 = t.q[0], q1 = t.q[1], q2 = t.q[2];
  const std::uint32_t b0 = bias[0], b1 = bias[1], b2 = bias[2];
  const int span = s.px1 - s.px0;
  float* depth = tile.depth.data();
  std::uint32_t* vis = tile.vis.data();
  float* W0 = tile.w0.data();
  float* W1 = tile.w1.data();
  float* W2 = tile.w2.data();
  U passes = lane_passes;
  const I idv = I{} + static_cast<std::int32_t>(id);
  const std::size_t pitch = static_cast<std::size_t>(tile.w);
  std::size_t base = static_cast<std::size_t>(s.py0 - tile.y0) * pitch + static_cast<std::size_t>(s.px0 - tile.x0);
  std::uint32_t r0 = row[0], r1 = row[1], r2 = row[2];
  const std::uint32_t sy0 = sy[0], sy1 = sy[1], sy2 = sy[2];
  for (int y = s.py0; y <= s.py1; ++y, base += pitch, r0 += sy0, r1 += sy1, r2 += sy2) {
    std::uint32_t g0 = r0, g1 = r1, g2 = r2;
    for (int xs = 0; xs <= span; xs += L) {
      const std::size_t i = base + static_cast<std::size_t>(xs);
      const U e0 = g0 + lane0, e1 = g1 + lane1, e2 = g2 + lane2;
      // Depth and weights from the unbiased edge values.
      const F f0 = __builtin_convertvector((I)(e0 - b0), F);
      const F f1 = __builtin_convertvector((I)(e1 - b1), F);
      const F f2 = __builtin_convertvector((I)(e2 - b2), F);
      const F z = z0 + f1 * dz1 + f2 * dz2;
      const F old = load_lanes<F>(depth + i);
      const U all = e0 | e1 | e2;
      const I pass = ((I)all >= 0) & (lane_index <= span - xs) & (z < old);
      store_lanes(depth + i, pass ? z : old);
      store_lanes(vis + i, pass ? idv : load_lanes<I>(vis + i));
      store_lanes(W0 + i, pass ? (Persp ? f0 * q0 : f0) : load_lanes<F>(W0 + i));
      store_lanes(W1 + i, pass ? (Persp ? f1 * q1 : f1) : load_lanes<F>(W1 + i));
      store_lanes(W2 + i, pass ? (Persp ? f2 * q2 : f2) : load_lanes<F>(W2 + i));
      passes -= (U)pass;  // pass lanes are -1
      g0 += gx0, g1 += gx1, g2 += gx2;
    }
  }
  lane_passes = passes;
}

template <int L>
[[gnu::always_inline]] inline std::uint64_t lane_sum(const typename Lanes<L>::U& v) {
  std::uint64_t sum = 0;
  for (int l = 0; l < L; ++l) sum += v[l];
  return sum;
}

template <int L, bool Persp>
std::uint64_t raster_narrow_count(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s) {
  typename Lanes<L>::U passes{};
  raster_narrow<L, Persp>(t, tile, id, s, passes);
  return lane_sum<L>(passes);
}

// One pixel of the scalar paths: depth test LESS, then the piece id and the
// barycentric numerators (E_k / w_k, or E_k for affine interpolation), as
// the lane loop stores them. Returns 1 for a fragment that passed.
[[gnu::always_inline]] inline std::uint64_t depth_test(const TriSetup& t, TileBuffers& tile, std::size_t i,
                                                       std::uint32_t id, float z, float f0, float f1, float f2,
                                                       bool persp) {
  if (!(z < tile.depth[i])) return 0;
  tile.depth[i] = z;
  tile.vis[i] = id;
  tile.w0[i] = persp ? f0 * t.q[0] : f0;
  tile.w1[i] = persp ? f1 * t.q[1] : f1;
  tile.w2[i] = persp ? f2 * t.q[2] : f2;
  return 1;
}

// Tiny pieces whose covered centers (at most 4) setup already found: the
// same edge values, depth and weights as raster_narrow, one center at a time.
template <bool Persp>
[[gnu::always_inline]] inline std::uint64_t raster_micro(const TriSetup& t, TileBuffers& tile, std::uint32_t id) {
  std::uint32_t sx[3], sy[3], bias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
    sx[k] = static_cast<std::uint32_t>(t.Y[k1] - t.Y[k2]) * static_cast<std::uint32_t>(kSubpixel);
    sy[k] = static_cast<std::uint32_t>(t.X[k2] - t.X[k1]) * static_cast<std::uint32_t>(kSubpixel);
    bias[k] = ((t.top_left >> k) & 1u) ? 0u : 0xffffffffu;
  }
  const std::uint32_t box_e0 = edge_at_box(t, 0), box_e1 = edge_at_box(t, 1), box_e2 = edge_at_box(t, 2);
  std::uint64_t fragments = 0;
  for (unsigned m = t.micro; m != 0; m &= m - 1) {
    const unsigned bit = static_cast<unsigned>(__builtin_ctz(m));
    const int i = static_cast<int>(bit & 1u), j = static_cast<int>(bit >> 1);
    const int x = t.x0 + i, y = t.y0 + j;
    if (x < tile.x0 || x >= tile.x0 + tile.w || y < tile.y0 || y >= tile.y0 + tile.h) continue;
    const std::uint32_t ui = static_cast<std::uint32_t>(i), uj = static_cast<std::uint32_t>(j);
    const std::uint32_t e0 = box_e0 + ui * sx[0] + uj * sy[0];
    const std::uint32_t e1 = box_e1 + ui * sx[1] + uj * sy[1];
    const std::uint32_t e2 = box_e2 + ui * sx[2] + uj * sy[2];
    const float f0 = static_cast<float>(static_cast<std::int32_t>(e0 - bias[0]));
    const float f1 = static_cast<float>(static_cast<std::int32_t>(e1 - bias[1]));
    const float f2 = static_cast<float>(static_cast<std::int32_t>(e2 - bias[2]));
    const float z = t.z0 + f1 * t.dz1 + f2 * t.dz2;
    const std::size_t idx = static_cast<std::size_t>(y - tile.y0) * static_cast<std::size_t>(tile.w) +
                            static_cast<std::size_t>(x - tile.x0);
    fragments += depth_test(t, tile, idx, id, z, f0, f1, f2, Persp);
  }
  return fragments;
}

// Huge pieces (beyond 32 bits): one pixel at a time in 64-bit integers.
std::uint64_t raster_wide(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s, bool persp) {
  std::int64_t step_x[3], step_y[3], row[3], bias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const std::int64_t dx = t.X[k2] - t.X[k1], dy = t.Y[k2] - t.Y[k1];
    step_x[k] = -dy * kSubpixel;
    step_y[k] = dx * kSubpixel;
    bias[k] = ((t.top_left >> k) & 1u) ? 0 : -1;
    row[k] = edge_value(t, k, std::int64_t{s.px0} * kSubpixel + kHalfPixel, std::int64_t{s.py0} * kSubpixel + kHalfPixel) +
             bias[k];
  }
  std::uint64_t fragments = 0;
  for (int y = s.py0; y <= s.py1; ++y) {
    std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    const std::size_t base = static_cast<std::size_t>(y - tile.y0) * static_cast<std::size_t>(tile.w);
    for (int x = s.px0; x <= s.px1; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        const float f1 = static_cast<float>(e1 - bias[1]), f2 = static_cast<float>(e2 - bias[2]);
        const float z = t.z0 + f1 * t.dz1 + f2 * t.dz2;
        const std::size_t i = base + static_cast<std::size_t>(x - tile.x0);
        fragments += depth_test(t, tile, i, id, z, static_cast<float>(e0 - bias[0]), f1, f2, persp);
      }
      e0 += step_x[0], e1 += step_x[1], e2 += step_x[2];
    }
    row[0] += step_y[0], row[1] += step_y[1], row[2] += step_y[2];
  }
  return fragments;
}

[[gnu::always_inline]] inline bool clip_span(const TriSetup& t, const TileBuffers& tile, Span& s) {
  s.px0 = std::max<int>(t.x0, tile.x0), s.px1 = std::min<int>(t.x1, tile.x0 + tile.w - 1);
  s.py0 = std::max<int>(t.y0, tile.y0), s.py1 = std::min<int>(t.y1, tile.y0 + tile.h - 1);
  return s.px0 <= s.px1 && s.py0 <= s.py1;
}

inline constexpr std::uint32_t kPrefetchAhead = 8;

template <int L, bool Persp>
[[gnu::always_inline]] inline void raster_tile_body(const std::vector<SetupChunk>& chunks, std::uint32_t chunk_count,
                                                    int tile_index, TileBuffers& tile) {
  std::uint64_t fragments = 0;
  const std::size_t ti = static_cast<std::size_t>(tile_index);
  for (std::uint32_t c = 0; c < chunk_count; ++c) {
    // Per-lane pass counts of narrow pieces, summed every kFlushPieces
    // pieces: a piece adds at most rows x groups <= 1024 x 256 = 2^18 to a
    // lane, so 4096 pieces stay below 2^32.
    typename Lanes<L>::U lane_passes{};
    constexpr std::uint32_t kFlushPieces = 4096;
    std::uint32_t since_flush = 0;
    const SetupChunk& ch = chunks[c];
    const std::uint32_t begin = ch.offsets[ti], end = ch.offsets[ti + 1];
    const TriSetup* tris = ch.tris.data();
    const std::uint32_t* items = ch.items.data();
    for (std::uint32_t k = begin; k < end; ++k) {
      // The records of one tile are scattered through the chunk's array:
      // ask for one a few pieces ahead (its first touch was the hottest
      // instruction of the tile loop).
      if (k + kPrefetchAhead < end) __builtin_prefetch(&tris[items[k + kPrefetchAhead]]);
      const std::uint32_t index = items[k];
      const TriSetup& t = tris[index];
      const std::uint32_t id = piece_id(c, index);
      if (t.micro) {
        fragments += raster_micro<Persp>(t, tile, id);
        continue;
      }
      Span s;
      if (!clip_span(t, tile, s)) continue;
      if (t.wide)
        fragments += raster_wide(t, tile, id, s, Persp);
      else {
        raster_narrow<L, Persp>(t, tile, id, s, lane_passes);
        if (++since_flush == kFlushPieces) {
          fragments += lane_sum<L>(lane_passes);
          lane_passes = typename Lanes<L>::U{};
          since_flush = 0;
        }
      }
    }
    fragments += lane_sum<L>(lane_passes);
  }
  tile.fragments += fragments;
}

using TileFn = void (*)(const std::vector<SetupChunk>&, std::uint32_t, int, TileBuffers&);

template <bool Persp>
void raster_tile_baseline(const std::vector<SetupChunk>& c, std::uint32_t n, int t, TileBuffers& tile) {
  raster_tile_body<4, Persp>(c, n, t, tile);
}
#if SHADELAB_ISA_DISPATCH
template <bool Persp>
[[SHADELAB_TARGET_AVX2]] void raster_tile_avx2(const std::vector<SetupChunk>& c, std::uint32_t n, int t,
                                               TileBuffers& tile) {
  raster_tile_body<8, Persp>(c, n, t, tile);
}
template <bool Persp>
[[SHADELAB_TARGET_AVX512]] void raster_tile_avx512(const std::vector<SetupChunk>& c, std::uint32_t n, int t,
                                                   TileBuffers& tile) {
  raster_tile_body<8, Persp>(c, n, t, tile);
}
#endif

template <bool Persp>
TileFn pick() {
  return SHADELAB_PICK_KERNEL(raster_tile_baseline<Persp>, raster_tile_avx2<Persp>, raster_tile_avx512<Persp>);
}

}  // namespace

void rasterize(const TriSetup& t, TileBuffers& tile, std::uint32_t id, bool perspective_correct) {
  if (t.micro) {
    tile.fragments += perspective_correct ? raster_micro<true>(t, tile, id) : raster_micro<false>(t, tile, id);
    return;
  }
  Span s;
  if (!clip_span(t, tile, s)) return;
  if (t.wide)
    tile.fragments += raster_wide(t, tile, id, s, perspective_correct);
  else if (perspective_correct)
    tile.fragments += raster_narrow_count<4, true>(t, tile, id, s);
  else
    tile.fragments += raster_narrow_count<4, false>(t, tile, id, s);
}

void rasterize_tile(const std::vector<SetupChunk>& chunks, std::uint32_t chunk_count, int tile_index, TileBuffers& tile,
                    bool perspective_correct) {
  (perspective_correct ? pick<true>() : pick<false>())(chunks, chunk_count, tile_index, tile);
}

}  // namespace shadelab
