#include "pipeline/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  blocks_x = (w + kDepthBlock - 1) / kDepthBlock;
  const std::size_t blocks = static_cast<std::size_t>(blocks_x) * static_cast<std::size_t>((h + kDepthBlock - 1) / kDepthBlock);
  zmax.assign(blocks, 1.0f);  // the cleared depth
  zmin.assign(blocks, 1.0f);
  unblocked = false;
  has_last_blocked = false;
  cover.assign(blocks, 0);
  zcover.assign(blocks, 1.0f);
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
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t M __attribute__((vector_size(32)));  // a D comparison's lanes
  static constexpr I index = {0, 1, 2, 3};
  static constexpr D dindex = {0, 1, 2, 3};
};
template <>
struct Lanes<8> {
  typedef float F __attribute__((vector_size(32)));
  typedef std::int32_t I __attribute__((vector_size(32)));
  typedef std::uint32_t U __attribute__((vector_size(32)));
  typedef double D __attribute__((vector_size(64)));
  typedef std::int64_t M __attribute__((vector_size(64)));
  static constexpr I index = {0, 1, 2, 3, 4, 5, 6, 7};
  static constexpr D dindex = {0, 1, 2, 3, 4, 5, 6, 7};
};

// True if any lane of an integer mask vector is set.
template <class V>
[[gnu::always_inline]] inline bool any_lane(const V& v) {
  constexpr int n = sizeof(V) / sizeof(std::uint64_t);
  std::uint64_t w[n];
  std::memcpy(w, &v, sizeof v);
  std::uint64_t acc = 0;
  for (int k = 0; k < n; ++k) acc |= w[k];
  return acc != 0;
}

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

// A piece's three edges at once, edge k in lane k of four (lane 3 is not
// used): dE_k/dx and dE_k/dy per pixel, the fill-rule bias (0, or -1 where
// edge k is not top-left) and E_k at the center of the box's first pixel,
// bias included. The same wrapping 32-bit operations per edge as
// edge_at_box and the scalar steps, so the same values; a handful of vector
// operations instead of ~150 scalar ones a piece.
struct PieceEdges {
  typedef std::uint32_t U4 __attribute__((vector_size(16)));
  U4 sx, sy, bias, box;
};
[[gnu::always_inline]] inline PieceEdges piece_edges(const TriSetup& t) {
  using U4 = PieceEdges::U4;
  static_assert(offsetof(TriSetup, X) + 4 * sizeof(std::uint32_t) <= sizeof(TriSetup) &&
                offsetof(TriSetup, Y) + 4 * sizeof(std::uint32_t) <= sizeof(TriSetup));
  U4 X, Y;
  std::memcpy(&X, t.X, sizeof X);  // X[0..2], then Y[0] (lane 3, unused)
  std::memcpy(&Y, t.Y, sizeof Y);  // Y[0..2], then x0, y0 (lane 3, unused)
  // lane k: vertices k1 = k + 1 and k2 = k + 2 (mod 3)
  const U4 X1 = __builtin_shufflevector(X, X, 1, 2, 0, 3), X2 = __builtin_shufflevector(X, X, 2, 0, 1, 3);
  const U4 Y1 = __builtin_shufflevector(Y, Y, 1, 2, 0, 3), Y2 = __builtin_shufflevector(Y, Y, 2, 0, 1, 3);
  const U4 dx = X2 - X1, dy = Y2 - Y1;
  const std::uint32_t sub = static_cast<std::uint32_t>(kSubpixel);
  PieceEdges p;
  p.sx = (Y1 - Y2) * sub;
  p.sy = dx * sub;
  const U4 tl_bit = {1u, 2u, 4u, 8u};
  p.bias = (U4)((tl_bit & static_cast<std::uint32_t>(t.top_left)) == 0u);  // -1 where not top-left
  const std::uint32_t px = static_cast<std::uint32_t>(t.x0) * sub + kHalfPixel;
  const std::uint32_t py = static_cast<std::uint32_t>(t.y0) * sub + kHalfPixel;
  p.box = dx * (py - Y1) - dy * (px - X1) + p.bias;
  return p;
}

