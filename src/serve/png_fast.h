// A PNG made fast for the panels of POST /api/panels, which go over
// loopback to the page: each row filtered "sub" (a byte minus the byte one
// pixel to its left), so the panels' flat areas become runs of zeros, and
// one deflate block of fixed Huffman codes whose only matches are runs of
// the previous byte. A fraction of the instructions of stb's zlib with its
// five filters tried per row, which took most of a state's time
// (docs/serve.md, "Latency"), and three quarters of zlib's level 1 Z_RLE
// ("Why png_fast and not zlib"); about twice stb's size, a ninth of
// uncompressed (which Chromium decoded at half the speed). The pixels are
// those encode_png writes (the same rounding); the bytes are not, so
// POST /api/render keeps encode_png (identical to `shadelab render`).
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

std::vector<std::uint8_t> encode_png_fast(int width, int height, const std::vector<glm::vec3>& rgb);

}  // namespace shadelab::serve
