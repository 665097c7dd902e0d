// Stage 3b, between setup and raster: sort a chunk's pieces into screen
// tiles. A piece goes to every tile whose pixel centers it may cover (a
// piece spanning several tiles is tested against each tile's rectangle, so
// a big triangle is not binned where only its bounding box reaches). Each
// tile keeps the input order, which the depth test needs for equal depths.
#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/triangle_setup.h"

namespace shadelab {

struct TileGrid {
  int tile = 64;
  int tiles_x = 0, tiles_y = 0;
  int count() const { return tiles_x * tiles_y; }
};

// One chunk's bins as compressed rows: tile t's pieces (indices into the
// chunk's records) are items[offsets[t] .. offsets[t+1]).
struct alignas(64) TileBins {  // threads fill neighbouring chunks' bins: keep them on separate cache lines
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> items;
  std::vector<std::uint32_t> tile_of_item;  // scratch
  std::vector<std::uint32_t> unsorted;      // scratch
  std::vector<std::uint32_t> cursor;        // scratch

  bool empty(int tile) const {
    return offsets[static_cast<std::size_t>(tile)] == offsets[static_cast<std::size_t>(tile) + 1];
  }
};

void bin_chunk(const SetupChunk& chunk, const TileGrid& grid, TileBins& out);

}  // namespace shadelab