// The depth test of one lane group, shared by both lane loops: LESS against
// the tile's depth, then, where a lane passes, the depth, the piece id and
// the barycentric numerators (E_k / w_k, or E_k for affine interpolation);
// elsewhere the tile keeps what it had. Counts covered and passing lanes.
// SkipHidden: a group where no lane passes stores nothing (a branch per
// group: worth it in the blocks of large pieces, where whole groups are
// hidden or outside; small pieces take the branch-free path).
template <int L, bool Persp>
struct LaneDepthTest {
  using F = typename Lanes<L>::F;
  using I = typename Lanes<L>::I;
  using U = typename Lanes<L>::U;
  float* depth;
  std::uint32_t* vis;
  float *w0, *w1, *w2;
  I id;
  float q0, q1, q2;
  LaneDepthTest(TileBuffers& tile, const TriSetup& t, std::uint32_t piece)
      : depth(tile.depth.data()), vis(tile.vis.data()), w0(tile.w0.data()), w1(tile.w1.data()), w2(tile.w2.data()),
        id(I{} + static_cast<std::int32_t>(piece)), q0(t.q[0]), q1(t.q[1]), q2(t.q[2]) {}
  template <bool SkipHidden>
  [[gnu::always_inline]] void run(std::size_t i, const I& covered, const F& z, const F& f0, const F& f1, const F& f2,
                                  U& passes, U& tested) const {
    const F old = load_lanes<F>(depth + i);
    const I pass = covered & (z < old);
    tested -= (U)covered;  // covered and passing lanes are -1
    if (SkipHidden && !any_lane(pass)) return;
    store_lanes(depth + i, pass ? z : old);
    store_lanes(vis + i, pass ? id : load_lanes<I>(vis + i));
    store_lanes(w0 + i, pass ? (Persp ? f0 * q0 : f0) : load_lanes<F>(w0 + i));
    store_lanes(w1 + i, pass ? (Persp ? f1 * q1 : f1) : load_lanes<F>(w1 + i));
    store_lanes(w2 + i, pass ? (Persp ? f2 * q2 : f2) : load_lanes<F>(w2 + i));
    passes -= (U)pass;
  }
  // A lane group where every lane is covered and provably passes: the new
  // values are stored without reading the old ones.
  [[gnu::always_inline]] void store_all(std::size_t i, const F& z, const F& f0, const F& f1, const F& f2, U& passes,
                                        U& tested) const {
    store_lanes(depth + i, z);
    store_lanes(vis + i, id);
    store_lanes(w0 + i, Persp ? f0 * q0 : f0);
    store_lanes(w1 + i, Persp ? f1 * q1 : f1);
    store_lanes(w2 + i, Persp ? f2 * q2 : f2);
    passes += 1u;
    tested += 1u;
  }
};


// Adds each lane's count of depth-test passes to `lane_passes` and of
// covered centers tested to `lane_tested` (summed by the caller every few
// thousand pieces, not per piece).
// SkipHidden: see LaneDepthTest. AllPass: every center of the span is
// covered and passes (raster_blocked proved it), and the span's width is a
// multiple of L.
template <int L, bool Persp, bool SkipHidden = false, bool AllPass = false>
[[gnu::always_inline]] inline void raster_narrow(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s,
                                                 typename Lanes<L>::U& lane_passes,
                                                 typename Lanes<L>::U& lane_tested) {
  using F = typename Lanes<L>::F;
  using I = typename Lanes<L>::I;
  using U = typename Lanes<L>::U;
  const PieceEdges pe = piece_edges(t);
  const PieceEdges::U4 row = pe.box + static_cast<std::uint32_t>(s.px0 - t.x0) * pe.sx +
                             static_cast<std::uint32_t>(s.py0 - t.y0) * pe.sy;  // E_k at the span's first center
  const PieceEdges::U4 sx = pe.sx, sy = pe.sy, bias = pe.bias;
  const I lane_index = Lanes<L>::index;
  const U lane_u = (U)lane_index;
  const U lane0 = lane_u * sx[0], lane1 = lane_u * sx[1], lane2 = lane_u * sx[2];
  const std::uint32_t gx0 = static_cast<std::uint32_t>(L) * sx[0], gx1 = static_cast<std::uint32_t>(L) * sx[1],
                      gx2 = static_cast<std::uint32_t>(L) * sx[2];
  const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  const std::uint32_t b0 = bias[0], b1 = bias[1], b2 = bias[2];
  const int span = s.px1 - s.px0;
  const LaneDepthTest<L, Persp> depth_test(tile, t, id);
  U passes = lane_passes, tested = lane_tested;
  const std::size_t pitch = static_cast<std::size_t>(tile.w);
  std::size_t base = static_cast<std::size_t>(s.py0 - tile.y0) * pitch + static_cast<std::size_t>(s.px0 - tile.x0);
  std::uint32_t r0 = row[0], r1 = row[1], r2 = row[2];
  const std::uint32_t sy0 = sy[0], sy1 = sy[1], sy2 = sy[2];
  for (int y = s.py0; y <= s.py1; ++y, base += pitch, r0 += sy0, r1 += sy1, r2 += sy2) {
    std::uint32_t g0 = r0, g1 = r1, g2 = r2;
    for (int xs = 0; xs <= span; xs += L, g0 += gx0, g1 += gx1, g2 += gx2) {
      const std::size_t i = base + static_cast<std::size_t>(xs);
      const U e0 = g0 + lane0, e1 = g1 + lane1, e2 = g2 + lane2;
      // Depth and weights from the unbiased edge values.
      const F f0 = __builtin_convertvector((I)(e0 - b0), F);
      const F f1 = __builtin_convertvector((I)(e1 - b1), F);
      const F f2 = __builtin_convertvector((I)(e2 - b2), F);
      const F z = z0 + f1 * dz1 + f2 * dz2;
      const U all = e0 | e1 | e2;
      if constexpr (AllPass) {
        depth_test.store_all(i, z, f0, f1, f2, passes, tested);
      } else {
        const I covered = ((I)all >= 0) & (lane_index <= span - xs);
        depth_test.template run<SkipHidden>(i, covered, z, f0, f1, f2, passes, tested);
      }
    }
  }
  lane_passes = passes;
  lane_tested = tested;
}

