#include "pipeline/triangle_setup.h"

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cmath>
#include <cstring>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/geometric.hpp>

#include "shadelab/cpu_dispatch.h"
#include "pipeline/clipper.h"

// The lane helpers pass vector values; they are always inlined, so the ABI
// note about vector arguments without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace shadelab {
namespace {

std::int64_t area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  // E_0 at v0: twice the signed area in (1/256 pixel)^2 units; y points down.
  return static_cast<std::int64_t>(c.x - b.x) * (a.y - b.y) - static_cast<std::int64_t>(c.y - b.y) * (a.x - b.x);
}

// Edges that own the pixel centers lying exactly on them (the top-left rule,
// as in Direct3D and OpenGL implementations): with the interior on the
// positive side and y down, a left edge goes up (dy < 0), a top edge is
// horizontal and goes right (dy == 0, dx > 0).
bool is_top_left(std::int32_t dx, std::int32_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

int pixel_lo(std::int32_t v) { return (v - kHalfPixel + kSubpixel - 1) >> kSubpixelBits; }  // first center >= v
int pixel_hi(std::int32_t v) { return (v - kHalfPixel) >> kSubpixelBits; }                  // last center <= v

// Appends a piece: its record and its reference, at the same index. Plain
// stores: push_back. Streaming stores: out.tris and out.refs are buffers
// whose first `used` entries are this chunk's (they grow without a
// zero-fill, see the types' constructors, and get their final size at the
// end of the chunk).
#if defined(__SSE2__)
inline constexpr bool kCanStream = true;
#else
inline constexpr bool kCanStream = false;  // no streaming stores: stream is always false
#endif
[[gnu::always_inline]] inline void append_piece(SetupChunk& out, std::size_t& used, const TriSetup& t, const PieceRef& r,
                                                bool stream) {
#if defined(__SSE2__)
  if (stream) {
    if (used == out.tris.size()) {
      const std::size_t n = std::max<std::size_t>(kChunkTriangles, 2 * out.tris.size());
      out.tris.resize(n);
      out.refs.resize(n);
    }
    const __m128i* src = reinterpret_cast<const __m128i*>(&t);
    __m128i* d = reinterpret_cast<__m128i*>(out.tris.data() + used);
    _mm_stream_si128(d, _mm_load_si128(src));
    _mm_stream_si128(d + 1, _mm_load_si128(src + 1));
    _mm_stream_si128(d + 2, _mm_load_si128(src + 2));
    _mm_stream_si128(d + 3, _mm_load_si128(src + 3));
    int* dr = reinterpret_cast<int*>(out.refs.data() + used);
    _mm_stream_si32(dr, static_cast<int>(r.v[0]));
    _mm_stream_si32(dr + 1, static_cast<int>(r.v[1]));
    _mm_stream_si32(dr + 2, static_cast<int>(r.v[2]));
    _mm_stream_si32(dr + 3, static_cast<int>(r.tri));
    _mm_stream_si32(dr + 4, static_cast<int>(r.remap));
    ++used;
    return;
  }
#endif
  out.tris.push_back(t);
  out.refs.push_back(r);
}

// Two-sided lighting, automatic: do the triangle's vertex normals point
// against its winding (their sum against the face's cross product)? In
// object space; a mirroring model matrix flips both the winding and the
// answer.
bool normals_oppose_winding(const SetupInput& in, const glm::uvec3& v) {
  if (in.two_sided != TwoSided::automatic) return false;
  const Mesh& m = *in.mesh;
  const glm::vec3 g = glm::cross(m.positions[v.y] - m.positions[v.x], m.positions[v.z] - m.positions[v.x]);
  const bool oppose = glm::dot(m.normals[v.x] + m.normals[v.y] + m.normals[v.z], g) < 0.0f;
  return oppose != in.mirrored;
}

struct Emitter {
  const SetupInput& in;
  SetupChunk& out;
  std::size_t& used;  // streaming: pieces in out.tris and out.refs
  bool stream;        // see append_piece
  bool flip = false;  // two-sided, automatic: the current triangle's normals oppose its winding

  // Sets up one triangle (or clipped piece); returns false if it covers no
  // pixel center or is culled. The cheap rejections come first: most
  // triangles of a dense mesh fall between pixel centers.
  bool emit(ScreenVertex s[3], std::uint32_t verts[3], std::uint32_t tri, const glm::vec3* remap_rows) {
    const std::int32_t xmin = std::min(std::min(s[0].x, s[1].x), s[2].x);
    const std::int32_t xmax = std::max(std::max(s[0].x, s[1].x), s[2].x);
    const std::int32_t ymin = std::min(std::min(s[0].y, s[1].y), s[2].y);
    const std::int32_t ymax = std::max(std::max(s[0].y, s[1].y), s[2].y);
    const int x0 = std::max(pixel_lo(xmin), 0), x1 = std::min(pixel_hi(xmax), in.viewport.width - 1);
    const int y0 = std::max(pixel_lo(ymin), 0), y1 = std::min(pixel_hi(ymax), in.viewport.height - 1);
    if (x0 > x1 || y0 > y1) return false;  // between pixel centers, or off screen
    std::int64_t area = area2(s[0], s[1], s[2]);
    if (area == 0) return false;
    // In window space (y down), a triangle that is counter-clockwise in NDC
    // (OpenGL's default front face) has a negative area here.
    if (in.cull_back_faces && area > 0) return false;
    const bool back_facing = area > 0;
    glm::vec3 rows[3];
    if (remap_rows) std::copy(remap_rows, remap_rows + 3, rows);
    if (area < 0) {  // reorder so that the interior is on the positive side of every edge
      std::swap(s[1], s[2]);
      if (!remap_rows) std::swap(verts[1], verts[2]);  // a clipped piece keeps the input's vertices; its rows move
      std::swap(rows[1], rows[2]);
      area = -area;
    }

    std::uint8_t top_left = 0;
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      if (is_top_left(s[k2].x - s[k1].x, s[k2].y - s[k1].y)) top_left |= static_cast<std::uint8_t>(1u << k);
    }
    // Edge values at the center of pixel (x0, y0), fill-rule bias included
    // (pixels exactly on an edge belong to it only if it is top-left:
    // E >= 0 there, E > 0, i.e. E - 1 >= 0 on integers, elsewhere).
    const std::int64_t px = std::int64_t{x0} * kSubpixel + kHalfPixel, py = std::int64_t{y0} * kSubpixel + kHalfPixel;
    std::int64_t e64[3];
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      e64[k] = static_cast<std::int64_t>(s[k2].x - s[k1].x) * (py - s[k1].y) -
               static_cast<std::int64_t>(s[k2].y - s[k1].y) * (px - s[k1].x) + (((top_left >> k) & 1u) ? 0 : -1);
    }
    // 32-bit rasterization is exact when every edge value met while stepping
    // over the box fits: the box widened by kRasterLanes pixels to the right
    // (whole lane groups) and one row down (the row step past its end).
    // |E_k| <= |dx| |P.y - Y| + |dy| |P.x - X| <= ext (2 ext + (kRasterLanes + 1) 256)
    // for a triangle of extent `ext`, which fits for ext <= 30000 (117 pixels);
    // larger ones test the corners (E is linear, so corners bound it).
    const std::int32_t ext = std::max(xmax - xmin, ymax - ymin);
    std::uint8_t wide = 0;
    if (ext > 30000) {
      const std::int64_t cx[2] = {px, std::int64_t{x1 + kRasterLanes} * kSubpixel + kHalfPixel};
      const std::int64_t cy[2] = {py, std::int64_t{y1 + 1} * kSubpixel + kHalfPixel};
      for (int k = 0; k < 3 && !wide; ++k) {
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        for (int i = 0; i < 4; ++i) {
          const std::int64_t e = static_cast<std::int64_t>(s[k2].x - s[k1].x) * (cy[i >> 1] - s[k1].y) -
                                 static_cast<std::int64_t>(s[k2].y - s[k1].y) * (cx[i & 1] - s[k1].x);
          if (e > INT32_MAX - 2 || e < INT32_MIN + 2) wide = 1;
        }
      }
    }
    // Tiny pieces (a box of at most 2x2 pixel centers, as in dense meshes):
    // decide their coverage now with the rasterizer's exact rule; a piece
    // covering no center is dropped (it would produce no fragment), the
    // others keep the mask and skip the general raster loop.
    std::uint8_t micro = 0;
    if (!wide && x1 - x0 <= 1 && y1 - y0 <= 1) {
      std::uint32_t e[3], sx[3], sy[3];
      for (int k = 0; k < 3; ++k) {
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        e[k] = static_cast<std::uint32_t>(e64[k]);
        sx[k] = static_cast<std::uint32_t>(s[k1].y - s[k2].y) * static_cast<std::uint32_t>(kSubpixel);
        sy[k] = static_cast<std::uint32_t>(s[k2].x - s[k1].x) * static_cast<std::uint32_t>(kSubpixel);
      }
      const auto in = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        return static_cast<std::int32_t>(a | b | c) >= 0;
      };
      const bool c00 = in(e[0], e[1], e[2]);
      const bool c10 = x1 > x0 && in(e[0] + sx[0], e[1] + sx[1], e[2] + sx[2]);
      const bool c01 = y1 > y0 && in(e[0] + sy[0], e[1] + sy[1], e[2] + sy[2]);
      const bool c11 = x1 > x0 && y1 > y0 &&
                       in(e[0] + sx[0] + sy[0], e[1] + sx[1] + sy[1], e[2] + sx[2] + sy[2]);
      micro = static_cast<std::uint8_t>((c00 ? 1 : 0) | (c10 ? 2 : 0) | (c01 ? 4 : 0) | (c11 ? 8 : 0));
      if (micro == 0) return false;
    }

    TriSetup t;  // filled completely below, then appended once
    PieceRef r;
    for (int k = 0; k < 3; ++k) {
      t.X[k] = s[k].x;
      t.Y[k] = s[k].y;
      t.q[k] = s[k].q;
      r.v[k] = verts[k];
    }
    t.x0 = static_cast<std::uint16_t>(x0), t.x1 = static_cast<std::uint16_t>(x1);
    t.y0 = static_cast<std::uint16_t>(y0), t.y1 = static_cast<std::uint16_t>(y1);
    t.top_left = top_left;
    t.wide = wide;
    t.micro = micro;
    // Window depth is affine in screen space: z = z0 + (E_1 (z1-z0) + E_2 (z2-z0)) / area.
    const double inv_area = 1.0 / static_cast<double>(area);
    t.z0 = s[0].z;
    t.dz1 = static_cast<float>((static_cast<double>(s[1].z) - s[0].z) * inv_area);
    t.dz2 = static_cast<float>((static_cast<double>(s[2].z) - s[0].z) * inv_area);
    r.tri = tri;
    if (remap_rows) {
      r.remap = static_cast<std::uint32_t>(out.remaps.size());
      out.remaps.push_back({{rows[0], rows[1], rows[2]}});
    } else {
      r.remap = kNoRemap;
    }
    if (in.two_sided != TwoSided::off) out.back.push_back(static_cast<std::uint8_t>(back_facing != flip));
    append_piece(out, used, t, r, stream);
    return true;
  }
};

