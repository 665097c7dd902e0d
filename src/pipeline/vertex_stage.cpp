#include "pipeline/vertex_stage.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "pipeline/owned_ranges.h"

namespace shadelab {

namespace {

// Gouraud (OpenGL 1.x: per-vertex lighting, clamped per vertex): the
// illumination model on the block's vertices, one call per run of one
// material, colors to the varyings (r, g, b, 0 per vertex; two-sided: then
// the color lit with -n, r, g, b, 0).
// Textured: per vertex the diffuse part clamp(k_a I_a + sum_j I_j k_d f_d)
// and the specular part clamp(sum_j I_j k_s f_s), then u, v; a material
// without maps stores its usual color and a specular part of 0.
template <bool TwoSided, bool Textured>
void light_block(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  const Mesh& mesh = *in.mesh;
  const auto material = [&](int j) {
    return mesh.vertex_material.empty() ? 0u : mesh.vertex_material[first + static_cast<std::size_t>(j)];
  };
  constexpr std::size_t side = Textured ? kGouraudTexturedVaryings : kGouraudVaryings;  // floats of one side
  constexpr std::size_t stride = TwoSided ? 2 * side : side;
  ShadeBatch run;
  ShadeSpecular spec;
  for (int j0 = 0; j0 < n;) {
    const std::uint32_t mat = material(j0);
    int j1 = j0 + 1;
    while (j1 < n && material(j1) == mat) ++j1;
    const std::size_t mi = mat < in.materials->size() ? mat : 0;
    ShadeBatch* b = &w;
    if (j0 != 0 || j1 != n) {  // a part of the block: shade a copy of it
      const int m = j1 - j0;
      std::copy_n(w.px + j0, m, run.px), std::copy_n(w.py + j0, m, run.py), std::copy_n(w.pz + j0, m, run.pz);
      std::copy_n(w.nx + j0, m, run.nx), std::copy_n(w.ny + j0, m, run.ny), std::copy_n(w.nz + j0, m, run.nz);
      b = &run;
    }
    const bool split = Textured && in.maps[mi].any();
    const auto light_side = [&](std::size_t offset) {
      if (split)
        in.shade_split(*in.env, (*in.materials)[mi], *b, spec, j1 - j0);
      else
        in.shade(*in.env, (*in.materials)[mi], *b, j1 - j0);
      for (int j = j0; j < j1; ++j) {
        const int k = b == &w ? j : j - j0;
        float* v = var + static_cast<std::size_t>(j) * stride + offset;
        if constexpr (Textured) {
          using detail::clamp01;
          const glm::vec2 uv = mesh.uvs[first + static_cast<std::size_t>(j)];
          if (split)
            v[0] = clamp01(b->r[k]), v[1] = clamp01(b->g[k]), v[2] = clamp01(b->b[k]), v[3] = clamp01(spec.r[k]),
            v[4] = clamp01(spec.g[k]), v[5] = clamp01(spec.b[k]);
          else
            v[0] = b->r[k], v[1] = b->g[k], v[2] = b->b[k], v[3] = v[4] = v[5] = 0.0f;
          v[6] = uv.x, v[7] = uv.y;
        } else {
          v[0] = b->r[k], v[1] = b->g[k], v[2] = b->b[k], v[3] = 0.0f;
        }
      }
    };
    light_side(0);
    if constexpr (TwoSided) {  // the back side: the same points lit with -n
      for (int k = 0; k < j1 - j0; ++k) b->nx[k] = -b->nx[k], b->ny[k] = -b->ny[k], b->nz[k] = -b->nz[k];  // b == &w only when j0 == 0
      light_side(side);
    }
    j0 = j1;
  }
}

// Vertices are transformed in blocks of kShadeBatch, one loop per step over
// structure-of-arrays values, so that the compiler runs each step in vector
// lanes (per-vertex glm code does not vectorize). Every value
// is computed with the same float operations, in the same order, as glm's
// mat4 * vec4 ((m0 x + m1 y) + (m2 z + m3 w), w = 1) and mat3 * vec3
// ((m0 x + m1 y) + m2 z), compute_outcode and to_screen: the same bits.
struct VertexBlock {
  alignas(64) float px[kShadeBatch], py[kShadeBatch], pz[kShadeBatch];  // object space
  alignas(64) float cx[kShadeBatch], cy[kShadeBatch], cz[kShadeBatch], cw[kShadeBatch];
  alignas(64) std::int32_t sx[kShadeBatch], sy[kShadeBatch];  // window position (ScreenVertex)
  alignas(64) float sz[kShadeBatch], sq[kShadeBatch];
  alignas(64) std::uint8_t code[kShadeBatch];
  ShadeBatch world;  // world position and unit normal (flat, gouraud, phong), lit colors (gouraud)
};

// p' = M p for the homogeneous point (p, 1), in glm's operation order.
[[gnu::always_inline]] inline void transform_points(const glm::mat4& M, const float* __restrict x,
                                                    const float* __restrict y, const float* __restrict z,
                                                    int n, float* __restrict ox, float* __restrict oy,
                                                    float* __restrict oz, float* __restrict ow) {
  for (int j = 0; j < n; ++j) {
    ox[j] = (M[0][0] * x[j] + M[1][0] * y[j]) + (M[2][0] * z[j] + M[3][0]);
    oy[j] = (M[0][1] * x[j] + M[1][1] * y[j]) + (M[2][1] * z[j] + M[3][1]);
    oz[j] = (M[0][2] * x[j] + M[1][2] * y[j]) + (M[2][2] * z[j] + M[3][2]);
    if (ow) ow[j] = (M[0][3] * x[j] + M[1][3] * y[j]) + (M[2][3] * z[j] + M[3][3]);
  }
}

// Transforms vertices [begin, end): clip position, outcode, window position,
// and per shading mode the world position, the unit normal and (gouraud) the
// lit color. Compiled for each instruction set (below).
[[gnu::always_inline]] inline void transform_body(const VertexStageInput& in, VertexBuffers& out, std::size_t begin,
                                                  std::size_t end, const glm::mat4& mvp,
                                                  const glm::mat3& normal_matrix) {
  const Mesh& mesh = *in.mesh;
  const std::size_t stride = static_cast<std::size_t>(out.stride);
  const ShadingMode& mode = *in.mode;
  const bool world = mode.world;
  const bool normals = mode.normals;
  VertexBlock blk;
  ShadeBatch& w = blk.world;
  for (std::size_t first = begin; first < end; first += kShadeBatch) {
    const int n = static_cast<int>(std::min<std::size_t>(kShadeBatch, end - first));
    const glm::vec3* pos = mesh.positions.data() + first;
    for (int j = 0; j < n; ++j) blk.px[j] = pos[j].x, blk.py[j] = pos[j].y, blk.pz[j] = pos[j].z;
    transform_points(mvp, blk.px, blk.py, blk.pz, n, blk.cx, blk.cy, blk.cz, blk.cw);
    for (int j = 0; j < n; ++j)
      blk.code[j] = compute_outcode(glm::vec4(blk.cx[j], blk.cy[j], blk.cz[j], blk.cw[j]), in.viewport);
    // Window position of the vertices setup may use without clipping; the
    // others get a placeholder (no one reads it) instead of a branch. (A
    // separate loop: fused with the one above, GCC does not vectorize it for
    // AVX2.)
    for (int j = 0; j < n; ++j) {
      const bool direct = (blk.code[j] & (kClipBits | kInvalid)) == 0;
      const glm::vec4 c(direct ? blk.cx[j] : 0.0f, direct ? blk.cy[j] : 0.0f, direct ? blk.cz[j] : 0.0f,
                        direct ? blk.cw[j] : 1.0f);
      const ScreenVertex sv = to_screen(c, in.viewport);
      blk.sx[j] = sv.x, blk.sy[j] = sv.y, blk.sz[j] = sv.z, blk.sq[j] = sv.q;
    }
    ScreenVertex* screen = out.screen.data() + first;
    for (int j = 0; j < n; ++j) screen[j] = ScreenVertex{blk.sx[j], blk.sy[j], blk.sz[j], blk.sq[j]};
    std::memcpy(out.outcode.data() + first, blk.code, static_cast<std::size_t>(n));
    if (!world) continue;
    transform_points(in.model, blk.px, blk.py, blk.pz, n, w.px, w.py, w.pz, nullptr);
    if (normals) {
      const glm::vec3* nrm = mesh.normals.data() + first;
      const glm::mat3& N = normal_matrix;
      for (int j = 0; j < n; ++j) {
        const float x = nrm[j].x, y = nrm[j].y, z = nrm[j].z;
        const glm::vec3 v((N[0][0] * x + N[1][0] * y) + N[2][0] * z, (N[0][1] * x + N[1][1] * y) + N[2][1] * z,
                          (N[0][2] * x + N[1][2] * y) + N[2][2] * z);
        const glm::vec3 u = safe_normalize(v);
        w.nx[j] = u.x, w.ny[j] = u.y, w.nz[j] = u.z;
      }
      if (in.world_normals)  // Frame::normal of Gouraud: the normals its vertices are lit with
        for (int j = 0; j < n; ++j) in.world_normals[first + static_cast<std::size_t>(j)] = glm::vec3(w.nx[j], w.ny[j], w.nz[j]);
    }
    if (mode.vertex) mode.vertex(in, first, n, w, out.varyings.data() + first * stride);
  }
}

using TransformFn = void (*)(const VertexStageInput&, VertexBuffers&, std::size_t, std::size_t, const glm::mat4&,
                             const glm::mat3&);
void transform_baseline(const VertexStageInput& in, VertexBuffers& out, std::size_t b, std::size_t e,
                        const glm::mat4& mvp, const glm::mat3& nm) {
  transform_body(in, out, b, e, mvp, nm);
}
#if SHADELAB_ISA_DISPATCH
[[SHADELAB_TARGET_AVX2]] void transform_avx2(const VertexStageInput& in, VertexBuffers& out, std::size_t b,
                                             std::size_t e, const glm::mat4& mvp, const glm::mat3& nm) {
  transform_body(in, out, b, e, mvp, nm);
}
[[SHADELAB_TARGET_AVX512]] void transform_avx512(const VertexStageInput& in, VertexBuffers& out, std::size_t b,
                                                 std::size_t e, const glm::mat4& mvp, const glm::mat3& nm) {
  transform_body(in, out, b, e, mvp, nm);
}
#endif

TransformFn pick_transform() { return SHADELAB_PICK_KERNEL(transform_baseline, transform_avx2, transform_avx512); }

}  // namespace

void vertex_positions(const VertexStageInput&, std::size_t, int n, ShadeBatch& w, float* var) {
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    float* v = var + j * kFlatVaryings;
    v[0] = w.px[j], v[1] = w.py[j], v[2] = w.pz[j];
  }
}