template <int L>
[[gnu::always_inline]] inline std::uint64_t lane_sum(const typename Lanes<L>::U& v) {
  std::uint64_t sum = 0;
  for (int l = 0; l < L; ++l) sum += v[l];
  return sum;
}

template <int L, bool Persp>
std::uint64_t raster_narrow_count(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s) {
  typename Lanes<L>::U passes{}, tested{};
  raster_narrow<L, Persp>(t, tile, id, s, passes, tested);
  tile.tested += lane_sum<L>(tested);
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
  using U4 = PieceEdges::U4;
  typedef std::int32_t I4 __attribute__((vector_size(16)));
  typedef float F4 __attribute__((vector_size(16)));
  const PieceEdges pe = piece_edges(t);
  std::uint64_t fragments = 0;
  for (unsigned m = t.micro; m != 0; m &= m - 1) {
    const unsigned bit = static_cast<unsigned>(__builtin_ctz(m));
    const int i = static_cast<int>(bit & 1u), j = static_cast<int>(bit >> 1);
    const int x = t.x0 + i, y = t.y0 + j;
    if (x < tile.x0 || x >= tile.x0 + tile.w || y < tile.y0 || y >= tile.y0 + tile.h) continue;
    // E_k at center (x0 + i, y0 + j), i, j in {0, 1}: box + i sx + j sy
    const U4 e = pe.box + (pe.sx & (0u - static_cast<std::uint32_t>(i))) + (pe.sy & (0u - static_cast<std::uint32_t>(j)));
    const F4 f = __builtin_convertvector((I4)(e - pe.bias), F4);  // unbiased, as the lane loop
    const float z = t.z0 + f[1] * t.dz1 + f[2] * t.dz2;
    const std::size_t idx = static_cast<std::size_t>(y - tile.y0) * static_cast<std::size_t>(tile.w) +
                            static_cast<std::size_t>(x - tile.x0);
    ++tile.tested;
    fragments += depth_test(t, tile, idx, id, z, f[0], f[1], f[2], Persp);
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
        ++tile.tested;
        fragments += depth_test(t, tile, i, id, z, static_cast<float>(e0 - bias[0]), f1, f2, persp);
      }
      e0 += step_x[0], e1 += step_x[1], e2 += step_x[2];
    }
    row[0] += step_y[0], row[1] += step_y[1], row[2] += step_y[2];
  }
  return fragments;
}

// Pieces whose edge values exceed 32 bits, in lanes of doubles: every edge
// value is an integer below 2^52 in magnitude (coordinates are within the
// guard band, under 2^24 in 24.8 fixed point, so products and their sums stay
// under 2^51), hence exact in a double, and its sign test exact. float(E)
// from that double rounds once, as from the 64-bit integer: the same bits as
// raster_wide below, which stays as the one-piece path and the reference.
template <int L, bool Persp, bool SkipHidden, bool AllPass = false>
[[gnu::always_inline]] inline void raster_wide_lanes(const TriSetup& t, TileBuffers& tile, std::uint32_t id,
                                                     const Span& s, typename Lanes<L>::U& lane_passes,
                                                     typename Lanes<L>::U& lane_tested) {
  using F = typename Lanes<L>::F;
  using I = typename Lanes<L>::I;
  using U = typename Lanes<L>::U;
  using D = typename Lanes<L>::D;
  using M = typename Lanes<L>::M;
  double step_x[3], step_y[3], row[3], bias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const std::int64_t dx = t.X[k2] - t.X[k1], dy = t.Y[k2] - t.Y[k1];
    step_x[k] = static_cast<double>(-dy * kSubpixel);
    step_y[k] = static_cast<double>(dx * kSubpixel);
    const std::int64_t b = ((t.top_left >> k) & 1u) ? 0 : -1;
    bias[k] = static_cast<double>(b);
    row[k] = static_cast<double>(
        edge_value(t, k, std::int64_t{s.px0} * kSubpixel + kHalfPixel, std::int64_t{s.py0} * kSubpixel + kHalfPixel) + b);
  }
  const D lane = Lanes<L>::dindex;
  const D lx0 = lane * step_x[0], lx1 = lane * step_x[1], lx2 = lane * step_x[2];
  const double gx0 = L * step_x[0], gx1 = L * step_x[1], gx2 = L * step_x[2];
  const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  const double b0 = bias[0], b1 = bias[1], b2 = bias[2];
  const I lane_index = Lanes<L>::index;
  const int span = s.px1 - s.px0;
  const LaneDepthTest<L, Persp> depth_test(tile, t, id);
  U passes = lane_passes, tested = lane_tested;
  const std::size_t pitch = static_cast<std::size_t>(tile.w);
  std::size_t base = static_cast<std::size_t>(s.py0 - tile.y0) * pitch + static_cast<std::size_t>(s.px0 - tile.x0);
  double r0 = row[0], r1 = row[1], r2 = row[2];
  for (int y = s.py0; y <= s.py1; ++y, base += pitch, r0 += step_y[0], r1 += step_y[1], r2 += step_y[2]) {
    double g0 = r0, g1 = r1, g2 = r2;
    for (int xs = 0; xs <= span; xs += L, g0 += gx0, g1 += gx1, g2 += gx2) {
      const std::size_t i = base + static_cast<std::size_t>(xs);
      const D e0 = g0 + lx0, e1 = g1 + lx1, e2 = g2 + lx2;
      const M inside = (e0 >= 0.0) & (e1 >= 0.0) & (e2 >= 0.0);
      const F f0 = __builtin_convertvector(e0 - b0, F);
      const F f1 = __builtin_convertvector(e1 - b1, F);
      const F f2 = __builtin_convertvector(e2 - b2, F);
      const F z = z0 + f1 * dz1 + f2 * dz2;
      if constexpr (AllPass) {
        depth_test.store_all(i, z, f0, f1, f2, passes, tested);
      } else {
        const I covered = __builtin_convertvector(inside, I) & (lane_index <= span - xs);
        depth_test.template run<SkipHidden>(i, covered, z, f0, f1, f2, passes, tested);
      }
    }
  }
  lane_passes = passes;
  lane_tested = tested;
}