// Modes with a face hook (flat): each emitted triangle's centroid and true
// (geometric) face normal, batched by material for the hook.
struct FaceBatcher {
  const SetupInput& in;
  ShadeBatch batch;  // filled up to n (not zeroed: 9 KB a chunk for nothing)
  std::uint32_t tris[kShadeBatch];
  std::uint32_t material = 0;
  int n = 0;

  explicit FaceBatcher(const SetupInput& input) : in(input) {}

  void add(std::uint32_t tri, const glm::uvec3& idx, std::uint32_t mat, bool back) {
    if (n == kShadeBatch || (n > 0 && mat != material)) flush();
    material = mat;
    const std::size_t stride = static_cast<std::size_t>(in.vb->stride), p = static_cast<std::size_t>(in.mode->varyings.position);
    const float* va = &in.vb->varyings[idx.x * stride + p];
    const float* vb = &in.vb->varyings[idx.y * stride + p];
    const float* vc = &in.vb->varyings[idx.z * stride + p];
    const glm::vec3 a(va[0], va[1], va[2]), b(vb[0], vb[1], vb[2]), c(vc[0], vc[1], vc[2]);
    const glm::vec3 centroid = (a + b + c) / 3.0f;
    glm::vec3 normal = safe_normalize(glm::cross(b - a, c - a));  // CCW winding faces outward
    if (back) normal = -normal;  // two-sided: lit from the side it is seen from
    batch.px[n] = centroid.x, batch.py[n] = centroid.y, batch.pz[n] = centroid.z;
    batch.nx[n] = normal.x, batch.ny[n] = normal.y, batch.nz[n] = normal.z;
    tris[n++] = tri;
  }
  void flush() {
    if (n == 0) return;
    in.mode->face(in, batch, tris, material, n);
    n = 0;
  }
};

