// Writes an all-black 8-bit PNG of any size without holding its pixels: the
// zlib stream is one fixed-Huffman block of a literal 0 and then length-258
// copies at distance 1 (13 bits per 258 bytes), so a 12000x12000 RGB image is
// a 2.7 MB file that decodes to 432 MB: a decompression bomb for the tests.
#pragma once
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace shadelab::testing {

inline std::uint32_t png_crc(const std::string& type, const std::vector<std::uint8_t>& data) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xffffffffu;
  for (char ch : type) c = table[(c ^ static_cast<std::uint8_t>(ch)) & 0xff] ^ (c >> 8);
  for (std::uint8_t b : data) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

// channels: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA (alpha 0 too: all black, uncovered).
inline bool write_black_png(const std::string& path, std::uint32_t width, std::uint32_t height, int channels) {
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::uint64_t acc = 0;
  int nacc = 0;
  auto bits = [&](std::uint32_t v, int n) {  // LSB first
    acc |= static_cast<std::uint64_t>(v) << nacc;
    nacc += n;
    while (nacc >= 8) z.push_back(static_cast<std::uint8_t>(acc)), acc >>= 8, nacc -= 8;
  };
  auto huff = [&](std::uint32_t code, int n) {  // Huffman codes go most significant bit first
    std::uint32_t r = 0;
    for (int i = 0; i < n; ++i) r |= ((code >> i) & 1u) << (n - 1 - i);
    bits(r, n);
  };
  const std::uint64_t total = static_cast<std::uint64_t>(height) * (1 + static_cast<std::uint64_t>(width) * channels);
  bits(1, 1);                // final block
  bits(1, 2);                // fixed Huffman codes
  huff(0x30, 8);             // literal 0
  for (std::uint64_t k = 0; k < (total - 1) / 258; ++k) {
    huff(0xc5, 8);           // length 258 (code 285)
    huff(0, 5);              // distance 1 (code 0)
  }
  for (std::uint64_t k = 0; k < (total - 1) % 258; ++k) huff(0x30, 8);
  huff(0, 7);                // end of block (256)
  if (nacc) bits(0, 8 - nacc);
  const std::uint32_t adler = static_cast<std::uint32_t>(total % 65521) << 16 | 1u;  // a = 1, b = total (all bytes 0)
  for (int s = 24; s >= 0; s -= 8) z.push_back(static_cast<std::uint8_t>(adler >> s));

  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.put(static_cast<char>(v >> s));
  };
  auto chunk = [&](const std::string& type, const std::vector<std::uint8_t>& data) {
    u32(static_cast<std::uint32_t>(data.size()));
    out.write(type.data(), 4);
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
    u32(png_crc(type, data));
  };
  out.write("\x89PNG\r\n\x1a\n", 8);
  const std::uint8_t color_type = channels == 1 ? 0 : channels == 2 ? 4 : channels == 3 ? 2 : 6;
  std::vector<std::uint8_t> ihdr;
  for (std::uint32_t v : {width, height})
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(static_cast<std::uint8_t>(v >> s));
  for (std::uint8_t b : {std::uint8_t{8}, color_type, std::uint8_t{0}, std::uint8_t{0}, std::uint8_t{0}}) ihdr.push_back(b);
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
  return static_cast<bool>(out);
}

}  // namespace shadelab::testing