void vertex_positions_normals(const VertexStageInput&, std::size_t, int n, ShadeBatch& w, float* var) {
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    float* v = var + j * kPhongVaryings;
    v[0] = w.px[j], v[1] = w.py[j], v[2] = w.pz[j], v[3] = w.nx[j], v[4] = w.ny[j], v[5] = w.nz[j];
    v[6] = 0.0f, v[7] = 0.0f;
  }
}

void vertex_light(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  light_block<false, false>(in, first, n, w, var);
}

void vertex_light_two_sided(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  light_block<true, false>(in, first, n, w, var);
}

void vertex_positions_uv(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  const glm::vec2* uv = in.mesh->uvs.data() + first;
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    float* v = var + j * kFlatTexturedVaryings;
    v[0] = w.px[j], v[1] = w.py[j], v[2] = w.pz[j], v[3] = uv[j].x, v[4] = uv[j].y;
  }
}

void vertex_positions_normals_uv(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  const glm::vec2* uv = in.mesh->uvs.data() + first;
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    float* v = var + j * kPhongTexturedVaryings;
    v[0] = w.px[j], v[1] = w.py[j], v[2] = w.pz[j], v[3] = w.nx[j], v[4] = w.ny[j], v[5] = w.nz[j];
    v[6] = uv[j].x, v[7] = uv[j].y;
  }
}

