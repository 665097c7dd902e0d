// Screen-space conventions shared by the pipeline stages.
//
// Window coordinates: x to the right, y DOWN (row 0 is the top), pixel (x, y)
// sampled at its center (x + 0.5, y + 0.5). Positions are snapped to 24.8
// fixed point (8 sub-pixel bits), so a pixel center is at 256 x + 128.
// Window depth is OpenGL's glDepthRange(0, 1): z_w = (z_ndc + 1) / 2.
#pragma once
#include <cstdint>

namespace shadelab {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int32_t kSubpixel = 1 << kSubpixelBits;  // 256 steps per pixel
inline constexpr std::int32_t kHalfPixel = kSubpixel / 2;
inline constexpr int kMaxImageSide = 32768;
// Triangles may extend this many pixels beyond each image edge before they are
// clipped geometrically; fixed-point coordinates then stay within +-2^24.
inline constexpr float kGuardBandPixels = 8192.0f;

struct Viewport {
  int width = 0, height = 0;
  float guard_x = 1.0f, guard_y = 1.0f;  // guard band as multiples of w in clip space

  Viewport(int w, int h)
      : width(w),
        height(h),
        guard_x(1.0f + 2.0f * kGuardBandPixels / static_cast<float>(w)),
        guard_y(1.0f + 2.0f * kGuardBandPixels / static_cast<float>(h)) {}
};

// Outcode bits of a clip-space vertex.
enum Outcode : std::uint8_t {
  kLeft = 1, kRight = 2, kBottom = 4, kTop = 8,  // outside the view frustum (for trivial rejection)
  kNear = 16, kFar = 32,                         // outside near/far: must be clipped
  kGuard = 64,                                   // outside the guard band: must be clipped
  kInvalid = 128,                                // NaN or infinite coordinates: the triangle is dropped
};
inline constexpr std::uint8_t kFrustumBits = kLeft | kRight | kBottom | kTop | kNear | kFar;
inline constexpr std::uint8_t kClipBits = kNear | kFar | kGuard;

}  // namespace shadelab
