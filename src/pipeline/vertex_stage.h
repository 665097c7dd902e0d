// Stage 1: transform every vertex once (object -> world -> clip -> window),
// then the shading mode's vertex hook writes its varyings (Gouraud evaluates
// the illumination model at every vertex there).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "shadelab/shade_kernel.h"
#include "pipeline/aligned_vector.h"
#include "pipeline/shading_mode.h"
#include "pipeline/viewport.h"
#include "shadelab/mesh.h"
#include "shadelab/render.h"

namespace shadelab {

// A vertex in window space, valid when its outcode has no kClipBits.
struct ScreenVertex {
  std::int32_t x, y;  // 24.8 fixed point
  float z;            // window depth
  float q;            // 1/w, for perspective-correct interpolation
};

// What the vertex stage produces. `varyings` holds the per-vertex values that
// later stages interpolate, `stride` floats per vertex, laid out as the
// shading mode's table entry says (see shading_mode.h). Gouraud and Phong
// vertices are padded with zeros to one 16-byte and one 32-byte aligned
// vector: the resolve stage interpolates whole vertices with vector loads
// instead of gathering each attribute lane by lane.
struct VertexBuffers {
  // Clip positions are not stored (16 bytes a vertex, 16 MB of writes at 1M
  // triangles): only triangles that need clipping use them, and
  // clip_position() recomputes them with this matrix, to the same bits.
  glm::mat4 model_view_projection{1.0f};
  std::vector<ScreenVertex> screen;
  std::vector<std::uint8_t> outcode;
  AlignedVector<float> varyings;
  int stride = 0;
};

struct VertexStageInput {
  const Mesh* mesh;
  glm::mat4 model, view_projection;
  Viewport viewport;
  const ShadingMode* mode;
  const ShadeEnv* env;                        // gouraud only
  const std::vector<ShadeMaterial>* materials;  // gouraud only
  ShadeFn shade;                              // gouraud only
  int threads = 1;                            // OpenMP threads for the stage (the renderer's count)
  const MaterialMaps* maps = nullptr;         // textured gouraud: per material (as `materials`)
  ShadeSplitFn shade_split = nullptr;         // textured gouraud
  glm::vec3* world_normals = nullptr;         // if set (modes with normals): each vertex's unit world normal
};

// The vertex hooks of the shading modes (see shading_mode.h).
void vertex_positions(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_positions_normals(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_light(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_light_two_sided(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_positions_uv(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_positions_normals_uv(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_light_textured(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
void vertex_light_textured_two_sided(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world,
                                     float* var);

// The clip-space position of vertex i, as the vertex stage computed it
// (glm's (m0 x + m1 y) + (m2 z + m3 w) with w = 1, like its lane loop).
inline glm::vec4 clip_position(const Mesh& mesh, const VertexBuffers& vb, std::uint32_t i) {
  return vb.model_view_projection * glm::vec4(mesh.positions[i], 1.0f);
}
void run_vertex_stage(const VertexStageInput& in, VertexBuffers& out);

// Clip space -> window space for a vertex inside the clip planes.
inline ScreenVertex to_screen(const glm::vec4& c, const Viewport& vp) {
  const float q = 1.0f / c.w;
  const float xs = (c.x * q * 0.5f + 0.5f) * static_cast<float>(vp.width);
  const float ys = (0.5f - c.y * q * 0.5f) * static_cast<float>(vp.height);  // row 0 at the top
  ScreenVertex s;
  s.x = static_cast<std::int32_t>(std::floor(xs * static_cast<float>(kSubpixel) + 0.5f));
  s.y = static_cast<std::int32_t>(std::floor(ys * static_cast<float>(kSubpixel) + 0.5f));
  // In [0, 1] for any point between the planes; clamped because near-clipped
  // vertices of ~1e30-sized triangles can land one rounding outside.
  // (std::clamp's comparisons on values: it returns references, which keep
  // the AVX2 loop from vectorizing.)
  const float z = c.z * q * 0.5f + 0.5f;
  s.z = z < 0.0f ? 0.0f : (1.0f < z ? 1.0f : z);
  s.q = q;
  return s;
}

// Which clip planes (and guard band) the vertex is outside of, or kInvalid
// for NaN or infinite coordinates. Branch-free (bitwise & and | on the
// comparisons, |v| <= FLT_MAX for std::isfinite), so that the vertex stage's
// loop runs it in vector lanes.
inline std::uint8_t compute_outcode(const glm::vec4& c, const Viewport& vp) {
  constexpr float kMax = 3.40282347e38f;
  const bool finite = (std::fabs(c.x) <= kMax) & (std::fabs(c.y) <= kMax) & (std::fabs(c.z) <= kMax) & (std::fabs(c.w) <= kMax);
  unsigned code = 0;
  code |= c.x < -c.w ? unsigned{kLeft} : 0u;
  code |= c.x > c.w ? unsigned{kRight} : 0u;
  code |= c.y < -c.w ? unsigned{kBottom} : 0u;
  code |= c.y > c.w ? unsigned{kTop} : 0u;
  // Also catches w <= 0 for any point in front of the near plane. The second
  // test is for rounding: a vertex at the eye with a tiny near distance can
  // come out as (0, 0, 0, 0), on the plane; in front of the near plane w is
  // at least `near`, so w <= 0 is always outside (fuzz_raster finding).
  code |= (c.z < -c.w) | !(c.w > 0.0f) ? unsigned{kNear} : 0u;
  code |= c.z > c.w ? unsigned{kFar} : 0u;
  code |= (std::fabs(c.x) > vp.guard_x * c.w) | (std::fabs(c.y) > vp.guard_y * c.w) ? unsigned{kGuard} : 0u;
  return static_cast<std::uint8_t>(finite ? code : unsigned{kInvalid});
}

}  // namespace shadelab