// The sign bits of 8 int64 lanes, lane l at bit l.
template <class V>
[[gnu::always_inline]] inline std::uint64_t sign_bits(const V& v) {
#if defined(__SSE2__)
  __m128d part[4];
  std::memcpy(part, &v, sizeof part);
  return static_cast<std::uint64_t>(_mm_movemask_pd(part[0]) | _mm_movemask_pd(part[1]) << 2 |
                                    _mm_movemask_pd(part[2]) << 4 | _mm_movemask_pd(part[3]) << 6);
#else
  std::uint64_t bits = 0;
  for (int l = 0; l < 8; ++l) bits |= static_cast<std::uint64_t>(v[l] < 0) << l;
  return bits;
#endif
}

// The centers of a w x h block (w, h <= 8) that a piece covers, as bits
// y * 8 + x: the same sign test of the same exact edge values as the row
// loops, from the biased values e at the block's first center and the
// integer steps per pixel (all below 2^52 in magnitude, so exact in int64).
[[gnu::always_inline]] inline std::uint64_t block_coverage(const std::int64_t e[3], const std::int64_t sx[3],
                                                           const std::int64_t sy[3], int w, int h) {
  typedef std::int64_t V __attribute__((vector_size(64)));
  const V lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::uint64_t in_row = (1ull << w) - 1;
  V r0 = e[0] + lane * sx[0], r1 = e[1] + lane * sx[1], r2 = e[2] + lane * sx[2];
  std::uint64_t mask = 0;
  for (int y = 0; y < h; ++y, r0 += sy[0], r1 += sy[1], r2 += sy[2]) {
    const V any_negative = r0 | r1 | r2;  // sign bit set: outside some edge
    mask |= (~sign_bits(any_negative) & in_row) << (8 * y);
  }
  return mask;
}

// The bits of a w x h block's centers.
[[gnu::always_inline]] inline std::uint64_t block_cells(int w, int h) {
  const std::uint64_t row = (1ull << w) - 1;
  std::uint64_t mask = 0;
  for (int y = 0; y < h; ++y) mask |= row << (8 * y);
  return mask;
}

// The float nearest to v on the side that keeps a bound: at most / at least v.
[[gnu::always_inline]] inline float float_below(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -1.0f) : f;
}
[[gnu::always_inline]] inline float float_above(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, 2.0f) : f;
}

// Floor and ceiling of a / b for b > 0.
[[gnu::always_inline]] inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// Narrows [lo, hi] to the blocks bx = first + j (j >= 0) where a + j * step >= 0.
[[gnu::always_inline]] inline void keep_nonnegative(int& lo, int& hi, int first, std::int64_t a, std::int64_t step) {
  constexpr std::int64_t kFar = 1 << 20;  // beyond any tile's blocks
  if (step == 0) {
    if (a < 0) hi = lo - 1;
  } else if (step > 0) {
    const std::int64_t j = -floor_div(a, step);  // ceil(-a / step)
    lo = std::max<std::int64_t>(lo, first + std::clamp<std::int64_t>(j, -kFar, kFar));
  } else {
    const std::int64_t j = floor_div(a, -step);
    hi = std::min<std::int64_t>(hi, first + std::clamp<std::int64_t>(j, -kFar, kFar));
  }
}