// The front end of setup for L triangles at a time, in vector lanes: the
// tests that reject most triangles of a dense mesh (box between pixel
// centers, zero area, culling), orientation, the top-left rule, the edge
// values and the coverage of tiny pieces. Exact in 32-bit integers for
// triangles of extent <= 30000 (117 pixels; see Emitter::emit for the
// bound); larger ones, and clipped ones, take the scalar Emitter::emit, so
// every triangle gets the same TriSetup bits as there (tests/
// test_setup_lanes.cpp checks both against an independent 64-bit setup).
template <int L>
struct SetupLanes;
template <>
struct SetupLanes<4> {
  typedef std::int32_t I __attribute__((vector_size(16)));
  typedef std::uint32_t U __attribute__((vector_size(16)));
  typedef float F __attribute__((vector_size(16)));
  typedef double D __attribute__((vector_size(32)));
};
template <>
struct SetupLanes<8> {
  typedef std::int32_t I __attribute__((vector_size(32)));
  typedef std::uint32_t U __attribute__((vector_size(32)));
  typedef float F __attribute__((vector_size(32)));
  typedef double D __attribute__((vector_size(64)));
};

// What the scalar loop after the lanes does with a lane: write its record
// from the lanes, set it up in Emitter::emit (too big for 32-bit lanes), or
// clip it. Lanes without an action (0) are dropped or emit nothing.
inline constexpr std::int32_t kActionFast = 1, kActionScalar = 2, kActionClip = 3;

