#include "pipeline/resolve.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cassert>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if SHADELAB_ISA_DISPATCH
#include <immintrin.h>
#endif
#include <type_traits>

#include "shadelab/texture.h"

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

}  // namespace

// One tile's visible pixels and where their values come from: what a resolve
// hook works on.
struct ResolveTile {
  const ResolveInput& in;
  glm::vec3* out;             // the tile's colors (row r at r * tile.w), copied to the frame after
  const std::uint32_t* tidx;  // visible pixels, index in the tile
  std::size_t count;
  PixelSource src;
  int x0, y0, w;              // the tile's first pixel and width (tile index i is pixel (x0 + i % w, y0 + i / w))

  // The material of tile pixel i's piece: a flat attribute of its provoking vertex.
  std::size_t material(const PieceRef& t) const {
    const auto& vmat = in.mesh->vertex_material;
    const std::uint32_t mat = vmat.empty() ? 0u : vmat[t.v[0]];
    return mat < in.materials->size() ? mat : 0;
  }

  // T at tile pixel i of piece t whose weights (over t.v) are b0, b1, b2:
  // the perspective-correct texture coordinate, its screen-space
  // derivatives from the piece's plane equations, OpenGL's lambda and the
  // sample (1 where the map is null). With w_k = E_k q_k (E_k the edge
  // function opposite vertex k, q_k = 1/w_k; q_k = 1 for affine) and
  // W = sum_k w_k, uv = sum_k w_k uv_k / W, so
  //   d(uv)/dx = sum_k q_k dE_k/dx (uv_k - uv) / W   (and the same in y).
  // uv_k are the piece's vertices' coordinates (mapped through the clip
  // weights for a clipped piece).
  struct Texel {
    glm::vec3 kd{1.0f}, ks{1.0f};
  };
  Texel sample(std::uint32_t i, const PieceRef& t, float b0, float b1, float b2, const MaterialMaps& maps) const {
    const float* var = in.vb->varyings.data();
    const std::size_t stride = static_cast<std::size_t>(in.vb->stride), uo = static_cast<std::size_t>(in.mode->varyings.uv);
    const auto uv_of = [&](std::uint32_t v) { return glm::vec2(var[v * stride + uo], var[v * stride + uo + 1]); };
    const glm::vec2 a = uv_of(t.v[0]), b = uv_of(t.v[1]), c = uv_of(t.v[2]);
    const glm::vec2 uv = b0 * a + b1 * b + b2 * c;
    glm::dvec2 uvk[3] = {a, b, c};
    const std::uint32_t id = src.vis[i];
    const SetupChunk& chunk = (*src.chunks)[piece_chunk(id)];
    if (t.remap != kNoRemap) {
      const ClipRemap& r = chunk.remaps[t.remap];
      for (int k = 0; k < 3; ++k)
        uvk[k] = glm::dvec2(r.bary[k].x * a + r.bary[k].y * b + r.bary[k].z * c);
    }
    const TriSetup& s = chunk.tris[piece_index(id)];
    const std::int64_t px = std::int64_t{x0 + static_cast<int>(i % static_cast<std::uint32_t>(w))} * kSubpixel + kHalfPixel;
    const std::int64_t py = std::int64_t{y0 + static_cast<int>(i / static_cast<std::uint32_t>(w))} * kSubpixel + kHalfPixel;
    double wk[3], W = 0.0;
    glm::dvec2 sum(0.0);
    for (int k = 0; k < 3; ++k) {
      const double q = in.perspective_correct ? static_cast<double>(s.q[k]) : 1.0;
      wk[k] = static_cast<double>(edge_value(s, k, px, py)) * q;
      W += wk[k];
      sum += wk[k] * uvk[k];
    }
    glm::vec2 dx(0.0f), dy(0.0f);
    if (W > 0.0) {
      const glm::dvec2 u = sum / W;
      glm::dvec2 sx(0.0), sy(0.0);
      for (int k = 0; k < 3; ++k) {
        const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
        const double q = in.perspective_correct ? static_cast<double>(s.q[k]) : 1.0;
        const double ex = -static_cast<double>(s.Y[k2] - s.Y[k1]) * kSubpixel;  // dE_k / dx per pixel
        const double ey = static_cast<double>(s.X[k2] - s.X[k1]) * kSubpixel;   // dE_k / dy per pixel
        sx += q * ex * (uvk[k] - u);
        sy += q * ey * (uvk[k] - u);
      }
      dx = glm::vec2(sx / W), dy = glm::vec2(sy / W);
    }
    Texel tx;
    if (maps.kd) tx.kd = glm::vec3(sample_texture(*maps.kd, uv, texture_lod(*maps.kd, dx, dy)));
    if (maps.ks) tx.ks = glm::vec3(sample_texture(*maps.ks, uv, texture_lod(*maps.ks, dx, dy)));
    return tx;
  }

