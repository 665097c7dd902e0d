// Stage 5: each visible pixel of a tile, once. Compute the perspective-
// correct barycentrics of the pixel center in its visible piece, interpolate
// the varyings, and produce the color for the shading mode:
//   mask    white
//   flat    the triangle's color (lit once at setup)
//   gouraud the interpolated vertex colors
//   phong   the illumination model on the interpolated, renormalized normal
#pragma once
#include <vector>

#include "pipeline/rasterizer.h"
#include "shadelab/frame.h"

namespace shadelab {

struct ResolveInput {
  const Mesh* mesh;
  const VertexBuffers* vb;
  const std::vector<SetupChunk>* chunks;
  const glm::vec3* flat_colors;
  Shading shading;
  glm::vec3 background;
  bool perspective_correct;
  bool renormalize;
  const ShadeEnv* env;
  const std::vector<ShadeMaterial>* materials;
  ShadeFn shade;
};

// Returns the number of visible pixels.
std::uint64_t resolve_tile(const ResolveInput& in, const TileBuffers& tile, Frame& frame);

// Barycentric weights of the piece's vertices v[0..2] at pixel (x, y),
// perspective-correct unless `perspective_correct` is false; for clipped
// pieces already mapped back to the input triangle's vertices.
glm::vec3 pixel_weights(const TriSetup& t, const std::vector<SetupChunk>& chunks, int x, int y,
                        bool perspective_correct);

}  // namespace shadelab
