// The render target: what one render produces, in memory.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab {

// A float RGB image with its depth and coverage. Row 0 is the top row; pixel
// (x, y) is stored at index y * width + x and was sampled at (x+0.5, y+0.5).
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> color;        // linear RGB, already clamped to [0,1] by the shading modes
  std::vector<float> depth;            // window depth in [0,1] (OpenGL glDepthRange(0,1)); 1 where uncovered
  std::vector<std::uint8_t> coverage;  // 1 where a surface was drawn, 0 for background

  void resize(int w, int h) {
    width = w;
    height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    color.resize(n);
    depth.resize(n);
    coverage.resize(n);
  }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
};

}  // namespace shadelab