  // clamp(T_kd d + T_ks s) per channel, to tile pixel i.
  void combine(std::uint32_t i, const Texel& tx, glm::vec3 d, glm::vec3 s) const {
    using detail::clamp01;
    out[i] = glm::vec3(clamp01(tx.kd.x * d.x + tx.ks.x * s.x), clamp01(tx.kd.y * d.y + tx.ks.y * s.y),
                       clamp01(tx.kd.z * d.z + tx.ks.z * s.z));
  }

  void mask() const {
    for (std::size_t j = 0; j < count; ++j) out[tidx[j]] = glm::vec3(1.0f);
  }

  void flat() const {
    for (std::size_t j = 0; j < count; ++j) out[tidx[j]] = in.flat_colors[src.piece(tidx[j]).tri];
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

  // Textured flat: the triangle's two parts, T per pixel.
  void flat_textured() const {
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = tidx[j];
      const PieceRef& t = src.piece(i);
      const MaterialMaps& maps = in.maps[material(t)];
      if (!maps.any()) {  // its untextured color (flat_colors), as in flat()
        out[i] = in.flat_colors[t.tri];
        continue;
      }
      float b0, b1, b2;
      src.weights(t, i, b0, b1, b2);
      combine(i, sample(i, t, b0, b1, b2, maps), in.flat_colors[t.tri], in.flat_specular[t.tri]);
    }
  }

  // Textured Gouraud: the per-vertex clamped parts interpolated apart, T per
  // pixel; two-sided: the piece's side's parts.
  void gouraud_textured() const {
    const std::size_t stride = static_cast<std::size_t>(in.vb->stride);
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = tidx[j];
      const PieceRef& t = src.piece(i);
      float b0, b1, b2;
      src.weights(t, i, b0, b1, b2);
      const float* var = src.var + (in.mode->two_sided && src.back(i) ? kGouraudTexturedVaryings : 0);
      const float *a = var + t.v[0] * stride, *b = var + t.v[1] * stride, *c = var + t.v[2] * stride;
      const MaterialMaps& maps = in.maps[material(t)];
      if (!maps.any()) {  // its untextured color, as in gouraud()
        lerp_color(a, b, c, b0, b1, b2, &out[i].x);
        continue;
      }
      const auto lerp3 = [&](int o) {
        return b0 * glm::vec3(a[o], a[o + 1], a[o + 2]) + b1 * glm::vec3(b[o], b[o + 1], b[o + 2]) +
               b2 * glm::vec3(c[o], c[o + 1], c[o + 2]);
      };
      combine(i, sample(i, t, b0, b1, b2, maps), lerp3(0), lerp3(3));
    }
  }

  // Frame::normal at the visible pixels, into nrm (tile indices): the
  // normal the mode used, computed again with the same operations (so the
  // same bits; the color code does not change for it).
  //   flat     the input triangle's face normal (as the face hook)
  //   gouraud  the vertices' world normals (VertexStageInput::world_normals)
  //            interpolated and renormalized
  //   phong    the interpolated normal, renormalized if the frame does, the
  //            face normal where it cancels out (as phong_batches)
  // and flipped where two-sided lighting lit the piece with -n; mask: 0.
  void normals(glm::vec3* __restrict nrm) const {
    const Shading shading = in.mode->shading;
    const std::size_t stride = static_cast<std::size_t>(in.vb->stride);
    const int no = in.mode->varyings.normal;
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t i = tidx[j];
      const PieceRef& t = src.piece(i);
      glm::vec3 n(0.0f);
      if (shading == Shading::flat) {
        n = face_normal(in, t);
      } else if (shading != Shading::mask) {
        float b0, b1, b2;
        src.weights(t, i, b0, b1, b2);
        glm::vec3 a, b, c;
        if (shading == Shading::phong) {
          const auto at = [&](std::uint32_t v) {
            const float* p = src.var + v * stride + static_cast<std::size_t>(no);
            return glm::vec3(p[0], p[1], p[2]);
          };
          a = at(t.v[0]), b = at(t.v[1]), c = at(t.v[2]);
        } else {
          a = in.world_normals[t.v[0]], b = in.world_normals[t.v[1]], c = in.world_normals[t.v[2]];
        }
        n = b0 * a + b1 * b + b2 * c;
        if (shading == Shading::gouraud || in.renormalize) {
          n = safe_normalize(n);
          if (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f) n = face_normal(in, t);
        }
      }
      if (in.two_sided && shading != Shading::mask && src.back(i)) n = -n;
      nrm[i] = n;
    }
  }

  void phong() const { phong_batches<false>(); }
  void phong_textured() const { phong_batches<true>(); }

  // Phong, in batches of one material. Textured: a batch whose material has
  // maps gets the two parts apart (shade_split) and T per pixel; the others
  // are shaded as untextured.
  template <bool Textured>
  void phong_batches() const {
    const InterpFn interp = in.renormalize ? pick_interp<true>() : pick_interp<false>();
    const auto& vmat = in.mesh->vertex_material;
    ShadeBatch sb;
    [[maybe_unused]] std::conditional_t<Textured, ShadeSpecular, char> spec;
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
      bool split = false;
      if constexpr (Textured) {
        split = in.maps[mi].any();
        if (split) {
          in.shade_split(*in.env, (*in.materials)[mi], sb, spec, n);
          for (int j = 0; j < n; ++j) {
            const std::uint32_t i = ti[j];
            const PieceRef& t = src.piece(i);
            float b0, b1, b2;
            src.weights(t, i, b0, b1, b2);
            combine(i, sample(i, t, b0, b1, b2, in.maps[mi]), glm::vec3(sb.r[j], sb.g[j], sb.b[j]),
                    glm::vec3(spec.r[j], spec.g[j], spec.b[j]));
          }
        }
      }
      if (!split) {
        in.shade(*in.env, (*in.materials)[mi], sb, n);
        store_colors(sb, ti, n, out);
      }
      first += static_cast<std::size_t>(n);
    }
  }
};