// A large piece, one kDepthBlock-square block of the tile at a time.
// Per block, from the exact edge values at its four corner centers (edge
// functions are affine, the block's centers a rectangle, so the extremes are
// at the corners; the corners are stepped from block to block in exact
// 64-bit integers): a block outside one edge is skipped; a block where the
// piece's depth is provably >= the block's bound (zmax) is skipped, since no
// center can pass LESS there; a block the piece covers only in part is
// skipped when the centers it covers all hold depths <= zcover <= the
// piece's (TileBuffers::cover); the rest is rasterized exactly as row by row
// (same integers, same float operations, so the same image). Per row of
// blocks, the blocks that can touch the piece and those wholly inside it
// are found first, from each edge's value along the row (treating every
// block as a full 8x8 one: a block cut by the tile's edge is a part of
// one), so the blocks outside are not visited and a constant-depth piece
// skips its hidden inner blocks by their bound alone. A block the
// piece covers entirely, with a depth provably below every depth the block
// holds (zmin), is stored without the depth test (every center passes). A
// block the piece covers entirely holds only depths <= the piece's, and its
// bound is tightened to the exact maximum.
//
// The depth bounds: a center's depth is computed in float as
// z0 + f1 dz1 + f2 dz2 (f_k = float(E_k), four roundings), within
// 4 * 2^-24 * (|z0| + |f1 dz1| + |f2 dz2|) of the exact plane. The plane's
// minimum (maximum) over the block (at a corner, in double) less (plus)
// 2^-21 times the largest such magnitude bounds every computed depth from
// below (above). A plane of constant depth (dz1 = dz2 = 0) computes z0
// exactly.
template <int L, bool Persp, bool Wide>
[[gnu::always_inline]] inline void raster_blocked(const TriSetup& t, TileBuffers& tile, std::uint32_t id, const Span& s,
                                                  typename Lanes<L>::U& lane_passes,
                                                  typename Lanes<L>::U& lane_tested) {
  const int bx_first = (s.px0 - tile.x0) / kDepthBlock, bx_last = (s.px1 - tile.x0) / kDepthBlock;
  const int by_first = (s.py0 - tile.y0) / kDepthBlock, by_last = (s.py1 - tile.y0) / kDepthBlock;
  const int gx = tile.x0 + bx_first * kDepthBlock, gy = tile.y0 + by_first * kDepthBlock;  // first block's first center
  std::int64_t sx[3], sy[3], row_e[3], unbias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
    sx[k] = std::int64_t{t.Y[k1] - t.Y[k2]} * kSubpixel;  // dE/dx per pixel
    sy[k] = std::int64_t{t.X[k2] - t.X[k1]} * kSubpixel;  // dE/dy per pixel
    unbias[k] = ((t.top_left >> k) & 1u) ? 0 : 1;
    row_e[k] = edge_value(t, k, std::int64_t{gx} * kSubpixel + kHalfPixel, std::int64_t{gy} * kSubpixel + kHalfPixel) -
               unbias[k];  // biased: negative = outside, as the row loops test it
  }
  const std::int64_t bsx[3] = {sx[0] * kDepthBlock, sx[1] * kDepthBlock, sx[2] * kDepthBlock};
  const std::int64_t bsy[3] = {sy[0] * kDepthBlock, sy[1] * kDepthBlock, sy[2] * kDepthBlock};
  const bool flat_depth = t.dz1 == 0.0f && t.dz2 == 0.0f;
  const double z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  const int tx1 = tile.x0 + tile.w - 1, ty1 = tile.y0 + tile.h - 1;
  constexpr int kLast = kDepthBlock - 1;
  std::int64_t lo_off[3], hi_off[3];  // the smallest and largest corner value of a full block, less its first center's
  for (int k = 0; k < 3; ++k) {
    lo_off[k] = std::min<std::int64_t>(0, kLast * sx[k]) + std::min<std::int64_t>(0, kLast * sy[k]);
    hi_off[k] = std::max<std::int64_t>(0, kLast * sx[k]) + std::max<std::int64_t>(0, kLast * sy[k]);
  }
  // For the inner blocks: the plane's smallest corner value of a full block
  // less its value at the first center, less the rounding bound of the
  // largest magnitude over all the blocks' centers (at the corners of their
  // rectangle: each |f_k dz_k| is convex).
  double zoff = 0.0;
  if (!flat_depth) {
    const double dzdx = double(sx[1]) * dz1 + double(sx[2]) * dz2, dzdy = double(sy[1]) * dz1 + double(sy[2]) * dz2;
    zoff = std::min(0.0, kLast * dzdx) + std::min(0.0, kLast * dzdy);
    const int rx[2] = {gx, std::min(tile.x0 + bx_last * kDepthBlock + kLast, tx1)};
    const int ry[2] = {gy, std::min(tile.y0 + by_last * kDepthBlock + kLast, ty1)};
    double mag = 0.0;
    for (int c = 0; c < 4; ++c) {
      const std::int64_t px = std::int64_t{rx[c & 1]} * kSubpixel + kHalfPixel, py = std::int64_t{ry[c >> 1]} * kSubpixel + kHalfPixel;
      const double f1 = double(edge_value(t, 1, px, py)), f2 = double(edge_value(t, 2, px, py));
      mag = std::max(mag, std::abs(z0) + std::abs(f1 * dz1) + std::abs(f2 * dz2));
    }
    zoff -= mag * 0x1p-21;
  }
  for (int by = by_first; by <= by_last; ++by, row_e[0] += bsy[0], row_e[1] += bsy[1], row_e[2] += bsy[2]) {
    const int cy0 = tile.y0 + by * kDepthBlock, cy1 = std::min(cy0 + kDepthBlock - 1, ty1);
    const int hy = cy1 - cy0;
    int touch0 = bx_first, touch1 = bx_last, in0 = bx_first, in1 = bx_last;
    for (int k = 0; k < 3; ++k) {
      keep_nonnegative(touch0, touch1, bx_first, row_e[k] + hi_off[k], bsx[k]);
      keep_nonnegative(in0, in1, bx_first, row_e[k] + lo_off[k], bsx[k]);
    }
    if (touch0 > touch1) continue;
    const double u1 = double(unbias[1]), u2 = double(unbias[2]);
    const float* zmax_row = tile.zmax.data() + static_cast<std::size_t>(by) * static_cast<std::size_t>(tile.blocks_x);
    const float* zmin_row = tile.zmin.data() + static_cast<std::size_t>(by) * static_cast<std::size_t>(tile.blocks_x);
    const std::int64_t skip = touch0 - bx_first;
    std::int64_t blk[3] = {row_e[0] + skip * bsx[0], row_e[1] + skip * bsx[1], row_e[2] + skip * bsx[2]};
    for (int bx = touch0; bx <= touch1; ++bx, blk[0] += bsx[0], blk[1] += bsx[1], blk[2] += bsx[2]) {
      // Wholly inside: skipped on a lower bound of its depth from the plane at
      // its first center (the general test below bounds it per corner).
      if (bx >= in0 && bx <= in1) {
        const double zl = flat_depth ? z0 : z0 + (double(blk[1]) + u1) * dz1 + (double(blk[2]) + u2) * dz2 + zoff;
        if (zl >= double(zmax_row[bx])) continue;
        // A run of full inner blocks a constant-depth piece passes everywhere
        // (z0 below each one's zmin): stored in one all-pass span.
        if (flat_depth && !tile.unblocked && hy == kLast) {
          int run_end = bx;  // last block of the run
          while (run_end + 1 <= in1 && tile.x0 + (run_end + 1) * kDepthBlock + kLast <= tx1 &&
                 z0 < double(zmin_row[run_end + 1]))
            ++run_end;
          if (z0 < double(zmin_row[bx]) && tile.x0 + bx * kDepthBlock + kLast <= tx1) {
            const Span run{tile.x0 + bx * kDepthBlock, cy0, tile.x0 + run_end * kDepthBlock + kLast, cy1};
            if constexpr (Wide)
              raster_wide_lanes<L, Persp, true, true>(t, tile, id, run, lane_passes, lane_tested);
            else
              raster_narrow<L, Persp, true, true>(t, tile, id, run, lane_passes, lane_tested);
            const std::size_t row_b = static_cast<std::size_t>(by) * static_cast<std::size_t>(tile.blocks_x);
            for (int r = bx; r <= run_end; ++r) {  // every center of these blocks now holds exactly z0
              tile.zmax[row_b + r] = tile.zmin[row_b + r] = tile.zcover[row_b + r] = t.z0;
              tile.cover[row_b + r] = ~0ull;
            }
            const std::int64_t n = run_end - bx;  // the loop's own step adds the last one
            blk[0] += n * bsx[0], blk[1] += n * bsx[1], blk[2] += n * bsx[2];
            bx = run_end;
            continue;
          }
        }
      }
      const int cx0 = tile.x0 + bx * kDepthBlock, cx1 = std::min(cx0 + kDepthBlock - 1, tx1);
      const int wx = cx1 - cx0;
      bool outside = false, inside = true;
      std::int64_t e[3][4];  // biased edge values at the corner centers
      for (int k = 0; k < 3; ++k) {
        e[k][0] = blk[k];
        e[k][1] = blk[k] + wx * sx[k];
        e[k][2] = blk[k] + hy * sy[k];
        e[k][3] = e[k][1] + hy * sy[k];
        const int negative = (e[k][0] < 0) + (e[k][1] < 0) + (e[k][2] < 0) + (e[k][3] < 0);
        outside |= negative == 4;
        inside &= negative == 0;
      }
      if (outside) continue;
      const std::size_t b = static_cast<std::size_t>(by) * static_cast<std::size_t>(tile.blocks_x) + static_cast<std::size_t>(bx);
      double zlo = z0, zhi = z0;
      if (!flat_depth) {
        double mag = 0.0;
        for (int c = 0; c < 4; ++c) {
          const double f1 = double(e[1][c] + unbias[1]), f2 = double(e[2][c] + unbias[2]);
          const double z = z0 + f1 * dz1 + f2 * dz2;
          const double m = std::abs(z0) + std::abs(f1 * dz1) + std::abs(f2 * dz2);
          zlo = c == 0 ? z : std::min(zlo, z);
          zhi = c == 0 ? z : std::max(zhi, z);
          mag = std::max(mag, m);
        }
        zlo -= mag * 0x1p-21;
        zhi += mag * 0x1p-21;
      }
      if (zlo >= double(tile.zmax[b])) continue;
      const Span block{std::max(s.px0, cx0), std::max(s.py0, cy0), std::min(s.px1, cx1), std::min(s.py1, cy1)};
      const bool whole = block.px0 == cx0 && block.px1 == cx1 && block.py0 == cy0 && block.py1 == cy1;
      const std::uint64_t cells = block_cells(wx + 1, hy + 1);
      std::uint64_t covered = cells;  // the centers the piece covers, within its box
      if (!inside || !whole) {
        const std::uint64_t in_span = block_cells(block.px1 - cx0 + 1, block.py1 - cy0 + 1) &
                                      ~block_cells(block.px0 - cx0, block.py1 - cy0 + 1) &
                                      ~block_cells(wx + 1, block.py0 - cy0);
        covered = block_coverage(blk, sx, sy, wx + 1, hy + 1) & in_span;
        if (covered == 0) continue;
        // Only centers that already hold a depth <= zcover <= the piece's: none can pass.
        if ((covered & ~tile.cover[b]) == 0 && zlo >= double(tile.zcover[b])) continue;
      }
      const bool all_pass = inside && whole && wx + 1 == kDepthBlock && !tile.unblocked && zhi < double(tile.zmin[b]);
      if constexpr (Wide) {
        if (all_pass)
          raster_wide_lanes<L, Persp, true, true>(t, tile, id, block, lane_passes, lane_tested);
        else
          raster_wide_lanes<L, Persp, true>(t, tile, id, block, lane_passes, lane_tested);
      } else {
        if (all_pass)
          raster_narrow<L, Persp, true, true>(t, tile, id, block, lane_passes, lane_tested);
        else
          raster_narrow<L, Persp, true>(t, tile, id, block, lane_passes, lane_tested);
      }
      tile.zmin[b] = std::min(tile.zmin[b], float_below(zlo));
      // Tighten the bound where it can drop: the piece covered the whole
      // block (every center now holds its depth or a nearer one), or the
      // block still had its cleared bound (pieces that each cover part of
      // it, e.g. the two triangles of a quad, may have covered it together).
      // A block drawn everywhere (every depth below the cleared 1) is
      // covered at depths <= its bound.
      if (all_pass && flat_depth) {
        tile.zmax[b] = t.z0;  // every center now holds exactly z0
      } else if (inside || tile.zmax[b] == 1.0f) {
        float zm = 0.0f;
        const float* depth = tile.depth.data();
        for (int y = cy0; y <= cy1; ++y) {
          const float* row = depth + static_cast<std::size_t>(y - tile.y0) * static_cast<std::size_t>(tile.w) +
                             static_cast<std::size_t>(cx0 - tile.x0);
          for (int x = 0; x <= wx; ++x) zm = std::max(zm, row[x]);
        }
        tile.zmax[b] = zm;
      }
      if (tile.zmax[b] < 1.0f) {
        tile.cover[b] = cells;
        tile.zcover[b] = tile.zmax[b];
      } else {
        // The centers the piece covered now hold depths <= the piece's maximum.
        tile.zcover[b] = tile.cover[b] ? std::max(tile.zcover[b], float_above(zhi)) : float_above(zhi);
        tile.cover[b] |= covered;
      }
    }
  }
}

