#include "serve/png_fast.h"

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

// Deflate's bits, least significant first (Huffman codes go most
// significant bit first: fixed_codes() holds them reversed).
struct BitWriter {
  std::uint8_t* out;  // room for every byte written (the caller sizes it)
  std::uint64_t bits = 0;
  int count = 0;
  void put(std::uint32_t value, int n) {  // n <= 16
    bits |= static_cast<std::uint64_t>(value) << count;
    count += n;
    if (count >= 32) {  // four bytes at a time
      for (int k = 0; k < 4; ++k) *out++ = static_cast<std::uint8_t>(bits >> (8 * k));
      bits >>= 32;
      count -= 32;
    }
  }
  void flush() {
    for (; count > 0; count -= 8, bits >>= 8) *out++ = static_cast<std::uint8_t>(bits);
    count = 0;
  }
};

// Literal/length symbol in deflate's fixed Huffman code (RFC 1951 3.2.6),
// its bits already reversed, from a table made once.
struct FixedCode {
  std::uint32_t bits;
  int length;
};
const std::array<FixedCode, 288>& fixed_codes() {
  static const std::array<FixedCode, 288> table = [] {
    std::array<FixedCode, 288> t{};
    for (int sym = 0; sym < 288; ++sym) {
      const auto [code, n] = sym < 144   ? std::pair{0x30 + sym, 8}
                             : sym < 256 ? std::pair{0x190 + sym - 144, 9}
                             : sym < 280 ? std::pair{sym - 256, 7}
                                         : std::pair{0xC0 + sym - 280, 8};
      std::uint32_t r = 0;
      for (int k = 0; k < n; ++k) r |= ((static_cast<std::uint32_t>(code) >> k) & 1u) << (n - 1 - k);
      t[sym] = {r, n};
    }
    return t;
  }();
  return table;
}
void fixed_symbol(BitWriter& w, int sym) {
  const FixedCode& c = fixed_codes()[sym];
  w.put(c.bits, c.length);
}

// A match of `length` (3..258) at distance 1: its length symbol, extra bits, distance code 0.
void repeat_previous(BitWriter& w, int length) {
  static constexpr int kBase[] = {3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
                                  35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static constexpr int kExtra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  int k = 28;
  while (kBase[k] > length) --k;
  fixed_symbol(w, 257 + k);
  if (kExtra[k]) w.put(static_cast<std::uint32_t>(length - kBase[k]), kExtra[k]);
  w.put(0, 5);  // distance code 0 (distance 1): five zero bits, reversed or not
}

}  // namespace

std::vector<std::uint8_t> encode_png_fast(int width, int height, const std::vector<glm::vec3>& rgb) {
  if (width < 1 || height < 1 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("PNG: " + std::to_string(width) + "x" + std::to_string(height) + " does not match " +
                                std::to_string(rgb.size()) + " pixels");
  // The payload: each row filter 1 ("sub": each byte minus the byte of the
  // pixel to its left), so flat areas are runs of zeros.
  const std::size_t row = 1 + static_cast<std::size_t>(width) * 3;
  std::vector<std::uint8_t> raw(row * static_cast<std::size_t>(height));
  const float* values = &rgb[0].x;  // glm::vec3 is three packed floats
  for (int y = 0; y < height; ++y) {
    std::uint8_t* r = raw.data() + static_cast<std::size_t>(y) * row;
    const float* v = values + static_cast<std::size_t>(y) * width * 3;
    r[0] = 1;
    for (std::size_t i = 1; i < row; ++i) r[i] = byte_of(v[i - 1]);
    for (std::size_t i = row - 1; i > 3; --i) r[i] = static_cast<std::uint8_t>(r[i] - r[i - 3]);
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the payload
  for (std::size_t i = 0; i < raw.size();) {
    const std::size_t end = std::min(raw.size(), i + 5552);  // zlib's NMAX: b stays below 2^32
    for (; i + 4 <= end; i += 4) {  // four bytes a step: fewer dependent additions
      const std::uint32_t x0 = raw[i], x1 = raw[i + 1], x2 = raw[i + 2], x3 = raw[i + 3];
      b += 4 * a + 4 * x0 + 3 * x1 + 2 * x2 + x3;
      a += x0 + x1 + x2 + x3;
    }
    for (; i < end; ++i) b += (a += raw[i]);
    a %= 65521;
    b %= 65521;
  }

  // Sized once for the worst case (9 bits a byte), trimmed at the end.
  const std::size_t idat = 33;  // after the signature and IHDR
  std::vector<std::uint8_t> out(idat + 8 + 2 + raw.size() / 8 * 9 + 16 + 4 + 4 + 12);
  const std::uint8_t head[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  std::copy(std::begin(head), std::end(head), out.begin());
  put_u32(out.data() + 16, static_cast<std::uint32_t>(width));
  put_u32(out.data() + 20, static_cast<std::uint32_t>(height));
  const std::uint8_t format[] = {8, 2, 0, 0, 0};  // 8 bits, RGB, deflate, adaptive filters, no interlace
  std::copy(std::begin(format), std::end(format), out.begin() + 24);
  put_u32(out.data() + 29, crc32(out.data() + 12, 17));
  std::uint8_t* chunk = out.data() + idat;
  std::copy_n("IDAT", 4, chunk + 4);
  chunk[8] = 0x78;  // deflate, 32 KiB window
  chunk[9] = 0x01;  // no dictionary; (0x78 << 8 | 0x01) % 31 == 0
  // One block of fixed Huffman codes: literals, and runs of the previous byte.
  BitWriter w{chunk + 10};
  w.put(1, 1);  // BFINAL
  w.put(1, 2);  // BTYPE 01: fixed codes
  for (std::size_t i = 0; i < raw.size();) {
    std::size_t run = 0;
    if (i > 0)
      while (run < 258 && i + run < raw.size() && raw[i + run] == raw[i - 1]) ++run;
    if (run >= 3) {
      repeat_previous(w, static_cast<int>(run));
      i += run;
    } else {
      fixed_symbol(w, raw[i]);
      ++i;
    }
  }
  fixed_symbol(w, 256);  // end of block
  w.flush();
  std::uint8_t* z = w.out;
  put_u32(z, (b << 16) | a);
  z += 4;
  put_u32(chunk, static_cast<std::uint32_t>(z - (chunk + 8)));
  put_u32(z, crc32(chunk + 4, static_cast<std::size_t>(z - (chunk + 4))));
  z += 4;
  const std::uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  z = std::copy(std::begin(iend), std::end(iend), z);
  out.resize(static_cast<std::size_t>(z - out.data()));
  return out;
}

}  // namespace shadelab::serve