void resolve_mask(const ResolveTile& tile) { tile.mask(); }
void resolve_flat(const ResolveTile& tile) { tile.flat(); }
void resolve_gouraud(const ResolveTile& tile) { tile.gouraud(); }
void resolve_gouraud_two_sided(const ResolveTile& tile) { tile.gouraud_two_sided(); }
void resolve_phong(const ResolveTile& tile) { tile.phong(); }
void resolve_flat_textured(const ResolveTile& tile) { tile.flat_textured(); }
void resolve_gouraud_textured(const ResolveTile& tile) { tile.gouraud_textured(); }
void resolve_phong_textured(const ResolveTile& tile) { tile.phong_textured(); }

namespace {

// Frame rows are written with streaming (non-temporal) stores where the
// row's alignment allows: no pixel is read again in this frame, and plain
// stores would first fetch every line they overwrite (the frame is ~34 MB at
// 1080p, far beyond the caches), and writing the frame is the floor of the
// frame time (docs/performance.md); shaded colors go to a tile buffer first
// (in cache) and reach the frame the same way.
//
// Pixels [0, n) of the frame row starting at frame index f0: depth from
// `tdep` (clamped at 0; 1 where null), coverage from `vis` (0 where null),
// colors from `tcol` where `vis` is non-zero and the background elsewhere
// (tcol holds stale values at the pixels no piece covers; `vis` must be
// given with `tcol`; both null: the background everywhere).
void write_row(Frame& frame, std::size_t f0, std::size_t n, const float* __restrict tdep,
               const std::uint32_t* __restrict vis, const glm::vec3* __restrict tcol, const float bg[3]) {
  float* __restrict dep = frame.depth.data() + f0;
  std::uint8_t* __restrict cov = frame.coverage.data() + f0;
  float* __restrict col = &frame.color[f0].x;  // glm::vec3 is three packed floats
  assert(!tcol || vis);
  const float* src = tcol ? &tcol[0].x : nullptr;
  // Depth passes only below the cleared 1; the plane can round a hair below
  // 0 near a vertex at the near plane (-6e-8 seen): keep [0, 1].
  const auto pixel = [&](std::size_t i) {
    dep[i] = tdep ? std::max(tdep[i], 0.0f) : 1.0f;
    if (src && vis[i] != 0)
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
      if (src) {
        // The four pixels' "covered" masks, spread over their colors' lanes
        // (r g b of pixel 0, then 1, ...): background where not covered.
        const __m128 m = _mm_castsi128_ps(
            _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(vis + i)), _mm_setzero_si128()));
        const __m128 m0 = _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 0, 0)), m1 = _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 2, 1, 1)),
                     m2 = _mm_shuffle_ps(m, m, _MM_SHUFFLE(3, 3, 3, 2));
        const auto pick = [](__m128 empty, __m128 a, __m128 b) { return _mm_or_ps(_mm_andnot_ps(empty, a), _mm_and_ps(empty, b)); };
        _mm_stream_ps(col + 3 * i, pick(m0, _mm_loadu_ps(src + 3 * i), c0));
        _mm_stream_ps(col + 3 * i + 4, pick(m1, _mm_loadu_ps(src + 3 * i + 4), c1));
        _mm_stream_ps(col + 3 * i + 8, pick(m2, _mm_loadu_ps(src + 3 * i + 8), c2));
      } else {
        _mm_stream_ps(col + 3 * i, c0);
        _mm_stream_ps(col + 3 * i + 4, c1);
        _mm_stream_ps(col + 3 * i + 8, c2);
      }
    }
  }