void vertex_light_textured(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  light_block<false, true>(in, first, n, w, var);
}

void vertex_light_textured_two_sided(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& w, float* var) {
  light_block<true, true>(in, first, n, w, var);
}

void run_vertex_stage(const VertexStageInput& in, VertexBuffers& out) {
  const Mesh& mesh = *in.mesh;
  const std::size_t n = mesh.positions.size();
  out.stride = in.mode->varyings.stride;
  out.screen.resize(n);
  out.outcode.resize(n);
  out.varyings.resize(n * static_cast<std::size_t>(out.stride));
  const glm::mat4 mvp = in.view_projection * in.model;
  out.model_view_projection = mvp;
  // Normals transform with the inverse transpose, so they stay perpendicular
  // to the surface under non-uniform scaling.
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(in.model)));
  const std::int64_t count = static_cast<std::int64_t>(n);
  constexpr std::int64_t kBlock = 4096;
  const TransformFn transform = pick_transform();

  // Blocks shared as setup shares its chunks (owned_ranges.h): each thread
  // transforms the vertices its chunks will read. Every vertex is
  // independent, so the result is the same for any split.
  OwnedRanges blocks(static_cast<std::uint32_t>((count + kBlock - 1) / kBlock), in.threads);
#pragma omp parallel num_threads(in.threads)
  for (std::uint32_t block; blocks.next(omp_get_thread_num(), block);) {
    const std::size_t begin = static_cast<std::size_t>(block) * static_cast<std::size_t>(kBlock);
    const std::size_t end = std::min(n, begin + static_cast<std::size_t>(kBlock));
    transform(in, out, begin, end, mvp, normal_matrix);
  }
}

}  // namespace shadelab
