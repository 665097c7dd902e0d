#include "pipeline/resolve.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if SHADELAB_ISA_DISPATCH
#include <immintrin.h>
#endif
#include <type_traits>

namespace shadelab {
namespace {

// Where a visible pixel's values come from: its piece (the id the
// rasterizer kept), the piece's barycentric weights (pass 1) and its
// vertices' varyings.
struct PixelSource {
  const std::uint32_t* vis;           // the tile's piece ids
  const PieceRef* const* chunk_refs;  // chunk_refs[c][i]: piece i of chunk c
  const std::vector<SetupChunk>* chunks;
  const float *B0, *B1, *B2;          // the tile's barycentric weights
  const float* var;                   // varyings (kGouraudVaryings or kPhongVaryings floats a vertex)

  // Two-sided lighting: is tile pixel i's piece lit with -n?
  bool back(std::uint32_t i) const { return (*chunks)[piece_chunk(vis[i])].back[piece_index(vis[i])] != 0; }
  const PieceRef& piece(std::uint32_t i) const {
    const std::uint32_t id = vis[i];
    return chunk_refs[piece_chunk(id)][piece_index(id)];
  }
  // Weights of piece t's vertices (t.v) at tile pixel i; for a clipped
  // piece, its weights mapped back to the input triangle's vertices.
  [[gnu::always_inline]] void weights(const PieceRef& t, std::uint32_t i, float& b0, float& b1, float& b2) const {
    b0 = B0[i], b1 = B1[i], b2 = B2[i];
    if (t.remap != kNoRemap) [[unlikely]] {
      const ClipRemap& r = (*chunks)[piece_chunk(vis[i])].remaps[t.remap];
      const glm::vec3 b = b0 * r.bary[0] + b1 * r.bary[1] + b2 * r.bary[2];
      b0 = b.x, b1 = b.y, b2 = b.z;
    }
  }
};

// Interpolation, b0 a0 + b1 a1 + b2 a2 (glm's order of operations), a whole
// vertex at a time: a vertex's varyings are one aligned vector (see
// VertexBuffers), so a pixel costs three vector loads and five vector
// operations instead of one scalar load per attribute and vertex (18 for
// phong). Same operations per float, so the same bits.
//
// Gouraud (SSE2, baseline x86-64): a pixel's color from the 4-float vertex
// colors a, b, c, clamped and stored to o[0..2]. The vertex colors are in
// [0,1], but the float weights can sum to 1 + 1 ulp: the clamp keeps the
// frame's [0,1] contract. min(1, max(0, c)) in this operand order is
// glm::clamp's std::min(std::max(c, 0), 1), NaN included.
[[gnu::always_inline]] inline void lerp_color(const float* a, const float* b, const float* c, float w0, float w1,
                                              float w2, float* o) {
#if defined(__SSE2__)
  const __m128 v = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(w0), _mm_load_ps(a)), _mm_mul_ps(_mm_set1_ps(w1), _mm_load_ps(b))),
                              _mm_mul_ps(_mm_set1_ps(w2), _mm_load_ps(c)));
  const __m128 rgb = _mm_min_ps(_mm_set1_ps(1.0f), _mm_max_ps(_mm_setzero_ps(), v));
  _mm_storel_pi(reinterpret_cast<__m64*>(o), rgb);  // r, g
  _mm_store_ss(o + 2, _mm_movehl_ps(rgb, rgb));      // b
#else
  const auto vtx = [](const float* p) { return glm::vec3(p[0], p[1], p[2]); };
  const glm::vec3 rgb = glm::clamp(w0 * vtx(a) + w1 * vtx(b) + w2 * vtx(c), glm::vec3(0.0f), glm::vec3(1.0f));
  o[0] = rgb.x, o[1] = rgb.y, o[2] = rgb.z;
#endif
}