template <int L>
struct FrontEnd {
  using I = typename SetupLanes<L>::I;
  using U = typename SetupLanes<L>::U;
  using F = typename SetupLanes<L>::F;
  using D = typename SetupLanes<L>::D;

  // in: the three window vertices of each lane as the vertex stage stores
  // them (x, y, z, q; 24.8 fixed point, then floats), copied whole
  alignas(64) ScreenVertex sa[L], sb[L], sc[L];
  // in: the vertices' outcodes, with kInvalid in oa for an index out of
  // range (its vertices are then vertex 0) or a lane past the end (zeros)
  alignas(64) std::int32_t oa[L], ob[L], oc[L];
  // out, per lane: what to do with it (kAction*), and for kActionFast its
  // record, vertices 1 and 2 already swapped for a positive area (the
  // records of the other lanes hold garbage)
  alignas(64) std::int32_t action[L], swap[L];
  alignas(64) TriSetup rec[L];

  template <class V, class T>
  [[gnu::always_inline]] static V load(const T* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  template <class V, class T>
  [[gnu::always_inline]] static void store(T* p, const V& v) {
    std::memcpy(p, &v, sizeof v);
  }
  [[gnu::always_inline]] static I vmin(I a, I b) { return a < b ? a : b; }
  [[gnu::always_inline]] static I vmax(I a, I b) { return a < b ? b : a; }

  // The components of L ScreenVertex records (4L words in four vectors),
  // transposed as 4 x 4 blocks within each 128-bit lane (the unpack
  // instructions): unpack 32-bit words of rows (v0, v1) and (v2, v3), then
  // 64-bit pairs of those. That leaves record k + (L/4) i at position
  // 4k + i; a last permutation (none for L = 4) puts record j at j.
  template <int Hi, std::size_t... E>
  [[gnu::always_inline]] static I unpack32(I a, I b, std::index_sequence<E...>) {
    return __builtin_shufflevector(a, b, int((E & 1) ? L : 0) + int(E & ~3u) + int((E & 3) >> 1) + 2 * Hi...);
  }
  template <int Hi, std::size_t... E>
  [[gnu::always_inline]] static I unpack64(I a, I b, std::index_sequence<E...>) {
    return __builtin_shufflevector(a, b, int((E & 2) ? L : 0) + int(E & ~3u) + int(E & 1) + 2 * Hi...);
  }
  template <std::size_t... J>
  [[gnu::always_inline]] static I in_order(I a, std::index_sequence<J...>) {
    if constexpr (L == 4) {
      return a;
    } else {
      return __builtin_shufflevector(a, a, int(4 * (J % (L / 4)) + J / (L / 4))...);
    }
  }
  // Rows v0..v3 become o0..o3 with o_m[4k + i] = v_i[4k + m]: each 4 x 4
  // block of 32-bit words within a 128-bit lane transposed.
  [[gnu::always_inline]] static void transpose4(I& v0, I& v1, I& v2, I& v3) {
    const auto e = std::make_index_sequence<L>{};
    const I lo01 = unpack32<0>(v0, v1, e), hi01 = unpack32<1>(v0, v1, e);
    const I lo23 = unpack32<0>(v2, v3, e), hi23 = unpack32<1>(v2, v3, e);
    v0 = unpack64<0>(lo01, lo23, e), v1 = unpack64<1>(lo01, lo23, e);
    v2 = unpack64<0>(hi01, hi23, e), v3 = unpack64<1>(hi01, hi23, e);
  }
  [[gnu::always_inline]] static void components(const ScreenVertex* s, I& x, I& y, I& z, I& q) {
    static_assert(sizeof(ScreenVertex) == 16 && offsetof(ScreenVertex, q) == 12);
    const auto e = std::make_index_sequence<L>{};
    I v0 = load<I>(s), v1 = load<I>(s + L / 4), v2 = load<I>(s + L / 2), v3 = load<I>(s + 3 * L / 4);
    transpose4(v0, v1, v2, v3);
    x = in_order(v0, e), y = in_order(v1, e), z = in_order(v2, e), q = in_order(v3, e);
  }
  [[gnu::always_inline]] static I lane_bits() {
    I b;
    for (int j = 0; j < L; ++j) b[j] = 1 << j;
    return b;
  }
  // Transposition by exchanging off-diagonal blocks of B lanes between rows
  // i and i + B (i & B == 0): lo keeps row i's lanes j & B == 0 and takes
  // row i+B's lanes j - B for the others; hi the complement.
  template <int B, std::size_t... J>
  [[gnu::always_inline]] static I pick_lo(I a, I b, std::index_sequence<J...>) {
    return __builtin_shufflevector(a, b, ((J & B) == 0 ? int(J) : int(L + J - B))...);
  }
  template <int B, std::size_t... J>
  [[gnu::always_inline]] static I pick_hi(I a, I b, std::index_sequence<J...>) {
    return __builtin_shufflevector(a, b, ((J & B) == 0 ? int(J + B) : int(L + J))...);
  }
  template <int B>
  [[gnu::always_inline]] static void transpose(I* r) {
#pragma GCC unroll 16
    for (int i = 0; i < L; ++i) {
      if (i & B) continue;
      const I lo = pick_lo<B>(r[i], r[i + B], std::make_index_sequence<L>{});
      const I hi = pick_hi<B>(r[i], r[i + B], std::make_index_sequence<L>{});
      r[i] = lo, r[i + B] = hi;
    }
    if constexpr (2 * B < L) transpose<2 * B>(r);
  }
  // Word k of lane j's record is w[k][j]: the 16 x L words transposed in
  // 16 / L square blocks, lane j's row of block b stored at word b L of
  // rec[j]. Within a block, transpose4 on each four rows leaves row 4g + m
  // holding, in its 128-bit lane k, words 4g..4g+3 of lane 4k + m; the block
  // exchanges of 128-bit lanes (transpose<4>, for L > 4) then swap g and k.
  [[gnu::always_inline]] void store_records(I (&w)[16]) {
#pragma GCC unroll 4
    for (int b = 0; b < 16 / L; ++b) {
      I* r = w + b * L;
#pragma GCC unroll 4
      for (int g = 0; g < L / 4; ++g) transpose4(r[4 * g], r[4 * g + 1], r[4 * g + 2], r[4 * g + 3]);
      if constexpr (L > 4) transpose<4>(r);
#pragma GCC unroll 16
      for (int j = 0; j < L; ++j) std::memcpy(reinterpret_cast<char*>(&rec[j]) + 4 * b * L, &r[j], sizeof(I));
    }
  }
  [[gnu::always_inline]] static unsigned or_lanes(I v) {
    std::int32_t a[L];
    store(a, v);
    std::int32_t r = 0;
    for (int j = 0; j < L; ++j) r |= a[j];
    return static_cast<unsigned>(r);
  }

  // Returns the lanes that need work in the scalar loop (bit j for lane
  // j), their action[j] saying which (kAction*).
  [[gnu::always_inline]] unsigned run(int width, int height, bool cull) {
    const I bits = lane_bits();
    const I o0 = load<I>(oa), o1 = load<I>(ob), o2 = load<I>(oc);
    const I any = o0 | o1 | o2;
    // Dropped: a NaN or infinite vertex, or all three outside the same frustum plane.
    const I keep = ((any & std::int32_t{kInvalid}) == 0) & ((o0 & o1 & o2 & kFrustumBits) == 0);
    const I clipped = (any & kClipBits) != 0;
    const I live = keep & ~clipped;  // needs no clipping
    // Lanes that are not live (clipped, skipped, past the end) compute on zeros.
    I ax, ay, az, aq, bx, by, bz, bq, cx, cy, cz, cq;
    components(sa, ax, ay, az, aq), components(sb, bx, by, bz, bq), components(sc, cx, cy, cz, cq);
    const I Ax = ax & live, Ay = ay & live, Bx0 = bx & live, By0 = by & live, Cx0 = cx & live, Cy0 = cy & live;
    const I xmin = vmin(vmin(Ax, Bx0), Cx0), xmax = vmax(vmax(Ax, Bx0), Cx0);
    const I ymin = vmin(vmin(Ay, By0), Cy0), ymax = vmax(vmax(Ay, By0), Cy0);
    const I zero = I{};
    // pixel_lo / pixel_hi: first center >= v, last center <= v
    const I X0 = vmax((xmin - kHalfPixel + kSubpixel - 1) >> kSubpixelBits, zero);
    const I X1 = vmin((xmax - kHalfPixel) >> kSubpixelBits, zero + (width - 1));
    const I Y0 = vmax((ymin - kHalfPixel + kSubpixel - 1) >> kSubpixelBits, zero);
    const I Y1 = vmin((ymax - kHalfPixel) >> kSubpixelBits, zero + (height - 1));
    const I ext = vmax(xmax - xmin, ymax - ymin);
    const I fast = ext <= 30000;
    // Coordinates and their differences fit easily (|x| < 2^25 within the
    // guard band); products and their sums are formed in wrapping unsigned
    // lanes: exact where `fast` holds, and free of signed overflow (undefined
    // behaviour, which UBSan reports) for the big triangles where it does not.
    const auto mul = [](I a, I b) { return (U)a * (U)b; };
    const I ar = (I)(mul(Cx0 - Bx0, Ay - By0) - mul(Cy0 - By0, Ax - Bx0));
    const I neg = ar < 0;
    I ok = (X0 <= X1) & (Y0 <= Y1) & (ar != 0);
    if (cull) ok &= (ar <= 0);
    const I Bx = neg ? Cx0 : Bx0, By = neg ? Cy0 : By0, Cx = neg ? Bx0 : Cx0, Cy = neg ? By0 : Cy0;
    // Edge k from vertex k+1 to vertex k+2: (dx_k, dy_k); top or left edges
    // own the centers on them (dy < 0, or dy == 0 and dx > 0).
    const I dx0 = Cx - Bx, dy0 = Cy - By, dx1 = Ax - Cx, dy1 = Ay - Cy, dx2 = Bx - Ax, dy2 = By - Ay;
    const I tl0 = (dy0 < 0) | ((dy0 == 0) & (dx0 > 0));
    const I tl1 = (dy1 < 0) | ((dy1 == 0) & (dx1 > 0));
    const I tl2 = (dy2 < 0) | ((dy2 == 0) & (dx2 > 0));
    const I px = X0 * kSubpixel + kHalfPixel, py = Y0 * kSubpixel + kHalfPixel;
    // E_k at the center of (x0, y0), minus 1 where the edge is not top-left (~tl: 0 or -1)
    const I E0 = (I)(mul(dx0, py - By) - mul(dy0, px - Bx) + (U)~tl0);
    const I E1 = (I)(mul(dx1, py - Cy) - mul(dy1, px - Cx) + (U)~tl1);
    const I E2 = (I)(mul(dx2, py - Ay) - mul(dy2, px - Ax) + (U)~tl2);
    // Boxes of at most 2x2 centers: coverage of each, as the rasterizer decides it.
    const I tiny = ((X1 - X0) <= 1) & ((Y1 - Y0) <= 1);
    const I wide_x = X1 > X0, wide_y = Y1 > Y0;
    const I sx0 = (I)mul(zero - dy0, zero + kSubpixel), sy0 = (I)mul(dx0, zero + kSubpixel);
    const I sx1 = (I)mul(zero - dy1, zero + kSubpixel), sy1 = (I)mul(dx1, zero + kSubpixel);
    const I sx2 = (I)mul(zero - dy2, zero + kSubpixel), sy2 = (I)mul(dx2, zero + kSubpixel);
    const auto add = [](I a, I b) { return (I)((U)a + (U)b); };
    const I c00 = (E0 | E1 | E2) >= 0;
    const I c10 = wide_x & ((add(E0, sx0) | add(E1, sx1) | add(E2, sx2)) >= 0);
    const I c01 = wide_y & ((add(E0, sy0) | add(E1, sy1) | add(E2, sy2)) >= 0);
    const I c11 = wide_x & wide_y & ((add(add(E0, sx0), sy0) | add(add(E1, sx1), sy1) | add(add(E2, sx2), sy2)) >= 0);
    const I m = tiny & ((c00 & 1) | (c10 & 2) | (c01 & 4) | (c11 & 8));
    ok &= ~(tiny & (m == 0));  // a tiny piece covering no center is dropped
    const I emit = live & fast & ok;
    const I act = (emit & kActionFast) | (live & ~fast & kActionScalar) | (keep & clipped & kActionClip);
    store(action, act);
    store(swap, neg);
    // q and the depth plane: window depth is affine in screen space,
    // z = z0 + (E_1 (z1 - z0) + E_2 (z2 - z0)) / area, in double as in
    // Emitter::emit (the same IEEE operations lane by lane, so the same bits).
    const I Az = az & emit, Bz0 = bz & emit, Cz0 = cz & emit;
    const I Bz = neg ? Cz0 : Bz0, Cz = neg ? Bz0 : Cz0;
    const I area = emit ? (neg ? (I)((U)zero - (U)ar) : ar) : zero + 1;  // 1 where not emitted: no division by 0
    const D inv_area = 1.0 / __builtin_convertvector(area, D);
    const D z0 = __builtin_convertvector((F)Az, D);
    const F dz1 = __builtin_convertvector((__builtin_convertvector((F)Bz, D) - z0) * inv_area, F);
    const F dz2 = __builtin_convertvector((__builtin_convertvector((F)Cz, D) - z0) * inv_area, F);
    // The record's sixteen 32-bit words in TriSetup's order (float fields by
    // their bits); words 6, 7 and 14 pack x0 | y0 << 16, x1 | y1 << 16 and
    // top_left | wide << 8 | micro << 16, with wide = 0; word 15 is padding.
    static_assert(offsetof(TriSetup, x0) == 24 && offsetof(TriSetup, y0) == 26 && offsetof(TriSetup, x1) == 28 &&
                  offsetof(TriSetup, y1) == 30 && offsetof(TriSetup, z0) == 32 && offsetof(TriSetup, q) == 44 &&
                  offsetof(TriSetup, top_left) == 56 && offsetof(TriSetup, wide) == 57 &&
                  offsetof(TriSetup, micro) == 58);
    I w[16] = {Ax, Bx, Cx, Ay, By, Cy, X0 | (Y0 << 16), X1 | (Y1 << 16), Az, (I)dz1, (I)dz2, aq,
               neg ? cq : bq, neg ? bq : cq, (tl0 & 1) | (tl1 & 2) | (tl2 & 4) | (m << 16), zero};
    store_records(w);
    return or_lanes((act != 0) & bits);  // bit j where lane j has an action (act is a code, not a mask)
  }
};

// One chunk: clip, set up and bin its triangles, L at a time. Compiled once
// per instruction set (below), like the raster and shading kernels; integer
// math and IEEE operations without contraction give the same bits in each.
template <int L>
[[gnu::always_inline]] inline void setup_chunk_body(const SetupInput& in, std::uint32_t tri_begin, std::uint32_t tri_end,
                                                    SetupChunk& out) {
  const bool stream = kCanStream && in.stream_records;
  std::size_t used = 0;  // streaming: pieces written to out.tris and out.refs (see append_piece)
  if (stream) {
    out.tris.resize(out.tris.capacity());
    out.refs.resize(out.tris.size());
  } else {
    out.tris.clear();
    out.refs.clear();
  }
  out.remaps.clear();
  out.back.clear();
  out.clipped = 0;
  const bool two_sided = in.two_sided != TwoSided::off;
  const bool auto_sided = in.two_sided == TwoSided::automatic;  // (tested here too: v then stays in registers)
  const Mesh& mesh = *in.mesh;
  const VertexBuffers& vb = *in.vb;
  const std::size_t nverts = mesh.positions.size();
  Emitter emitter{in, out, used, stream};
  FaceBatcher faces(in);
  const bool per_face = in.mode->face != nullptr;
  FrontEnd<L> fe;
  const ScreenVertex* screen = vb.screen.data();
  const std::uint8_t* outcode = vb.outcode.data();

  for (std::uint32_t t0 = tri_begin; t0 < tri_end && nverts > 0; t0 += L) {
    const int n = static_cast<int>(std::min<std::uint32_t>(L, tri_end - t0));
    const glm::uvec3* tris = mesh.triangles.data() + t0;
    // The lanes' inputs, without a branch per lane: every lane's three
    // window vertices and outcodes (vertex 0 and kInvalid for an index out
    // of range); the lanes classify them.
    for (int j = 0; j < n; ++j) {
      // By value, and no std::max (it takes references): the indices stay in registers.
      const glm::uvec3& tri = tris[j];
      const std::uint32_t x = tri.x, y = tri.y, z = tri.z;
      const bool valid = (x < nverts) & (y < nverts) & (z < nverts);
      const std::uint32_t ia = valid ? x : 0u, ib = valid ? y : 0u, ic = valid ? z : 0u;
      fe.oa[j] = outcode[ia] | (valid ? 0 : std::int32_t{kInvalid}), fe.ob[j] = outcode[ib], fe.oc[j] = outcode[ic];
      fe.sa[j] = screen[ia], fe.sb[j] = screen[ib], fe.sc[j] = screen[ic];
    }
    for (int j = n; j < L; ++j) {
      fe.oa[j] = std::int32_t{kInvalid}, fe.ob[j] = fe.oc[j] = 0;
      fe.sa[j] = fe.sb[j] = fe.sc[j] = ScreenVertex{};
    }
    const unsigned todo = fe.run(in.viewport.width, in.viewport.height, in.cull_back_faces);
    // In lane order, so that the records keep the input order.
    for (unsigned bits = todo; bits != 0; bits &= bits - 1) {
      const int j = __builtin_ctz(bits);
      const std::uint32_t t = t0 + static_cast<std::uint32_t>(j);
      const glm::uvec3 v = tris[j];
      bool emitted = true;
      emitter.flip = auto_sided && normals_oppose_winding(in, v);  // false unless two-sided automatic
      if (fe.action[j] == kActionFast) {
        const bool swapped = fe.swap[j] != 0;
        append_piece(out, used, fe.rec[j], PieceRef(v.x, swapped ? v.z : v.y, swapped ? v.y : v.z, t, kNoRemap), stream);
        // A piece is back-facing when its vertices did not need swapping.
        if (two_sided) out.back.push_back(static_cast<std::uint8_t>(!swapped != emitter.flip));
      } else if (fe.action[j] == kActionScalar) {
        ScreenVertex s[3] = {screen[v.x], screen[v.y], screen[v.z]};
        std::uint32_t verts[3] = {v.x, v.y, v.z};
        emitted = emitter.emit(s, verts, t, nullptr);
      } else {
        emitted = false;
        ++out.clipped;
        const std::uint8_t planes =
            static_cast<std::uint8_t>((outcode[v.x] | outcode[v.y] | outcode[v.z]) & kClipBits);
        const glm::vec4 cv[3] = {clip_position(mesh, vb, v.x), clip_position(mesh, vb, v.y), clip_position(mesh, vb, v.z)};
        ClipPolygon poly;
        clip_triangle(cv, planes, in.viewport, poly);
        ScreenVertex sp[kMaxClipVertices];
        // Clipping leaves w >= near > 0 in exact arithmetic; a rounding-level
        // w (or a non-finite or far out-of-band vertex) from a degenerate
        // triangle would overflow 1/w or the fixed-point conversion: drop it.
        bool usable = true;
        for (int k = 0; k < poly.count && usable; ++k) {
          const glm::vec4& c = poly.pos[k];
          usable = c.w >= 1e-12f && std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w) &&
                   std::fabs(c.x) <= 2.0f * in.viewport.guard_x * c.w && std::fabs(c.y) <= 2.0f * in.viewport.guard_y * c.w;
        }
        if (!usable) poly.count = 0;
        for (int k = 0; k < poly.count; ++k) sp[k] = to_screen(poly.pos[k], in.viewport);
        for (int k = 1; k + 1 < poly.count; ++k) {  // the clipped polygon is convex: fan from vertex 0
          ScreenVertex s[3] = {sp[0], sp[k], sp[k + 1]};
          const glm::vec3 rows[3] = {poly.bary[0], poly.bary[k], poly.bary[k + 1]};
          std::uint32_t original[3] = {v.x, v.y, v.z};
          emitted |= emitter.emit(s, original, t, rows);
        }
      }
      if (emitted && per_face)
        faces.add(t, v, mesh.vertex_material.empty() ? 0u : mesh.vertex_material[v.x], two_sided && out.back.back());
    }
  }
  faces.flush();
  if (stream) {
    out.tris.resize(used);
    out.refs.resize(used);
#if defined(__SSE2__)
    _mm_sfence();  // streaming stores are weakly ordered: complete them before other threads read the records
#endif
  }
}

