// Stage 4: coverage and depth, one tile at a time. For every pixel of the
// tile the rasterizer keeps the nearest piece so far (depth test LESS, as
// OpenGL's default); nothing is shaded yet, so hidden pixels cost no lighting.
//
// Besides depth and the piece id it keeps, per pixel, the three values the
// resolve stage turns into perspective-correct barycentrics: w_k = E_k / w_k
// (E_k the exact integer edge function at the pixel center, 1/w_k the vertex's
// q), or E_k itself for affine interpolation. They are computed from the same
// integers and with the same float operations the resolve stage used to do,
// so the image is unchanged; the rasterizer just has them at hand, in lanes.
#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/binner.h"
#include "pipeline/triangle_setup.h"

namespace shadelab {

// One tile's working set, sized tile x tile (plus a lane group of padding),
// owned by one thread. Row r of the tile starts at index r * w. Aligned to a
// cache line: the threads' buffers sit side by side in one vector, and
// `fragments` is written per piece (false sharing cost ~30% at 2 threads).
struct alignas(64) TileBuffers {
  int x0 = 0, y0 = 0, w = 0, h = 0;     // the tile's pixel rectangle
  std::vector<float> depth;             // window depth, cleared to 1 (glClearDepth default)
  std::vector<std::uint32_t> vis;       // piece_id() of the piece visible at each pixel, 0 = none
  std::vector<float> w0, w1, w2;        // barycentric numerators at the visible piece (not cleared)
  // Hierarchical depth: for each kDepthBlock x kDepthBlock block of the tile
  // (row-major, blocks_x per row), an upper bound of the depths it holds.
  // Depth only decreases under LESS, so a bound stays valid as pieces are
  // drawn; it is tightened when a piece covers a whole block. A piece whose
  // depth over a block is provably >= the bound cannot pass there and skips
  // the block.
  std::vector<float> zmax;
  // A lower bound of the depths each block holds (cleared: 1), kept by the
  // block-by-block path only: a piece whose depth over a block it covers
  // entirely is provably below it passes at every center, and is stored
  // without reading the old values. Valid while `unblocked` is false (no
  // piece was drawn into the tile another way).
  std::vector<float> zmin;
  bool unblocked = false;
  // Per block, the centers known to hold a depth <= zcover (bit y * 8 + x of
  // the block; 0 = none yet). A piece that covers only such centers of a
  // block and whose depth there is >= zcover cannot pass anywhere in it: this
  // rejects pieces in the blocks along their own edges, where zmax stays at
  // the cleared 1 (coincident copies of one triangle).
  std::vector<std::uint64_t> cover;
  std::vector<float> zcover;
  // The last piece drawn block by block: a piece with the same positions,
  // box, fill rule and depth plane covers the same centers with the same
  // depths, so after it none can pass LESS (an OBJ's repeated `f 1 2 3`).
  TriSetup last_blocked;
  bool has_last_blocked = false;
  int blocks_x = 0;
  std::uint64_t fragments = 0;          // depth-test passes
  std::uint64_t tested = 0;             // covered pixel centers depth-tested (the work --max-fragments limits)
  std::uint64_t tested_limit = ~0ull;   // rasterize_tile stops early once `tested` is over this
  bool hierarchical = true;             // large pieces go block by block (RenderSettings::hierarchical_depth)

  void reset(int tile_x0, int tile_y0, int width, int height, int capacity_side);
};

// Side of a hierarchical-depth block, in pixels (8: a block's centers are
// the 64 bits of TileBuffers::cover).
inline constexpr int kDepthBlock = 8;

// Pieces whose box (clipped to the tile) has at least this many pixel
// centers are rasterized block by block, with the hierarchical depth test;
// smaller ones row by row (a block test would cost as much as their pixels).
inline constexpr int kBlockedMinPixels = 256;

// Rasterizes piece `t` into the tile: exact fixed-point edge tests with the
// top-left fill rule, so pieces sharing an edge cover each pixel once. `id`
// is what the visibility buffer records for it.
void rasterize(const TriSetup& t, TileBuffers& tile, std::uint32_t id = 1, bool perspective_correct = true);

// Rasterizes every piece binned to tile `tile_index` (bins[c] holds chunk
// c's bins), chunk by chunk in input order, with the widest instruction set
// the CPU has (same result for all).
void rasterize_tile(const std::vector<SetupChunk>& chunks, const std::vector<TileBins>& bins, std::uint32_t chunk_count,
                    int tile_index, TileBuffers& tile, bool perspective_correct);

}  // namespace shadelab