// Phong: the batch's colors to the tile's colors at tile indices ti, four
// pixels at a time turned from r, g, b arrays into one (r, g, b) vector each.
inline void store_colors(const ShadeBatch& sb, const std::uint32_t* __restrict ti, int n, glm::vec3* __restrict out) {
  int j = 0;
#if defined(__SSE2__)
  for (; j + 4 <= n; j += 4) {
    const __m128 r = _mm_load_ps(sb.r + j), g = _mm_load_ps(sb.g + j), b = _mm_load_ps(sb.b + j);
    const __m128 rg_lo = _mm_unpacklo_ps(r, g), rg_hi = _mm_unpackhi_ps(r, g);  // r0 g0 r1 g1, r2 g2 r3 g3
    const __m128 b_lo = _mm_unpacklo_ps(b, b), b_hi = _mm_unpackhi_ps(b, b);    // b0 b0 b1 b1, b2 b2 b3 b3
    const __m128 px[4] = {_mm_movelh_ps(rg_lo, b_lo), _mm_movehl_ps(b_lo, rg_lo), _mm_movelh_ps(rg_hi, b_hi),
                          _mm_movehl_ps(b_hi, rg_hi)};  // pixel k: r g b b
    for (int k = 0; k < 4; ++k) {
      float* o = &out[ti[j + k]].x;
      _mm_storel_pi(reinterpret_cast<__m64*>(o), px[k]);  // r, g
      _mm_store_ss(o + 2, _mm_movehl_ps(px[k], px[k]));  // b
    }
  }
#endif
  for (; j < n; ++j) out[ti[j]] = glm::vec3(sb.r[j], sb.g[j], sb.b[j]);
}

// The batch's normals made unit length (if Renormalize); returns whether
// one came out zero (the interpolated normal cancelled out).
template <bool Renormalize>
[[gnu::always_inline]] inline bool renormalize(ShadeBatch& sb, int n) {
  int zero = 0;
  if constexpr (Renormalize) {
    for (int j = 0; j < n; ++j) {
      const vec3 nrm = safe_normalize(vec3(sb.nx[j], sb.ny[j], sb.nz[j]));
      sb.nx[j] = nrm.x, sb.ny[j] = nrm.y, sb.nz[j] = nrm.z;
      zero |= (nrm.x == 0.0f) & (nrm.y == 0.0f) & (nrm.z == 0.0f);
    }
  }
  return zero != 0;
}

// Phong: position and normal of n visible pixels (tile indices ti) into the
// batch, each b0 a0 + b1 a1 + b2 a2 (glm's order) over the piece's vertices,
// the normal renormalized if asked. Returns whether a renormalized normal
// came out zero, so the caller looks for those pixels only then.
using InterpFn = bool (*)(const PixelSource&, const std::uint32_t*, int, ShadeBatch&);

// Baseline (SSE2): weights and vertex offsets into arrays first, then one
// loop per attribute, which the compiler vectorizes with emulated gathers.
template <bool Renormalize>
bool interp_baseline(const PixelSource& src, const std::uint32_t* ti, int n, ShadeBatch& sb) {
  alignas(64) float b0[kShadeBatch], b1[kShadeBatch], b2[kShadeBatch];
  alignas(64) std::size_t o0[kShadeBatch], o1[kShadeBatch], o2[kShadeBatch];
  for (int j = 0; j < n; ++j) {
    const PieceRef& t = src.piece(ti[j]);
    src.weights(t, ti[j], b0[j], b1[j], b2[j]);
    o0[j] = t.v[0] * kPhongVaryings, o1[j] = t.v[1] * kPhongVaryings, o2[j] = t.v[2] * kPhongVaryings;
  }
  float* const dst[6] = {sb.px, sb.py, sb.pz, sb.nx, sb.ny, sb.nz};
  for (int c = 0; c < 6; ++c) {
    const float* __restrict vc = src.var + c;
    float* __restrict out = dst[c];
    for (int j = 0; j < n; ++j) out[j] = b0[j] * vc[o0[j]] + b1[j] * vc[o1[j]] + b2[j] * vc[o2[j]];
  }
  return renormalize<Renormalize>(sb, n);
}

