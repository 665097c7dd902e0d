#include "serve/png_stored.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace shadelab::serve {
namespace {

// CRC-32 of the PNG chunks (ISO 3309, polynomial 0xEDB88320).
const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  return table;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  const auto& t = crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = t[(c ^ data[i]) & 0xFF] ^ (c >> 8);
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
  std::uint32_t a = 1, b = 0;  // Adler-32 of the payload
  std::size_t left_in_block = 0, written = 0, since_reduce = 0;
  auto put = [&](std::uint8_t v) {
    if (left_in_block == 0) {  // a stored block's header: BFINAL, BTYPE 00, LEN, NLEN
      const std::size_t n = std::min(kBlock, raw_size - written);
      *z++ = written + n == raw_size ? 1 : 0;
      *z++ = static_cast<std::uint8_t>(n);
      *z++ = static_cast<std::uint8_t>(n >> 8);
      *z++ = static_cast<std::uint8_t>(~n);
      *z++ = static_cast<std::uint8_t>(~n >> 8);
      left_in_block = n;
    }
    *z++ = v;
    --left_in_block;
    ++written;
    b += (a += v);
    if (++since_reduce == 5552) {  // zlib's NMAX: b stays below 2^32
      a %= 65521;
      b %= 65521;
      since_reduce = 0;
    }
  };
  for (int y = 0; y < height; ++y) {
    put(0);
    const glm::vec3* px = rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x = 0; x < width; ++x) {
      put(byte_of(px[x].r));
      put(byte_of(px[x].g));
      put(byte_of(px[x].b));
    }
  }
  a %= 65521;
  b %= 65521;
  put_u32(z, (b << 16) | a);
  z += 4;
  put_u32(z, crc32(o + 4, static_cast<std::size_t>(z - (o + 4))));
  z += 4;
  const std::uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::copy(std::begin(iend), std::end(iend), z);
  return out;
}

}  // namespace shadelab::serve
