// The panels' pixels as POST /api/panels sends them: 8-bit RGBA, row 0 at
// the top, alpha 255, width * height * 4 bytes, each channel rounded as a
// PNG's (round(clamp(v, 0, 1) * 255)). The page copies them into a canvas
// as they are (ImageData, putImageData): no encoding here, no decoding
// there (docs/serve.md, "Latency").
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab::serve {

// to_byte (image_io.h) inline: round(clamp(v, 0, 1) * 255), NaN -> 0. A
// call per channel would cost more than the rest of the conversion; a test
// holds the two equal.
inline std::uint8_t byte_of(float v) {
  // Clamped without branches (maxss, minss; NaN fails the first test and
  // becomes 0). v * 255 is then a float in [0, 255]: + 0.5 is exact in
  // double, and truncating a non-negative number is lround's rounding.
  v = v > 0.0f ? v : 0.0f;
  v = v < 1.0f ? v : 1.0f;
  return static_cast<std::uint8_t>(static_cast<int>(static_cast<double>(v * 255.0f) + 0.5));
}

// Throws std::invalid_argument when rgb does not hold width * height pixels.
std::vector<std::uint8_t> encode_rgba8(int width, int height, const std::vector<glm::vec3>& rgb);

}  // namespace shadelab::serve
