// Stage 4: coverage and depth, one tile at a time. For every pixel of the
// tile the rasterizer keeps the nearest piece so far (depth test LESS, as
// OpenGL's default); nothing is shaded yet, so hidden pixels cost no lighting.
#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/triangle_setup.h"

namespace shadelab {

// One tile's working set, sized tile x tile, owned by one thread.
struct TileBuffers {
  int x0 = 0, y0 = 0, w = 0, h = 0;  // the tile's pixel rectangle
  std::vector<float> depth;          // window depth, cleared to 1 (glClearDepth default)
  std::vector<const TriSetup*> vis;  // the piece visible at each pixel, or null
  std::uint64_t fragments = 0;       // depth-test passes

  void reset(int tile_x0, int tile_y0, int width, int height, int capacity_side);
};

// Rasterizes piece `t` into the tile: exact fixed-point edge tests with the
// top-left fill rule, so pieces sharing an edge cover each pixel once.
void rasterize(const TriSetup& t, TileBuffers& tile);

}  // namespace shadelab
