// Stage 1: transform every vertex once (object -> world -> clip -> window),
// and in Gouraud mode evaluate the illumination model at every vertex.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "illumination/shade_kernel.h"
#include "pipeline/aligned_vector.h"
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
// later stages interpolate, `stride` floats per vertex:
//   flat:    world position (3)                  -> centroid and face normal per triangle
//   gouraud: lit, clamped color (3), 0 (1)        -> interpolated per pixel
//   phong:   world position (3), normal (3), 0 (2) -> interpolated, then shaded per pixel
//   mask:    nothing
// The zero padding makes a gouraud vertex one 16-byte and a phong vertex one
// 32-byte aligned vector: the resolve stage interpolates whole vertices with
// vector loads instead of gathering each attribute lane by lane.
struct VertexBuffers {
  std::vector<glm::vec4> clip;
  std::vector<ScreenVertex> screen;
  std::vector<std::uint8_t> outcode;
  AlignedVector<float> varyings;
  int stride = 0;
};

struct VertexStageInput {
  const Mesh* mesh;
  glm::mat4 model, view_projection;
  Viewport viewport;
  Shading shading;
  const ShadeEnv* env;                        // gouraud only
  const std::vector<ShadeMaterial>* materials;  // gouraud only
  ShadeFn shade;                              // gouraud only
};

int varying_stride(Shading shading);
void run_vertex_stage(const VertexStageInput& in, VertexBuffers& out);

// Clip space -> window space for a vertex inside the clip planes.
ScreenVertex to_screen(const glm::vec4& clip, const Viewport& vp);
std::uint8_t compute_outcode(const glm::vec4& c, const Viewport& vp);

}  // namespace shadelab