// True if b covers the same centers as a with the same computed depths:
// positions, box and depth plane bit for bit (the first 44 bytes of the
// record) and the same fill rule.
[[gnu::always_inline]] inline bool same_coverage_and_depth(const TriSetup& a, const TriSetup& b) {
  static_assert(offsetof(TriSetup, dz2) + sizeof(float) == 44 && offsetof(TriSetup, X) == 0);
  return a.top_left == b.top_left && std::memcmp(&a, &b, 44) == 0;
}

[[gnu::always_inline]] inline bool clip_span(const TriSetup& t, const TileBuffers& tile, Span& s) {
  s.px0 = std::max<int>(t.x0, tile.x0), s.px1 = std::min<int>(t.x1, tile.x0 + tile.w - 1);
  s.py0 = std::max<int>(t.y0, tile.y0), s.py1 = std::min<int>(t.y1, tile.y0 + tile.h - 1);
  return s.px0 <= s.px1 && s.py0 <= s.py1;
}

inline constexpr std::uint32_t kPrefetchAhead = 16;

template <int L, bool Persp>
[[gnu::always_inline]] inline void raster_tile_body(const std::vector<SetupChunk>& chunks, const std::vector<TileBins>& bins,
                                                    std::uint32_t chunk_count, int tile_index, TileBuffers& tile) {
  std::uint64_t fragments = 0;
  const std::size_t ti = static_cast<std::size_t>(tile_index);
  bool unblocked = tile.unblocked;  // kept in a register; stored for raster_blocked and at the end
  for (std::uint32_t c = 0; c < chunk_count; ++c) {
    // Per-lane pass and test counts of the lane paths, summed every kFlushPieces
    // pieces: a piece adds at most rows x groups <= 1024 x 256 = 2^18 to a
    // lane, so 4096 pieces stay below 2^32.
    typename Lanes<L>::U lane_passes{}, lane_tested{};
    constexpr std::uint32_t kFlushPieces = 4096;
    std::uint32_t since_flush = 0;
    const SetupChunk& ch = chunks[c];
    const TileBins& bin = bins[c];
    const std::uint32_t begin = bin.offsets[ti], end = bin.offsets[ti + 1];
    const TriSetup* tris = ch.tris.data();
    const std::uint32_t* items = bin.items.data();
    if (c + 1 < chunk_count) {
      // A tile's share of a chunk is short (~20 pieces at 1M triangles):
      // start on the next chunk's first records now, or they would all
      // be waited for.
      const TileBins& nb = bins[c + 1];
      const std::uint32_t nbeg = nb.offsets[ti], nend = std::min(nb.offsets[ti + 1], nbeg + kPrefetchAhead);
      const TriSetup* ntris = chunks[c + 1].tris.data();
      for (std::uint32_t k = nbeg; k < nend; ++k) __builtin_prefetch(&ntris[nb.items[k]]);
    }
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
        unblocked = true;
        continue;
      }
      Span s;
      if (!clip_span(t, tile, s)) continue;
      const bool blocked = tile.hierarchical && (s.px1 - s.px0 + 1) * (s.py1 - s.py0 + 1) >= kBlockedMinPixels;
      unblocked |= !blocked;
      if (blocked) {
        tile.unblocked = unblocked;
        if (tile.has_last_blocked && same_coverage_and_depth(t, tile.last_blocked)) continue;  // cannot pass anywhere
        tile.last_blocked = t;
        tile.has_last_blocked = true;
      }
      if (blocked && t.wide)
        raster_blocked<L, Persp, true>(t, tile, id, s, lane_passes, lane_tested);
      else if (blocked)
        raster_blocked<L, Persp, false>(t, tile, id, s, lane_passes, lane_tested);
      else if (t.wide)
        raster_wide_lanes<L, Persp, false>(t, tile, id, s, lane_passes, lane_tested);
      else
        raster_narrow<L, Persp>(t, tile, id, s, lane_passes, lane_tested);
      if (++since_flush == kFlushPieces) {
        fragments += lane_sum<L>(lane_passes);
        tile.tested += lane_sum<L>(lane_tested);
        lane_passes = lane_tested = typename Lanes<L>::U{};
        since_flush = 0;
        if (tile.tested > tile.tested_limit) break;  // over the work budget: the renderer reports it
      }
    }
    fragments += lane_sum<L>(lane_passes);
    tile.tested += lane_sum<L>(lane_tested);
    if (tile.tested > tile.tested_limit) break;
  }
  tile.fragments += fragments;
  tile.unblocked = unblocked;
}

