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

// The tile of each piece (appended per tile for the few that span several),
// then a counting sort by tile. TileOf maps a pixel coordinate to its tile
// column or row (a shift for power-of-two tiles).
template <class TileOf>
[[gnu::always_inline]] inline void bin_pieces(const SetupChunk& chunk, const TileGrid& g, TileBins& out, TileOf tile_of) {
  std::uint32_t* counts = out.offsets.data() + 1;
  const std::uint32_t n = static_cast<std::uint32_t>(chunk.tris.size());
  // One entry a piece is the common case (a piece within one tile); entries
  // are written through pointers (no push_back per piece), and the arrays
  // grow only for pieces spanning several tiles.
  if (out.tile_of_item.size() < n) {
    out.tile_of_item.resize(n);
    out.unsorted.resize(n);
  }
  std::uint32_t* tile_of_item = out.tile_of_item.data();
  std::uint32_t* unsorted = out.unsorted.data();
  std::size_t room = out.tile_of_item.size(), m = 0;
  const TriSetup* tris = chunk.tris.data();
  for (std::uint32_t i = 0; i < n; ++i) {
    const TriSetup& t = tris[i];
    const int tx0 = tile_of(t.x0), tx1 = tile_of(t.x1), ty0 = tile_of(t.y0), ty1 = tile_of(t.y1);
    if (tx0 == tx1 && ty0 == ty1) [[likely]] {  // the common case: one tile
      const std::uint32_t tile = static_cast<std::uint32_t>(ty0 * g.tiles_x + tx0);
      tile_of_item[m] = tile;
      unsorted[m] = i;
      ++m;
      ++counts[tile];
      continue;
    }
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        const int px0 = std::max<int>(tx * g.tile, t.x0), px1 = std::min<int>(tx * g.tile + g.tile - 1, t.x1);
        const int py0 = std::max<int>(ty * g.tile, t.y0), py1 = std::min<int>(ty * g.tile + g.tile - 1, t.y1);
        if (misses_rect(t, px0, py0, px1, py1)) continue;
        if (m + (n - i) >= room) {  // keep room for one entry of every piece still to come
          room = 2 * room + 64;
          out.tile_of_item.resize(room);
          out.unsorted.resize(room);
          tile_of_item = out.tile_of_item.data();
          unsorted = out.unsorted.data();
        }
        const std::uint32_t tile = static_cast<std::uint32_t>(ty * g.tiles_x + tx);
        tile_of_item[m] = tile;
        unsorted[m] = i;
        ++m;
        ++counts[tile];
      }
  }
  const std::size_t tiles = static_cast<std::size_t>(g.count());
  for (std::size_t k = 1; k <= tiles; ++k) out.offsets[k] += out.offsets[k - 1];
  // Counting sort by tile; stable, so each tile keeps the input order.
  out.items.resize(m);
  std::vector<std::uint32_t>& cursor = out.cursor;
  cursor.assign(out.offsets.begin(), out.offsets.end() - 1);
  std::uint32_t* __restrict items = out.items.data();
  std::uint32_t* __restrict cur = cursor.data();
  for (std::size_t k = 0; k < m; ++k) items[cur[tile_of_item[k]]++] = unsorted[k];
}

}  // namespace

void bin_chunk(const SetupChunk& chunk, const TileGrid& g, TileBins& out) {
  out.offsets.assign(static_cast<std::size_t>(g.count()) + 1, 0);
  if ((g.tile & (g.tile - 1)) == 0) {
    int shift = 0;
    while ((1 << shift) < g.tile) ++shift;
    bin_pieces(chunk, g, out, [shift](int p) { return p >> shift; });
  } else {
    bin_pieces(chunk, g, out, [tile = g.tile](int p) { return p / tile; });
  }
}

}  // namespace shadelab
