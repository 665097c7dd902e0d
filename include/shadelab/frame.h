// The render target: what one render produces, in memory.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab {

// Frame::primitive where no surface was drawn.
inline constexpr std::uint32_t kNoPrimitive = 0xffffffffu;

// A float RGB image with its depth and coverage. Row 0 is the top row; pixel
// (x, y) is stored at index y * width + x and was sampled at (x+0.5, y+0.5).
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> color;        // linear RGB, already clamped to [0,1] by the shading modes
  std::vector<float> depth;            // window depth in [0,1] (OpenGL glDepthRange(0,1)); 1 where uncovered
  std::vector<std::uint8_t> coverage;  // 1 where a surface was drawn, 0 for background
  // Per-pixel outputs, filled only when RenderSettings::outputs asks for
  // them (empty otherwise; resize() leaves them alone):
  //   primitive  index into Mesh::triangles of the front-most input triangle
  //              (clipped pieces report their input triangle); kNoPrimitive
  //              for background
  //   normal     the unit world-space normal the shading mode used there:
  //              Phong the renormalized interpolated normal, flat the face
  //              normal, Gouraud the renormalized interpolated vertex normal
  //              (Gouraud lights the vertices, not the pixel: this is the
  //              normal its vertices were lit with, interpolated as Phong
  //              would); two-sided back faces flipped; (0,0,0) for background
  //              and mask mode
  std::vector<std::uint32_t> primitive;
  std::vector<glm::vec3> normal;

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
