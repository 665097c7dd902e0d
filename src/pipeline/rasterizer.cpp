#include "pipeline/rasterizer.h"

#include <algorithm>

namespace shadelab {

void TileBuffers::reset(int tile_x0, int tile_y0, int width, int height, int capacity_side) {
  x0 = tile_x0, y0 = tile_y0, w = width, h = height;
  const std::size_t cap = static_cast<std::size_t>(capacity_side) * static_cast<std::size_t>(capacity_side);
  if (depth.size() < cap) {
    depth.resize(cap);
    vis.resize(cap);
  }
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::fill_n(depth.begin(), n, 1.0f);
  std::fill_n(vis.begin(), n, nullptr);
}

namespace {

// Int is int32_t for small pieces (edge values proven to fit at setup) and
// int64_t otherwise; both give the same integers, hence the same image.
template <class Int>
void rasterize_span(const TriSetup& t, TileBuffers& tile, int px0, int py0, int px1, int py1) {
  Int step_x[3], step_y[3], row[3], bias[3];
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const std::int64_t dx = t.X[k2] - t.X[k1], dy = t.Y[k2] - t.Y[k1];
    step_x[k] = static_cast<Int>(-dy * kSubpixel);  // dE/dx for one pixel
    step_y[k] = static_cast<Int>(dx * kSubpixel);   // dE/dy for one pixel
    // Pixels exactly on an edge belong to it only if it is top-left:
    // E >= 0 there, E > 0 (E - 1 >= 0 on integers) elsewhere.
    bias[k] = ((t.top_left >> k) & 1u) ? 0 : -1;
    row[k] = static_cast<Int>(edge_value(t, k, std::int64_t{px0} * kSubpixel + kHalfPixel,
                                         std::int64_t{py0} * kSubpixel + kHalfPixel) + bias[k]);
  }
  const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  std::uint64_t fragments = 0;
  for (int y = py0; y <= py1; ++y) {
    Int e0 = row[0], e1 = row[1], e2 = row[2];
    const std::size_t base = static_cast<std::size_t>(y - tile.y0) * static_cast<std::size_t>(tile.w);
    for (int x = px0; x <= px1; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        // Depth from the unbiased edge values: the same float whatever Int is.
        const float z = z0 + static_cast<float>(e1 - bias[1]) * dz1 + static_cast<float>(e2 - bias[2]) * dz2;
        const std::size_t i = base + static_cast<std::size_t>(x - tile.x0);
        if (z < tile.depth[i]) {
          tile.depth[i] = z;
          tile.vis[i] = &t;
          ++fragments;
        }
      }
      e0 += step_x[0], e1 += step_x[1], e2 += step_x[2];
    }
    row[0] += step_y[0], row[1] += step_y[1], row[2] += step_y[2];
  }
  tile.fragments += fragments;
}

}  // namespace

void rasterize(const TriSetup& t, TileBuffers& tile) {
  const int px0 = std::max<int>(t.x0, tile.x0), px1 = std::min<int>(t.x1, tile.x0 + tile.w - 1);
  const int py0 = std::max<int>(t.y0, tile.y0), py1 = std::min<int>(t.y1, tile.y0 + tile.h - 1);
  if (px0 > px1 || py0 > py1) return;
  if (t.wide)
    rasterize_span<std::int64_t>(t, tile, px0, py0, px1, py1);
  else
    rasterize_span<std::int32_t>(t, tile, px0, py0, px1, py1);
}

}  // namespace shadelab
