// A PNG whose pixels are stored, not compressed: filter "none" on every row
// and deflate's stored blocks. For the panels of POST /api/panels, which go
// over loopback to the page: zlib-compressing seven 480x360 panels took most
// of a state's time on the server (docs/serve.md, "Latency"), while a few
// megabytes more cost the socket and the browser's decoder next to nothing.
// The pixels are those encode_png writes (the same to_byte rounding); the
// bytes are not, so POST /api/render keeps encode_png (identical to
// `shadelab render`).
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab::serve {

// to_byte (image_io.h) inline: round(clamp(v, 0, 1) * 255), NaN -> 0. A
// call per channel cost a third of the encoder; a test holds the two equal.
inline std::uint8_t byte_of(float v) {
  // Clamped without branches (maxss, minss; NaN fails the first test and
  // becomes 0). v * 255 is then a float in [0, 255]: + 0.5 is exact in
  // double, and truncating a non-negative number is lround's rounding.
  v = v > 0.0f ? v : 0.0f;
  v = v < 1.0f ? v : 1.0f;
  return static_cast<std::uint8_t>(static_cast<int>(static_cast<double>(v * 255.0f) + 0.5));
}

std::vector<std::uint8_t> encode_png_stored(int width, int height, const std::vector<glm::vec3>& rgb);

}  // namespace shadelab::serve
