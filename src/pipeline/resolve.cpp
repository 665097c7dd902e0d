#include "pipeline/resolve.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <type_traits>

namespace shadelab {
namespace {

// The visible pixels of one batch, structure of arrays: barycentric weights
// of the piece's vertices (for clipped pieces already mapped back to the
// input triangle's vertices) and the offsets of those vertices' varyings.
struct InterpBatch {
  alignas(64) float b0[kShadeBatch], b1[kShadeBatch], b2[kShadeBatch];
  alignas(64) std::int32_t o0[kShadeBatch], o1[kShadeBatch], o2[kShadeBatch];
};

// a = b0 a0 + b1 a1 + b2 a2 for attribute c of every pixel (the same float
// operations, in the same order, as glm's b.x * a0 + b.y * a1 + b.z * a2).
[[gnu::always_inline]] inline void interpolate_attr(const InterpBatch& ib, const float* var, int c, int n,
                                                     float* __restrict out) {
  const float* __restrict vc = var + c;
  for (int j = 0; j < n; ++j) out[j] = ib.b0[j] * vc[ib.o0[j]] + ib.b1[j] * vc[ib.o1[j]] + ib.b2[j] * vc[ib.o2[j]];
}

template <bool Renormalize>
[[gnu::always_inline]] inline void interp_phong_body(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  interpolate_attr(ib, var, 0, n, sb.px);
  interpolate_attr(ib, var, 1, n, sb.py);
  interpolate_attr(ib, var, 2, n, sb.pz);
  interpolate_attr(ib, var, 3, n, sb.nx);
  interpolate_attr(ib, var, 4, n, sb.ny);
  interpolate_attr(ib, var, 5, n, sb.nz);
  if constexpr (Renormalize) {
    for (int j = 0; j < n; ++j) {
      const vec3 nrm = safe_normalize(vec3(sb.nx[j], sb.ny[j], sb.nz[j]));
      sb.nx[j] = nrm.x, sb.ny[j] = nrm.y, sb.nz[j] = nrm.z;
    }
  }
}

[[gnu::always_inline]] inline void interp_color_body(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  interpolate_attr(ib, var, 0, n, sb.r);
  interpolate_attr(ib, var, 1, n, sb.g);
  interpolate_attr(ib, var, 2, n, sb.b);
}

using InterpFn = void (*)(const InterpBatch&, const float*, int, ShadeBatch&);

// Perspective-correct weight of vertex k: (E_k / w_k) / sum_j (E_j / w_j)
// (Heckbert & Moreton 1991); the rasterizer stored the numerators.
[[gnu::always_inline]] inline void bary_body(const TileBuffers& tile, const std::uint32_t* __restrict ti, int n,
                                             InterpBatch& ib) {
  const float* __restrict W0 = tile.w0.data();
  const float* __restrict W1 = tile.w1.data();
  const float* __restrict W2 = tile.w2.data();
  for (int j = 0; j < n; ++j) {
    const float w0 = W0[ti[j]], w1 = W1[ti[j]], w2 = W2[ti[j]];
    const float inv = 1.0f / (w0 + w1 + w2);
    ib.b0[j] = w0 * inv, ib.b1[j] = w1 * inv, ib.b2[j] = w2 * inv;
  }
}
using BaryFn = void (*)(const TileBuffers&, const std::uint32_t*, int, InterpBatch&);
void bary_baseline(const TileBuffers& tile, const std::uint32_t* ti, int n, InterpBatch& ib) { bary_body(tile, ti, n, ib); }
#if SHADELAB_ISA_DISPATCH
[[SHADELAB_TARGET_AVX2]] void bary_avx2(const TileBuffers& tile, const std::uint32_t* ti, int n, InterpBatch& ib) {
  bary_body(tile, ti, n, ib);
}
[[SHADELAB_TARGET_AVX512]] void bary_avx512(const TileBuffers& tile, const std::uint32_t* ti, int n, InterpBatch& ib) {
  bary_body(tile, ti, n, ib);
}
#endif
BaryFn pick_bary() { return SHADELAB_PICK_KERNEL(bary_baseline, bary_avx2, bary_avx512); }

template <int Kind>  // 0 color, 1 phong, 2 phong renormalized
[[gnu::always_inline]] inline void interp_body(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  if constexpr (Kind == 0) interp_color_body(ib, var, n, sb);
  if constexpr (Kind == 1) interp_phong_body<false>(ib, var, n, sb);
  if constexpr (Kind == 2) interp_phong_body<true>(ib, var, n, sb);
}

template <int Kind>
void interp_baseline(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  interp_body<Kind>(ib, var, n, sb);
}
#if SHADELAB_ISA_DISPATCH
// (Hardware gathers were tried here: fewer instructions, but slower on this
// CPU than the compiler's scalar-load emulation, so the plain loops stay.)
template <int Kind>
[[SHADELAB_TARGET_AVX2]] void interp_avx2(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  interp_body<Kind>(ib, var, n, sb);
}
template <int Kind>
[[SHADELAB_TARGET_AVX512]] void interp_avx512(const InterpBatch& ib, const float* var, int n, ShadeBatch& sb) {
  interp_body<Kind>(ib, var, n, sb);
}
#endif

template <int Kind>
InterpFn pick_interp() {
  return SHADELAB_PICK_KERNEL(interp_baseline<Kind>, interp_avx2<Kind>, interp_avx512<Kind>);
}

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
  const TileBuffers& tile;
  glm::vec3* out;             // the tile's colors (row r at r * tile.w), copied to the frame after
  const std::uint32_t* tidx;  // visible pixels, index in the tile
  std::size_t count;
  BaryFn bary_;

  const PieceRef& piece(std::size_t tile_i) const {
    const std::uint32_t id = tile.vis[tile_i];
    return in.chunk_refs[piece_chunk(id)][piece_index(id)];
  }

