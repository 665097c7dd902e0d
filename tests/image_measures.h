// What a user sees in a rendered frame, as numbers: how much of the model is
// blown out or black, how bright it is, how much of the frame it fills and
// whether it touches the border. The "looks right by default" measures of
// issue 14 are thresholds on these.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>

#include "shadelab/frame.h"

namespace shadelab::testing {

struct FrameMeasures {
  std::size_t covered = 0;
  double saturated = 0;       // fraction of covered pixels with every channel at 1
  double black = 0;           // fraction of covered pixels with every channel <= 0.02
  double mean_luminance = 0;  // Rec. 709 luminance, mean over covered pixels
  double span = 0;            // covered bounding box: the larger of width / W and height / H
  double border = 0;          // fraction of the frame's outermost pixels that are covered
};

inline FrameMeasures measure_frame(const Frame& f) {
  FrameMeasures m;
  std::size_t saturated = 0, black = 0, border = 0, border_total = 0;
  double luminance = 0;
  int x0 = f.width, y0 = f.height, x1 = -1, y1 = -1;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = f.index(x, y);
      const bool edge = x == 0 || y == 0 || x == f.width - 1 || y == f.height - 1;
      border_total += edge;
      if (!f.coverage[i]) continue;
      const glm::vec3 c = f.color[i];
      ++m.covered;
      border += edge;
      saturated += c.r >= 1.0f && c.g >= 1.0f && c.b >= 1.0f;
      black += c.r <= 0.02f && c.g <= 0.02f && c.b <= 0.02f;
      luminance += 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  if (m.covered > 0) {
    const double n = static_cast<double>(m.covered);
    m.saturated = saturated / n;
    m.black = black / n;
    m.mean_luminance = luminance / n;
    m.span = std::max(double(x1 - x0 + 1) / f.width, double(y1 - y0 + 1) / f.height);
  }
  m.border = border_total ? double(border) / double(border_total) : 0.0;
  return m;
}

inline std::string measures_row(const FrameMeasures& m) {
  char b[160];
  std::snprintf(b, sizeof b, "saturated %5.1f %%  black %5.1f %%  luminance %.3f  span %5.1f %%  border %4.1f %%",
                100 * m.saturated, 100 * m.black, m.mean_luminance, 100 * m.span, 100 * m.border);
  return b;
}

}  // namespace shadelab::testing