using TileFn = void (*)(const std::vector<SetupChunk>&, const std::vector<TileBins>&, std::uint32_t, int, TileBuffers&);

template <bool Persp>
void raster_tile_baseline(const std::vector<SetupChunk>& c, const std::vector<TileBins>& b, std::uint32_t n, int t, TileBuffers& tile) {
  raster_tile_body<4, Persp>(c, b, n, t, tile);
}
#if SHADELAB_ISA_DISPATCH
template <bool Persp>
[[SHADELAB_TARGET_AVX2]] void raster_tile_avx2(const std::vector<SetupChunk>& c, const std::vector<TileBins>& b, std::uint32_t n, int t,
                                               TileBuffers& tile) {
  raster_tile_body<8, Persp>(c, b, n, t, tile);
}
template <bool Persp>
[[SHADELAB_TARGET_AVX512]] void raster_tile_avx512(const std::vector<SetupChunk>& c, const std::vector<TileBins>& b, std::uint32_t n, int t,
                                                   TileBuffers& tile) {
  raster_tile_body<8, Persp>(c, b, n, t, tile);
}
#endif

template <bool Persp>
TileFn pick() {
  return SHADELAB_PICK_KERNEL(raster_tile_baseline<Persp>, raster_tile_avx2<Persp>, raster_tile_avx512<Persp>);
}

}  // namespace

void rasterize(const TriSetup& t, TileBuffers& tile, std::uint32_t id, bool perspective_correct) {
  tile.unblocked = true;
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

void rasterize_tile(const std::vector<SetupChunk>& chunks, const std::vector<TileBins>& bins, std::uint32_t chunk_count,
                    int tile_index, TileBuffers& tile, bool perspective_correct) {
  (perspective_correct ? pick<true>() : pick<false>())(chunks, bins, chunk_count, tile_index, tile);
}

}  // namespace shadelab