#if SHADELAB_ISA_DISPATCH
// AVX (in the AVX2 and AVX-512 variants): a vertex's 8 floats are one
// aligned vector (see VertexBuffers), so a pixel costs three vector loads and
// five vector operations, straight from its piece (no per-attribute gathers,
// no intermediate arrays); an 8x8 transpose per 8 pixels turns
// pixels-by-attributes into the batch's attribute arrays. Same operations
// per float, so the same bits. (Cheaper than gathers per attribute, in
// hardware or emulated: docs/performance.md.)
[[gnu::target("avx"), gnu::always_inline]] inline __m256 lerp_pixel(const PixelSource& src, std::uint32_t i) {
  const PieceRef& t = src.piece(i);
  float b0, b1, b2;
  src.weights(t, i, b0, b1, b2);
  static_assert(kPhongVaryings == 8, "one __m256 a vertex");
  const __m256 a = _mm256_load_ps(src.var + t.v[0] * kPhongVaryings),
               b = _mm256_load_ps(src.var + t.v[1] * kPhongVaryings),
               c = _mm256_load_ps(src.var + t.v[2] * kPhongVaryings);
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(b0), a), _mm256_mul_ps(_mm256_set1_ps(b1), b)),
                       _mm256_mul_ps(_mm256_set1_ps(b2), c));
}
// Pixels k of p (px py pz nx ny nz 0 0 each) to the batch's six attribute
// arrays at [j, j + 8): an 8x8 transpose that keeps six rows.
[[gnu::target("avx"), gnu::always_inline]] inline void store_transposed(const __m256 (&p)[8], ShadeBatch& sb, int j) {
  const __m256 t0 = _mm256_unpacklo_ps(p[0], p[1]), t1 = _mm256_unpackhi_ps(p[0], p[1]);
  const __m256 t2 = _mm256_unpacklo_ps(p[2], p[3]), t3 = _mm256_unpackhi_ps(p[2], p[3]);
  const __m256 t4 = _mm256_unpacklo_ps(p[4], p[5]), t5 = _mm256_unpackhi_ps(p[4], p[5]);
  const __m256 t6 = _mm256_unpacklo_ps(p[6], p[7]), t7 = _mm256_unpackhi_ps(p[6], p[7]);
  // s_a: attribute a (low 128 bits) and a + 4 (high) of 4 pixels
  const __m256 s0 = _mm256_shuffle_ps(t0, t2, 0x44), s1 = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 s2 = _mm256_shuffle_ps(t1, t3, 0x44), s3 = _mm256_shuffle_ps(t1, t3, 0xEE);
  const __m256 s4 = _mm256_shuffle_ps(t4, t6, 0x44), s5 = _mm256_shuffle_ps(t4, t6, 0xEE);
  const __m256 s6 = _mm256_shuffle_ps(t5, t7, 0x44), s7 = _mm256_shuffle_ps(t5, t7, 0xEE);
  _mm256_store_ps(sb.px + j, _mm256_permute2f128_ps(s0, s4, 0x20));
  _mm256_store_ps(sb.py + j, _mm256_permute2f128_ps(s1, s5, 0x20));
  _mm256_store_ps(sb.pz + j, _mm256_permute2f128_ps(s2, s6, 0x20));
  _mm256_store_ps(sb.nx + j, _mm256_permute2f128_ps(s3, s7, 0x20));
  _mm256_store_ps(sb.ny + j, _mm256_permute2f128_ps(s0, s4, 0x31));
  _mm256_store_ps(sb.nz + j, _mm256_permute2f128_ps(s1, s5, 0x31));
}
[[gnu::target("avx"), gnu::always_inline]] inline void interp_phong_vec(const PixelSource& source,
                                                                        const std::uint32_t* ti, int n,
                                                                        ShadeBatch& sb) {
  const PixelSource src = source;  // a local copy: the stores below cannot change it, so it stays in registers
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    __m256 p[8];
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) p[k] = lerp_pixel(src, ti[j + k]);
    store_transposed(p, sb, j);
  }
  if (j < n) {  // the last group's missing pixels are zeros (the batch arrays hold kShadeBatch)
    __m256 p[8];
    for (int k = 0; k < 8; ++k) p[k] = j + k < n ? lerp_pixel(src, ti[j + k]) : _mm256_setzero_ps();
    store_transposed(p, sb, j);
  }
}
static_assert(kShadeBatch % 8 == 0);
template <bool Renormalize>
[[SHADELAB_TARGET_AVX2]] bool interp_avx2(const PixelSource& src, const std::uint32_t* ti, int n, ShadeBatch& sb) {
  interp_phong_vec(src, ti, n, sb);
  return renormalize<Renormalize>(sb, n);
}
template <bool Renormalize>
[[SHADELAB_TARGET_AVX512]] bool interp_avx512(const PixelSource& src, const std::uint32_t* ti, int n, ShadeBatch& sb) {
  interp_phong_vec(src, ti, n, sb);
  return renormalize<Renormalize>(sb, n);
}
#endif

