#include "pipeline/vertex_stage.h"

#include <algorithm>
#include <cmath>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace shadelab {

int varying_stride(Shading shading) {
  switch (shading) {
    case Shading::flat: return 3;
    case Shading::gouraud: return 4;
    case Shading::phong: return 8;
    case Shading::mask: return 0;
  }
  return 0;
}

std::uint8_t compute_outcode(const glm::vec4& c, const Viewport& vp) {
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w)) return kInvalid;
  std::uint8_t code = 0;
  if (c.x < -c.w) code |= kLeft;
  if (c.x > c.w) code |= kRight;
  if (c.y < -c.w) code |= kBottom;
  if (c.y > c.w) code |= kTop;
  // Also catches w <= 0 for any point in front of the near plane. The second
  // test is for rounding: a vertex at the eye with a tiny near distance can
  // come out as (0, 0, 0, 0), on the plane; in front of the near plane w is
  // at least `near`, so w <= 0 is always outside (fuzz_raster finding).
  if (c.z < -c.w || !(c.w > 0.0f)) code |= kNear;
  if (c.z > c.w) code |= kFar;
  if (std::fabs(c.x) > vp.guard_x * c.w || std::fabs(c.y) > vp.guard_y * c.w) code |= kGuard;
  return code;
}

ScreenVertex to_screen(const glm::vec4& c, const Viewport& vp) {
  const float q = 1.0f / c.w;
  const float xs = (c.x * q * 0.5f + 0.5f) * static_cast<float>(vp.width);
  const float ys = (0.5f - c.y * q * 0.5f) * static_cast<float>(vp.height);  // row 0 at the top
  ScreenVertex s;
  s.x = static_cast<std::int32_t>(std::floor(xs * static_cast<float>(kSubpixel) + 0.5f));
  s.y = static_cast<std::int32_t>(std::floor(ys * static_cast<float>(kSubpixel) + 0.5f));
  // In [0, 1] for any point between the planes; clamped because near-clipped
  // vertices of ~1e30-sized triangles can land one rounding outside.
  s.z = std::clamp(c.z * q * 0.5f + 0.5f, 0.0f, 1.0f);
  s.q = q;
  return s;
}

namespace {

// Gouraud: light the vertices [begin, end) in batches of one material each
// (OpenGL 1.x: per-vertex lighting, clamped per vertex).
void light_vertices(const VertexStageInput& in, VertexBuffers& out, std::size_t begin, std::size_t end,
                    const glm::mat3& normal_matrix) {
  const Mesh& mesh = *in.mesh;
  ShadeBatch batch;
  std::size_t i = begin;
  while (i < end) {
    const std::uint32_t mat = mesh.vertex_material.empty() ? 0u : mesh.vertex_material[i];
    int n = 0;
    const std::size_t first = i;
    while (i < end && n < kShadeBatch && (mesh.vertex_material.empty() ? 0u : mesh.vertex_material[i]) == mat) {
      const glm::vec3 p = glm::vec3(in.model * glm::vec4(mesh.positions[i], 1.0f));
      const glm::vec3 nrm = safe_normalize(normal_matrix * mesh.normals[i]);
      batch.px[n] = p.x, batch.py[n] = p.y, batch.pz[n] = p.z;
      batch.nx[n] = nrm.x, batch.ny[n] = nrm.y, batch.nz[n] = nrm.z;
      ++n, ++i;
    }
    const std::size_t mi = mat < in.materials->size() ? mat : 0;
    in.shade(*in.env, (*in.materials)[mi], batch, n);
    for (int k = 0; k < n; ++k) {
      float* v = &out.varyings[(first + static_cast<std::size_t>(k)) * static_cast<std::size_t>(out.stride)];
      v[0] = batch.r[k], v[1] = batch.g[k], v[2] = batch.b[k], v[3] = 0.0f;
    }
  }
}

}  // namespace

namespace {

// Transforms vertices [begin, end): clip position, outcode, window position
// and the flat/phong varyings. Compiled for each instruction set (below):
// the same IEEE operations, so the same bits, in every variant.
[[gnu::always_inline]] inline void transform_body(const VertexStageInput& in, VertexBuffers& out, std::size_t begin,
                                                  std::size_t end, const glm::mat4& mvp,
                                                  const glm::mat3& normal_matrix) {
  const Mesh& mesh = *in.mesh;
  const std::size_t stride = static_cast<std::size_t>(out.stride);
  for (std::size_t i = begin; i < end; ++i) {
    const glm::vec4 c = mvp * glm::vec4(mesh.positions[i], 1.0f);
    out.clip[i] = c;
    const std::uint8_t code = compute_outcode(c, in.viewport);
    out.outcode[i] = code;
    if ((code & (kClipBits | kInvalid)) == 0) out.screen[i] = to_screen(c, in.viewport);
    if (in.shading == Shading::flat || in.shading == Shading::phong) {
      const glm::vec3 p = glm::vec3(in.model * glm::vec4(mesh.positions[i], 1.0f));
      float* v = &out.varyings[i * stride];
      v[0] = p.x, v[1] = p.y, v[2] = p.z;
      if (in.shading == Shading::phong) {
        const glm::vec3 nrm = safe_normalize(normal_matrix * mesh.normals[i]);
        v[3] = nrm.x, v[4] = nrm.y, v[5] = nrm.z, v[6] = 0.0f, v[7] = 0.0f;
      }
    }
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

void run_vertex_stage(const VertexStageInput& in, VertexBuffers& out) {
  const Mesh& mesh = *in.mesh;
  const std::size_t n = mesh.positions.size();
  out.stride = varying_stride(in.shading);
  out.clip.resize(n);
  out.screen.resize(n);
  out.outcode.resize(n);
  out.varyings.resize(n * static_cast<std::size_t>(out.stride));
  const glm::mat4 mvp = in.view_projection * in.model;
  // Normals transform with the inverse transpose, so they stay perpendicular
  // to the surface under non-uniform scaling.
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(in.model)));
  const std::int64_t count = static_cast<std::int64_t>(n);
  constexpr std::int64_t kBlock = 4096;
  const TransformFn transform = pick_transform();

  // Dynamic: on a shared machine a thread that is not running does not hold
  // back half of the blocks (every vertex is independent, so the result is
  // the same for any schedule).
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t block = 0; block < (count + kBlock - 1) / kBlock; ++block) {
    const std::size_t begin = static_cast<std::size_t>(block * kBlock);
    const std::size_t end = std::min(n, begin + static_cast<std::size_t>(kBlock));
    transform(in, out, begin, end, mvp, normal_matrix);
    if (in.shading == Shading::gouraud) light_vertices(in, out, begin, end, normal_matrix);
  }
}

}  // namespace shadelab