  // Fills ib for the visible pixels [first, first + n) (n <= kShadeBatch).
  void weights(std::size_t first, int n, InterpBatch& ib, const PieceRef** pieces) const {
    const std::int32_t stride = in.vb->stride;
    const std::uint32_t* __restrict ti = tidx + first;
    bool any_remap = false;
    for (int j = 0; j < n; ++j) {
      const PieceRef& t = piece(ti[j]);
      pieces[j] = &t;
      ib.o0[j] = static_cast<std::int32_t>(t.v[0]) * stride;
      ib.o1[j] = static_cast<std::int32_t>(t.v[1]) * stride;
      ib.o2[j] = static_cast<std::int32_t>(t.v[2]) * stride;
      any_remap |= t.remap != kNoRemap;
    }
    bary_(tile, ti, n, ib);
    if (any_remap) {
      for (int j = 0; j < n; ++j) {
        const PieceRef& t = *pieces[j];
        if (t.remap == kNoRemap) continue;
        // Clipped piece: weights of the input triangle's vertices.
        const ClipRemap& r = (*in.chunks)[piece_chunk(tile.vis[ti[j]])].remaps[t.remap];
        const glm::vec3 b = ib.b0[j] * r.bary[0] + ib.b1[j] * r.bary[1] + ib.b2[j] * r.bary[2];
        ib.b0[j] = b.x, ib.b1[j] = b.y, ib.b2[j] = b.z;
      }
    }
  }

  void flat_or_mask() const {
    for (std::size_t j = 0; j < count; ++j) {
      const glm::vec3 c = in.shading == Shading::mask ? glm::vec3(1.0f) : in.flat_colors[piece(tidx[j]).tri];
      out[tidx[j]] = c;
    }
  }

  void gouraud() const {
    const InterpFn interp = pick_interp<0>();
    const float* var = in.vb->varyings.data();
    InterpBatch ib;
    ShadeBatch sb;
    const PieceRef* pieces[kShadeBatch];
    for (std::size_t first = 0; first < count; first += kShadeBatch) {
      const int n = static_cast<int>(std::min<std::size_t>(kShadeBatch, count - first));
      weights(first, n, ib, pieces);
      interp(ib, var, n, sb);
      // The vertex colors are in [0,1], but the float weights can sum to
      // 1 + 1 ulp: clamp so the frame keeps its [0,1] contract.
      for (int j = 0; j < n; ++j)
        out[tidx[first + static_cast<std::size_t>(j)]] =
            glm::clamp(glm::vec3(sb.r[j], sb.g[j], sb.b[j]), glm::vec3(0.0f), glm::vec3(1.0f));
    }
  }

  void phong() const {
    const InterpFn interp = in.renormalize ? pick_interp<2>() : pick_interp<1>();
    const float* var = in.vb->varyings.data();
    const auto& vmat = in.mesh->vertex_material;
    InterpBatch ib;
    ShadeBatch sb;
    const PieceRef* pieces[kShadeBatch];
    std::size_t first = 0;
    while (first < count) {
      int n = static_cast<int>(std::min<std::size_t>(kShadeBatch, count - first));
      // Material is a flat attribute of the provoking (first) vertex, as in
      // OpenGL; a batch holds one material.
      std::uint32_t mat = 0;
      if (!vmat.empty() && in.materials->size() > 1) {
        mat = vmat[piece(tidx[first]).v[0]];
        for (int j = 1; j < n; ++j)
          if (vmat[piece(tidx[first + static_cast<std::size_t>(j)]).v[0]] != mat) {
            n = j;
            break;
          }
      }
      weights(first, n, ib, pieces);
      interp(ib, var, n, sb);
      if (in.renormalize) {
        for (int j = 0; j < n; ++j)
          if (sb.nx[j] == 0.0f && sb.ny[j] == 0.0f && sb.nz[j] == 0.0f) {
            const glm::vec3 fn = face_normal(in, *pieces[j]);
            sb.nx[j] = fn.x, sb.ny[j] = fn.y, sb.nz[j] = fn.z;
          }
      }
      const std::size_t mi = mat < in.materials->size() ? mat : 0;
      in.shade(*in.env, (*in.materials)[mi], sb, n);
      for (int j = 0; j < n; ++j) out[tidx[first + static_cast<std::size_t>(j)]] = glm::vec3(sb.r[j], sb.g[j], sb.b[j]);
      first += static_cast<std::size_t>(n);
    }
  }
};

// Frame rows are written with streaming (non-temporal) stores where the
// row's alignment allows: no pixel is read again in this frame, and plain
// stores would first fetch every line they overwrite (the frame is ~34 MB at
// 1080p, far beyond the caches). Writing the frame was the floor of the
// frame time: an empty 1080p frame took 3.0 ms with plain stores, ~1.0 ms
// with these (1 thread); shaded colors go to a tile buffer first (in cache)
// and reach the frame the same way.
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

std::uint64_t resolve_tile(const ResolveInput& in, const TileBuffers& tile, Frame& frame, ResolveScratch& scratch) {
  // Pass 1: the background into the tile's colors; list the visible pixels.
  const std::size_t n = static_cast<std::size_t>(tile.w) * static_cast<std::size_t>(tile.h);
  if (scratch.tile_index.size() < n) {
    scratch.tile_index.resize(n);
    scratch.color.resize(n);
  }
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
  }
  // Pass 2: the visible pixels only, into the tile's colors.
  const Resolver r{in, tile, tcol, tidx, count, pick_bary()};
  switch (in.shading) {
    case Shading::mask:
    case Shading::flat: r.flat_or_mask(); break;
    case Shading::gouraud: r.gouraud(); break;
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