template <bool Renormalize>
InterpFn pick_interp() {
  return SHADELAB_PICK_KERNEL(interp_baseline<Renormalize>, interp_avx2<Renormalize>, interp_avx512<Renormalize>);
}

// Perspective-correct weight of vertex k: (E_k / w_k) / sum_j (E_j / w_j)
// (Heckbert & Moreton 1991); the rasterizer stored the numerators. Computed
// for whole tile rows (n pixels, contiguous: full vectors, no gathers) in
// pass 1; pixels no piece covers get meaningless values that nobody reads.
// In place: the numerators become the weights (the tile buffers are this
// thread's, and nothing reads the numerators afterwards).
[[gnu::always_inline]] inline void bary_row_body(float* __restrict w0, float* __restrict w1, float* __restrict w2,
                                                 std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const float inv = 1.0f / (w0[i] + w1[i] + w2[i]);
    w0[i] = w0[i] * inv, w1[i] = w1[i] * inv, w2[i] = w2[i] * inv;
  }
}
using BaryRowFn = void (*)(float*, float*, float*, std::size_t);
void bary_row_baseline(float* w0, float* w1, float* w2, std::size_t n) { bary_row_body(w0, w1, w2, n); }
#if SHADELAB_ISA_DISPATCH
[[SHADELAB_TARGET_AVX2]] void bary_row_avx2(float* w0, float* w1, float* w2, std::size_t n) {
  bary_row_body(w0, w1, w2, n);
}
[[SHADELAB_TARGET_AVX512]] void bary_row_avx512(float* w0, float* w1, float* w2, std::size_t n) {
  bary_row_body(w0, w1, w2, n);
}
#endif
BaryRowFn pick_bary_row() { return SHADELAB_PICK_KERNEL(bary_row_baseline, bary_row_avx2, bary_row_avx512); }

// The true normal of the input triangle, for pixels whose interpolated
// normal cancels to zero (opposite vertex normals).
glm::vec3 face_normal(const ResolveInput& in, const PieceRef& t) {
  const glm::uvec3 idx = in.mesh->triangles[t.tri];
  const float* v = in.vb->varyings.data();
  const int s = in.vb->stride;
  auto pos = [&](std::uint32_t i) { return glm::vec3(v[i * s], v[i * s + 1], v[i * s + 2]); };
  return safe_normalize(glm::cross(pos(idx.y) - pos(idx.x), pos(idx.z) - pos(idx.x)));
}

struct Resolver {
  const ResolveInput& in;
  glm::vec3* out;             // the tile's colors (row r at r * tile.w), copied to the frame after
  const std::uint32_t* tidx;  // visible pixels, index in the tile
  std::size_t count;
  PixelSource src;

  void flat_or_mask() const {
    for (std::size_t j = 0; j < count; ++j) {
      const glm::vec3 c = in.shading == Shading::mask ? glm::vec3(1.0f) : in.flat_colors[src.piece(tidx[j]).tri];
      out[tidx[j]] = c;
    }
  }