using SetupFn = void (*)(const SetupInput&, std::uint32_t, std::uint32_t, SetupChunk&);
void setup_baseline(const SetupInput& in, std::uint32_t b, std::uint32_t e, SetupChunk& out) {
  setup_chunk_body<4>(in, b, e, out);
}
#if SHADELAB_ISA_DISPATCH
[[SHADELAB_TARGET_AVX2]] void setup_avx2(const SetupInput& in, std::uint32_t b, std::uint32_t e, SetupChunk& out) {
  setup_chunk_body<8>(in, b, e, out);
}
// Eight lanes under AVX-512 as under AVX2: sixteen made setup about twice
// as slow on the machine this was measured on, cause unknown
// (docs/performance.md, "Setup's front end in lanes (seventh session)"; the
// 16-lane raster showed the same, "Streaming the pieces on two threads").
// The code is generic in L (a multiple of 4 with a SetupLanes<L>);
// the records' bits do not depend on L.
[[SHADELAB_TARGET_AVX512]] void setup_avx512(const SetupInput& in, std::uint32_t b, std::uint32_t e, SetupChunk& out) {
  setup_chunk_body<8>(in, b, e, out);
}
#endif

SetupFn pick_setup() { return SHADELAB_PICK_KERNEL(setup_baseline, setup_avx2, setup_avx512); }

}  // namespace

