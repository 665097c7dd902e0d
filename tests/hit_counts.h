// Watertightness probe shared by test_raster.cpp and test_robustness.cpp:
// runs the real vertex stage and setup on `mesh` with positions given in
// clip space (times `clip_from_object`; the identity means w = 1), then
// rasterizes every piece alone into a fresh full-image tile and counts how
// often each pixel is covered. A watertight mesh covers each pixel once.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

#include "pipeline/rasterizer.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"

namespace shadelab::testing {

inline std::vector<int> hit_counts(const Mesh& mesh, int w, int h, glm::mat4 clip_from_object = glm::mat4(1.0f)) {
  VertexBuffers vb;
  const Viewport vp(w, h);
  VertexStageInput vin{&mesh, glm::mat4(1.0f), clip_from_object, vp, &shading_mode(Shading::mask), nullptr, nullptr, nullptr};
  run_vertex_stage(vin, vb);
  SetupInput sin{&mesh, &vb, vp, false, &shading_mode(Shading::mask), nullptr, nullptr, nullptr, nullptr};
  SetupChunk chunk;
  setup_chunk(sin, 0, static_cast<std::uint32_t>(mesh.triangles.size()), chunk);
  std::vector<int> hits(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  TileBuffers tile;
  for (const TriSetup& t : chunk.tris) {
    tile.reset(0, 0, w, h, std::max(w, h));
    rasterize(t, tile);
    for (std::size_t i = 0; i < hits.size(); ++i) hits[i] += tile.vis[i] ? 1 : 0;
  }
  return hits;
}

}  // namespace shadelab::testing