  // Two-sided: each vertex has its front color and then its back color; the
  // piece's facing picks which three are interpolated.
  void gouraud_two_sided() const {
    constexpr std::size_t kStride = kGouraudTwoSidedVaryings;
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = tidx[j];
      const PieceRef& t = src.piece(i);
      float b0, b1, b2;
      src.weights(t, i, b0, b1, b2);
      const float* var = src.var + (src.back(i) ? kGouraudVaryings : 0);
      lerp_color(var + t.v[0] * kStride, var + t.v[1] * kStride, var + t.v[2] * kStride, b0, b1, b2, &out[i].x);
    }
  }

  // One pass per pixel: piece, weights, vertex colors, color (no batch).
  void gouraud() const {
    const PixelSource s = src;  // a local copy: the color stores cannot change it, so it stays in registers
    const std::uint32_t* __restrict ti = tidx;
    glm::vec3* __restrict o = out;
    static_assert(kGouraudVaryings == 4, "one __m128 a vertex");
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = ti[j];
      const PieceRef& t = s.piece(i);
      float b0, b1, b2;
      s.weights(t, i, b0, b1, b2);
      lerp_color(s.var + t.v[0] * kGouraudVaryings, s.var + t.v[1] * kGouraudVaryings, s.var + t.v[2] * kGouraudVaryings,
                 b0, b1, b2, &o[i].x);
    }
  }

  void phong() const {
    const InterpFn interp = in.renormalize ? pick_interp<true>() : pick_interp<false>();
    const auto& vmat = in.mesh->vertex_material;
    ShadeBatch sb;
    std::size_t first = 0;
    while (first < count) {
      int n = static_cast<int>(std::min<std::size_t>(kShadeBatch, count - first));
      const std::uint32_t* ti = tidx + first;
      // Material is a flat attribute of the provoking (first) vertex, as in
      // OpenGL; a batch holds one material.
      std::uint32_t mat = 0;
      if (!vmat.empty() && in.materials->size() > 1) {
        mat = vmat[src.piece(ti[0]).v[0]];
        for (int j = 1; j < n; ++j)
          if (vmat[src.piece(ti[j]).v[0]] != mat) {
            n = j;
            break;
          }
      }
      if (interp(src, ti, n, sb)) {
        for (int j = 0; j < n; ++j)
          if (sb.nx[j] == 0.0f && sb.ny[j] == 0.0f && sb.nz[j] == 0.0f) {
            const glm::vec3 fn = face_normal(in, src.piece(ti[j]));
            sb.nx[j] = fn.x, sb.ny[j] = fn.y, sb.nz[j] = fn.z;
          }
      }
      if (in.two_sided)
        for (int j = 0; j < n; ++j)
          if (src.back(ti[j])) sb.nx[j] = -sb.nx[j], sb.ny[j] = -sb.ny[j], sb.nz[j] = -sb.nz[j];
      const std::size_t mi = mat < in.materials->size() ? mat : 0;
      in.shade(*in.env, (*in.materials)[mi], sb, n);
      store_colors(sb, ti, n, out);
      first += static_cast<std::size_t>(n);
    }
  }
};

// Frame rows are written with streaming (non-temporal) stores where the
// row's alignment allows: no pixel is read again in this frame, and plain
// stores would first fetch every line they overwrite (the frame is ~34 MB at
// 1080p, far beyond the caches), and writing the frame is the floor of the
// frame time (docs/performance.md); shaded colors go to a tile buffer first
// (in cache) and reach the frame the same way.
//
// Pixels [0, n) of the frame row starting at frame index f0: depth from
// `tdep` (clamped at 0; 1 where null), coverage from `vis` (0 where null),
// colors from `tcol` (the background where null).
void write_row(Frame& frame, std::size_t f0, std::size_t n, const float* __restrict tdep,
               const std::uint32_t* __restrict vis, const glm::vec3* __restrict tcol, const float bg[3]) {
  float* __restrict dep = frame.depth.data() + f0;
  std::uint8_t* __restrict cov = frame.coverage.data() + f0;
  float* __restrict col = &frame.color[f0].x;  // glm::vec3 is three packed floats
  const float* src = tcol ? &tcol[0].x : nullptr;
  // Depth passes only below the cleared 1; the plane can round a hair below
  // 0 near a vertex at the near plane (-6e-8 seen): keep [0, 1].
  const auto pixel = [&](std::size_t i) {
    dep[i] = tdep ? std::max(tdep[i], 0.0f) : 1.0f;
    if (src)
      col[3 * i] = src[3 * i], col[3 * i + 1] = src[3 * i + 1], col[3 * i + 2] = src[3 * i + 2];
    else
      col[3 * i] = bg[0], col[3 * i + 1] = bg[1], col[3 * i + 2] = bg[2];
  };
  std::size_t i = 0;
#if defined(__SSE2__)
  // Depth and color are 16-byte aligned where f0 + i is a multiple of 4
  // (vector storage is; checked, in case an allocator is not).
  if (((reinterpret_cast<std::uintptr_t>(frame.depth.data()) | reinterpret_cast<std::uintptr_t>(frame.color.data())) & 15u) == 0) {
    for (; i < n && ((f0 + i) & 3u) != 0; ++i) pixel(i);
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128 c0 = _mm_setr_ps(bg[0], bg[1], bg[2], bg[0]), c1 = _mm_setr_ps(bg[1], bg[2], bg[0], bg[1]),
                 c2 = _mm_setr_ps(bg[2], bg[0], bg[1], bg[2]);
    for (; i + 4 <= n; i += 4) {  // four pixels: 16 bytes of depth, 48 of color
      _mm_stream_ps(dep + i, tdep ? _mm_max_ps(_mm_loadu_ps(tdep + i), zero) : one);
      _mm_stream_ps(col + 3 * i, src ? _mm_loadu_ps(src + 3 * i) : c0);
      _mm_stream_ps(col + 3 * i + 4, src ? _mm_loadu_ps(src + 3 * i + 4) : c1);
      _mm_stream_ps(col + 3 * i + 8, src ? _mm_loadu_ps(src + 3 * i + 8) : c2);
    }
  }
#endif
  for (; i < n; ++i) pixel(i);
  if (vis)
    for (std::size_t k = 0; k < n; ++k) cov[k] = vis[k] != 0 ? 1 : 0;
  else
    std::memset(cov, 0, n);
}