#endif
  for (; i < n; ++i) pixel(i);
  if (vis)
    for (std::size_t k = 0; k < n; ++k) cov[k] = vis[k] != 0 ? 1 : 0;
  else
    std::memset(cov, 0, n);
}

// The per-pixel outputs asked for (ResolveInput::primitive, normal) of
// pixels [0, n) of the frame row starting at f0: from `vis` (the piece ids)
// and `tnrm` (the tile's normals), or background where `vis` is null.
void write_outputs_row(const ResolveInput& in, Frame& frame, std::size_t f0, std::size_t n,
                       const std::uint32_t* __restrict vis, const glm::vec3* __restrict tnrm) {
  if (in.primitive) {
    std::uint32_t* __restrict prim = frame.primitive.data() + f0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t id = vis ? vis[k] : 0u;
      prim[k] = id != 0 ? in.chunk_refs[piece_chunk(id)][piece_index(id)].tri : kNoPrimitive;
    }
  }
  if (in.normal) {
    glm::vec3* __restrict nrm = frame.normal.data() + f0;
    for (std::size_t k = 0; k < n; ++k) nrm[k] = vis && vis[k] != 0 ? tnrm[k] : glm::vec3(0.0f);
  }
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
  if (in.primitive || in.normal)
    for (int ty = 0; ty < h; ++ty)
      write_outputs_row(in, frame, frame.index(x0, y0 + ty), static_cast<std::size_t>(w), nullptr, nullptr);
  finish_rows();
}

std::uint64_t resolve_tile(const ResolveInput& in, TileBuffers& tile, Frame& frame, ResolveScratch& scratch) {
  // Pass 1: list the visible pixels (the others get the background in pass 3).
  const std::size_t n = static_cast<std::size_t>(tile.w) * static_cast<std::size_t>(tile.h);
  if (scratch.tile_index.size() < n) {
    scratch.tile_index.resize(n);
    scratch.color.resize(n);
  }
  const bool interpolates = in.mode->interpolates;
  const BaryRowFn bary_row = pick_bary_row();
  std::uint32_t* tidx = scratch.tile_index.data();
  glm::vec3* tcol = scratch.color.data();
  std::size_t count = 0;
  const float bg[3] = {in.background.x, in.background.y, in.background.z};
  const std::size_t w = static_cast<std::size_t>(tile.w);
  for (int ty = 0; ty < tile.h; ++ty) {
    const std::size_t row = static_cast<std::size_t>(ty) * w;
    const std::uint32_t* __restrict vis = tile.vis.data() + row;
    std::uint32_t any = 0;
    for (std::size_t tx = 0; tx < w; ++tx) any |= vis[tx];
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
  const ResolveTile rt{in, tcol, tidx, count, src, tile.x0, tile.y0, tile.w};
  in.mode->resolve(rt);
  glm::vec3* tnrm = nullptr;
  if (in.normal) {  // the per-pixel normal output, a pass of its own
    if (scratch.normal.size() < n) scratch.normal.resize(n);
    tnrm = scratch.normal.data();
    rt.normals(tnrm);
  }
  // Pass 3: depth, coverage and colors to the frame, row by row.
  for (int ty = 0; ty < tile.h; ++ty) {
    const std::size_t row = static_cast<std::size_t>(ty) * w;
    write_row(frame, frame.index(tile.x0, tile.y0 + ty), w, tile.depth.data() + row, tile.vis.data() + row, tcol + row, bg);
  }
  if (in.primitive || in.normal)
    for (int ty = 0; ty < tile.h; ++ty) {
      const std::size_t row = static_cast<std::size_t>(ty) * w;
      write_outputs_row(in, frame, frame.index(tile.x0, tile.y0 + ty), w, tile.vis.data() + row, tnrm ? tnrm + row : nullptr);
    }
  finish_rows();
  return count;
}

}  // namespace shadelab
