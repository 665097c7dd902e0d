#include "serve/png_stored.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace shadelab::serve {
namespace {

// CRC-32 of the PNG chunks (ISO 3309, polynomial 0xEDB88320), four bytes
// a step ("slicing by 4": t[k][n] is the CRC of byte n followed by k zeros).
using CrcTables = std::array<std::array<std::uint32_t, 256>, 4>;
const CrcTables& crc_tables() {
  static const CrcTables tables = [] {
    CrcTables t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][n] = c;
    }
    for (std::uint32_t n = 0; n < 256; ++n)
      for (int k = 1; k < 4; ++k) t[k][n] = t[0][t[k - 1][n] & 0xFF] ^ (t[k - 1][n] >> 8);
    return t;
  }();
  return tables;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  const CrcTables& t = crc_tables();
  std::uint32_t c = 0xFFFFFFFFu;
  std::size_t i = 0;
  for (; i + 4 <= size; i += 4) {
    c ^= static_cast<std::uint32_t>(data[i]) | static_cast<std::uint32_t>(data[i + 1]) << 8 |
         static_cast<std::uint32_t>(data[i + 2]) << 16 | static_cast<std::uint32_t>(data[i + 3]) << 24;
    c = t[3][c & 0xFF] ^ t[2][(c >> 8) & 0xFF] ^ t[1][(c >> 16) & 0xFF] ^ t[0][c >> 24];
  }
  for (; i < size; ++i) c = t[0][(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put_u32(std::uint8_t* out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out[k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}

}  // namespace

std::vector<std::uint8_t> encode_png_stored(int width, int height, const std::vector<glm::vec3>& rgb) {
  if (width < 1 || height < 1 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("PNG: " + std::to_string(width) + "x" + std::to_string(height) + " does not match " +
                                std::to_string(rgb.size()) + " pixels");
  // The zlib stream's payload: each row a filter byte (0, none) and its RGB
  // bytes, cut into deflate stored blocks of at most 65535 bytes (5 bytes of
  // header each), written in place.
  const std::size_t row = 1 + static_cast<std::size_t>(width) * 3;
  const std::size_t raw_size = row * static_cast<std::size_t>(height);
  constexpr std::size_t kBlock = 65535;
  const std::size_t blocks = (raw_size + kBlock - 1) / kBlock;
  const std::size_t zlib_size = 2 + raw_size + 5 * blocks + 4;
  const std::size_t idat = 8 + 25;  // after the signature and IHDR
  std::vector<std::uint8_t> out(idat + 12 + zlib_size + 12);

  const std::uint8_t head[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n',  // signature
                               0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  std::copy(std::begin(head), std::end(head), out.begin());
  put_u32(out.data() + 16, static_cast<std::uint32_t>(width));
  put_u32(out.data() + 20, static_cast<std::uint32_t>(height));
  const std::uint8_t format[] = {8, 2, 0, 0, 0};  // 8 bits, RGB, deflate, adaptive filters, no interlace
  std::copy(std::begin(format), std::end(format), out.begin() + 24);
  put_u32(out.data() + 29, crc32(out.data() + 12, 17));

  std::uint8_t* o = out.data() + idat;
  put_u32(o, static_cast<std::uint32_t>(zlib_size));
  std::copy_n("IDAT", 4, o + 4);
  std::uint8_t* z = o + 8;
  *z++ = 0x78;  // deflate, 32 KiB window
  *z++ = 0x01;  // no dictionary; (0x78 << 8 | 0x01) % 31 == 0
  // The rows' bytes go straight into the stored blocks; a row may straddle two.
  std::vector<std::uint8_t> line(row);
  std::size_t left_in_block = 0, written = 0;
  auto put = [&](const std::uint8_t* data, std::size_t n) {
    while (n) {
      if (left_in_block == 0) {  // a stored block's header: BFINAL, BTYPE 00, LEN, NLEN
        const std::size_t size = std::min(kBlock, raw_size - written);
        *z++ = written + size == raw_size ? 1 : 0;
        *z++ = static_cast<std::uint8_t>(size);
        *z++ = static_cast<std::uint8_t>(size >> 8);
        *z++ = static_cast<std::uint8_t>(~size);
        *z++ = static_cast<std::uint8_t>(~size >> 8);
        left_in_block = size;
      }
      const std::size_t take = std::min(n, left_in_block);
      std::copy_n(data, take, z);
      z += take, data += take, n -= take;
      left_in_block -= take, written += take;
    }
  };
  std::uint32_t a = 1, b = 0;  // Adler-32 of the payload
  const float* values = &rgb[0].x;  // glm::vec3 is three packed floats
  for (int y = 0; y < height; ++y) {
    const float* v = values + static_cast<std::size_t>(y) * width * 3;
    for (std::size_t i = 1; i < row; ++i) line[i] = byte_of(v[i - 1]);
    // At most 5552 bytes between reductions keep b below 2^32 (zlib's NMAX).
    for (std::size_t i = 0; i < row;) {
      const std::size_t end = std::min(row, i + 5552);
      for (; i + 4 <= end; i += 4) {  // four bytes a step: fewer dependent additions
        const std::uint32_t x0 = line[i], x1 = line[i + 1], x2 = line[i + 2], x3 = line[i + 3];
        b += 4 * a + 4 * x0 + 3 * x1 + 2 * x2 + x3;
        a += x0 + x1 + x2 + x3;
      }
      for (; i < end; ++i) b += (a += line[i]);
      a %= 65521;
      b %= 65521;
    }
    put(line.data(), row);
  }
  put_u32(z, (b << 16) | a);
  z += 4;
  put_u32(z, crc32(o + 4, static_cast<std::size_t>(z - (o + 4))));
  z += 4;
  const std::uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::copy(std::begin(iend), std::end(iend), z);
  return out;
}

}  // namespace shadelab::serve