void finish_rows() {
#if defined(__SSE2__)
  _mm_sfence();  // streaming stores are weakly ordered: complete them before the frame is read
#endif
}

}  // namespace

static_assert(sizeof(glm::vec3) == 3 * sizeof(float) && std::is_standard_layout_v<glm::vec3>);

void resolve_empty_tile(const ResolveInput& in, int x0, int y0, int w, int h, Frame& frame) {
  const float bg[3] = {in.background.x, in.background.y, in.background.z};
  for (int ty = 0; ty < h; ++ty)
    write_row(frame, frame.index(x0, y0 + ty), static_cast<std::size_t>(w), nullptr, nullptr, nullptr, bg);
  finish_rows();
}

std::uint64_t resolve_tile(const ResolveInput& in, TileBuffers& tile, Frame& frame, ResolveScratch& scratch) {
  // Pass 1: the background into the tile's colors; list the visible pixels.
  const std::size_t n = static_cast<std::size_t>(tile.w) * static_cast<std::size_t>(tile.h);
  if (scratch.tile_index.size() < n) {
    scratch.tile_index.resize(n);
    scratch.color.resize(n);
  }
  const bool interpolates = in.shading == Shading::gouraud || in.shading == Shading::phong;
  const BaryRowFn bary_row = pick_bary_row();
  std::uint32_t* tidx = scratch.tile_index.data();
  glm::vec3* tcol = scratch.color.data();
  std::size_t count = 0;
  const float bg[3] = {in.background.x, in.background.y, in.background.z};
  const std::size_t w = static_cast<std::size_t>(tile.w);
  for (int ty = 0; ty < tile.h; ++ty) {
    const std::size_t row = static_cast<std::size_t>(ty) * w;
    const std::uint32_t* __restrict vis = tile.vis.data() + row;
    float* __restrict col = &tcol[row].x;
    std::uint32_t any = 0;
    for (std::size_t tx = 0; tx < w; ++tx) {
      any |= vis[tx];
      col[3 * tx] = bg[0];
      col[3 * tx + 1] = bg[1];
      col[3 * tx + 2] = bg[2];
    }
    if (any == 0) continue;
    for (std::size_t tx = 0; tx < w; ++tx) {  // branch-free compaction
      tidx[count] = static_cast<std::uint32_t>(row + tx);
      count += vis[tx] != 0 ? 1 : 0;
    }
    if (interpolates)
      bary_row(tile.w0.data() + row, tile.w1.data() + row, tile.w2.data() + row, w);
  }
  // Pass 2: the visible pixels only, into the tile's colors.
  const PixelSource src{tile.vis.data(), in.chunk_refs, in.chunks, tile.w0.data(), tile.w1.data(),
                        tile.w2.data(), in.vb->varyings.data()};
  const Resolver r{in, tcol, tidx, count, src};
  switch (in.shading) {
    case Shading::mask:
    case Shading::flat: r.flat_or_mask(); break;
    case Shading::gouraud: in.two_sided ? r.gouraud_two_sided() : r.gouraud(); break;
    case Shading::phong: r.phong(); break;
  }
  // Pass 3: depth, coverage and colors to the frame, row by row.
  for (int ty = 0; ty < tile.h; ++ty) {
    const std::size_t row = static_cast<std::size_t>(ty) * w;
    write_row(frame, frame.index(tile.x0, tile.y0 + ty), w, tile.depth.data() + row, tile.vis.data() + row, tcol + row, bg);
  }
  finish_rows();
  return count;
}

}  // namespace shadelab