void face_light(const SetupInput& in, ShadeBatch& batch, const std::uint32_t* tris, std::uint32_t material, int n) {
  const std::size_t mi = material < in.materials->size() ? material : 0;
  in.shade(*in.env, (*in.materials)[mi], batch, n);
  for (int k = 0; k < n; ++k) in.flat_colors[tris[k]] = glm::vec3(batch.r[k], batch.g[k], batch.b[k]);
}

void face_light_textured(const SetupInput& in, ShadeBatch& batch, const std::uint32_t* tris, std::uint32_t material,
                         int n) {
  const std::size_t mi = material < in.materials->size() ? material : 0;
  if (!in.maps[mi].any()) {
    face_light(in, batch, tris, material, n);
    for (int k = 0; k < n; ++k) in.flat_specular[tris[k]] = glm::vec3(0.0f);
    return;
  }
  ShadeSpecular spec;
  in.shade_split(*in.env, (*in.materials)[mi], batch, spec, n);
  for (int k = 0; k < n; ++k) {
    in.flat_colors[tris[k]] = glm::vec3(batch.r[k], batch.g[k], batch.b[k]);
    in.flat_specular[tris[k]] = glm::vec3(spec.r[k], spec.g[k], spec.b[k]);
  }
}

void setup_chunk(const SetupInput& in, std::uint32_t tri_begin, std::uint32_t tri_end, SetupChunk& out) {
  pick_setup()(in, tri_begin, tri_end, out);
}

}  // namespace shadelab
