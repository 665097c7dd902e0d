#include "pipeline/binner.h"

#include <algorithm>

namespace shadelab {
namespace {

// Does piece t miss every pixel center of the rectangle [px0, px1] x [py0, py1]?
bool misses_rect(const TriSetup& t, int px0, int py0, int px1, int py1) {
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const std::int64_t dx = t.X[k2] - t.X[k1], dy = t.Y[k2] - t.Y[k1];
    // E_k increases with y when dx > 0 and with x when dy < 0: test the corner maximizing it.
    const std::int64_t x = (dy < 0 ? px1 : px0) * std::int64_t{kSubpixel} + kHalfPixel;
    const std::int64_t y = (dx > 0 ? py1 : py0) * std::int64_t{kSubpixel} + kHalfPixel;
    const std::int64_t e = edge_value(t, k, x, y);
    if (e < 0 || (e == 0 && !((t.top_left >> k) & 1u))) return true;
  }
  return false;
}

}  // namespace

void bin_chunk(const SetupChunk& chunk, const TileGrid& g, TileBins& out) {
  const std::size_t tiles = static_cast<std::size_t>(g.count());
  out.offsets.assign(tiles + 1, 0);
  out.tile_of_item.clear();
  out.unsorted.clear();
  std::uint32_t* counts = out.offsets.data() + 1;
  // Tile of a pixel coordinate: a shift for power-of-two tiles.
  const bool pow2 = (g.tile & (g.tile - 1)) == 0;
  int shift = 0;
  while ((1 << shift) < g.tile) ++shift;
  const auto tile_of = [&](int p) { return pow2 ? p >> shift : p / g.tile; };
  const std::uint32_t n = static_cast<std::uint32_t>(chunk.tris.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    const TriSetup& t = chunk.tris[i];
    const int tx0 = tile_of(t.x0), tx1 = tile_of(t.x1), ty0 = tile_of(t.y0), ty1 = tile_of(t.y1);
    if (tx0 == tx1 && ty0 == ty1) {  // the common case: one tile
      const std::uint32_t tile = static_cast<std::uint32_t>(ty0 * g.tiles_x + tx0);
      out.tile_of_item.push_back(tile);
      out.unsorted.push_back(i);
      ++counts[tile];
      continue;
    }
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        const int px0 = std::max<int>(tx * g.tile, t.x0), px1 = std::min<int>(tx * g.tile + g.tile - 1, t.x1);
        const int py0 = std::max<int>(ty * g.tile, t.y0), py1 = std::min<int>(ty * g.tile + g.tile - 1, t.y1);
        if (misses_rect(t, px0, py0, px1, py1)) continue;
        const std::uint32_t tile = static_cast<std::uint32_t>(ty * g.tiles_x + tx);
        out.tile_of_item.push_back(tile);
        out.unsorted.push_back(i);
        ++counts[tile];
      }
  }
  for (std::size_t k = 1; k <= tiles; ++k) out.offsets[k] += out.offsets[k - 1];
  // Counting sort by tile; stable, so each tile keeps the input order.
  out.items.resize(out.unsorted.size());
  std::vector<std::uint32_t>& cursor = out.cursor;
  cursor.assign(out.offsets.begin(), out.offsets.end() - 1);
  const std::size_t m = out.unsorted.size();
  for (std::size_t k = 0; k < m; ++k) out.items[cursor[out.tile_of_item[k]]++] = out.unsorted[k];
}

}  // namespace shadelab
