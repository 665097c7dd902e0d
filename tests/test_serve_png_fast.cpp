// The fast PNG of POST /api/panels: a valid PNG that any decoder reads back
// to the pixels encode_png writes (flat areas, noise, runs longer than one
// match, runs across rows), checked by a PNG library and, byte for byte,
// by an inflater of its own; and byte_of rounding exactly as to_byte.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "scratch.h"
#include "serve/png_fast.h"
#include "shadelab/image_io.h"

namespace {

using ServePngFast = shadelab::testing::ScratchDirTest;

shadelab::Image decoded(const std::vector<std::uint8_t>& png, const std::string& path) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  return shadelab::read_image(path);
}

// Bit by bit, as the PNG specification's sample code: no table to share a mistake with.
std::uint32_t slow_crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(s[at + k]);
  return v;
}

// Deflate's fixed-Huffman blocks (RFC 1951 3.2.6), read bit by bit: all
// an encode_png_fast stream may hold. Stops the test on anything else.
struct Inflater {
  const std::string& in;
  std::size_t bit = 0;
  bool ok = true;
  unsigned next() {
    if (bit >= in.size() * 8) return ok = false, 0u;
    const unsigned b = (static_cast<unsigned char>(in[bit / 8]) >> (bit % 8)) & 1u;
    ++bit;
    return b;
  }
  unsigned bits(int n) {  // extra bits: least significant first
    unsigned v = 0;
    for (int k = 0; k < n; ++k) v |= next() << k;
    return v;
  }
  int symbol() {  // Huffman codes: most significant first
    unsigned c = 0;
    for (int k = 0; k < 7; ++k) c = c << 1 | next();
    if (c <= 0x17) return 256 + static_cast<int>(c);
    c = c << 1 | next();
    if (c >= 0x30 && c <= 0xBF) return static_cast<int>(c - 0x30);
    if (c >= 0xC0 && c <= 0xC7) return 280 + static_cast<int>(c - 0xC0);
    c = c << 1 | next();
    return 144 + static_cast<int>(c - 0x190);
  }
  std::string run() {
    static constexpr int kLen[] = {3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
                                   35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr int kLenExtra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    std::string out;
    for (bool last = false; !last && ok;) {
      last = next();
      const unsigned type = bits(2);
      EXPECT_EQ(type, 1u) << "fixed Huffman block";
      if (type != 1) return ok = false, out;
      for (int sym; ok && (sym = symbol()) != 256;) {
        if (sym < 256) {
          out += static_cast<char>(sym);
          continue;
        }
        EXPECT_LE(sym, 285);
        if (sym > 285) return ok = false, out;
        const int length = kLen[sym - 257] + static_cast<int>(bits(kLenExtra[sym - 257]));
        unsigned dcode = 0;
        for (int k = 0; k < 5; ++k) dcode = dcode << 1 | next();
        EXPECT_LT(dcode, 4u) << "distances of 1 to 4 only";  // (the encoder uses 1)
        const std::size_t distance = dcode + 1;
        EXPECT_LE(distance, out.size());
        if (dcode >= 4 || distance > out.size()) return ok = false, out;
        for (int k = 0; k < length; ++k) out += out[out.size() - distance];
      }
    }
    return out;
  }
};

}  // namespace

// The file itself, read without a PNG library (stb_image checks neither
// CRCs nor the Adler-32, browsers do): chunk CRCs, the zlib header, the
// deflate stream inflated here, its Adler-32, and rows of filter 1 ("sub")
// that undo to to_byte of each channel.
TEST(ServePngFastFile, ChunksStreamAndChecksumsAreRight) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-0.2f, 1.2f);
  for (auto [w, h] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{200, 150}, std::pair{480, 20}}) {
    std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h, glm::vec3(0.25f, 0.5f, 0.75f));
    // Noise in the left half of the rows, flat on the right: literals, and
    // runs that go on into the next row.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w / 2; ++x) rgb[static_cast<std::size_t>(y) * w + x] = {uniform(rng), uniform(rng), uniform(rng)};
    const std::vector<std::uint8_t> bytes = shadelab::serve::encode_png_fast(w, h, rgb);
    const std::string png(bytes.begin(), bytes.end());
    ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    std::string idat, types;
    for (std::size_t at = 8; at < png.size();) {
      const std::uint32_t n = be32(png, at);
      ASSERT_LE(at + 12 + n, png.size());
      const std::string type = png.substr(at + 4, 4);
      EXPECT_EQ(be32(png, at + 8 + n), slow_crc32(png.substr(at + 4, 4 + n))) << type << " CRC";
      if (type == "IHDR") {
        EXPECT_EQ(be32(png, at + 8), static_cast<std::uint32_t>(w));
        EXPECT_EQ(be32(png, at + 12), static_cast<std::uint32_t>(h));
        EXPECT_EQ(png.substr(at + 16, 5), std::string("\x08\x02\x00\x00\x00", 5));
      }
      if (type == "IDAT") idat += png.substr(at + 8, n);
      types += type + " ";
      at += 12 + n;
    }
    EXPECT_EQ(types, "IHDR IDAT IEND ");
    ASSERT_GE(idat.size(), 6u);
    EXPECT_EQ((static_cast<unsigned char>(idat[0]) << 8 | static_cast<unsigned char>(idat[1])) % 31, 0) << "zlib header check";
    EXPECT_EQ(idat[0] & 0x0F, 8) << "deflate";
    const std::string stream = idat.substr(2, idat.size() - 6);
    Inflater inflater{stream};
    const std::string raw = inflater.run();
    ASSERT_TRUE(inflater.ok) << w << "x" << h;
    EXPECT_EQ((inflater.bit + 7) / 8, stream.size()) << "the Adler-32 follows the block";
    std::uint32_t a = 1, b = 0;
    for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    EXPECT_EQ(be32(idat, idat.size() - 4), b << 16 | a) << "Adler-32";
    const std::size_t row = 1 + static_cast<std::size_t>(w) * 3;
    ASSERT_EQ(raw.size(), row * h);
    std::string pixels, expected;
    for (int y = 0; y < h; ++y) {
      EXPECT_EQ(raw[y * row], 1) << "filter sub";
      std::string line = raw.substr(y * row + 1, row - 1);
      for (std::size_t i = 3; i < line.size(); ++i) line[i] = static_cast<char>(line[i] + line[i - 3]);
      pixels += line;
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) expected += static_cast<char>(shadelab::to_byte(rgb[static_cast<std::size_t>(y) * w + x][c]));
    }
    EXPECT_TRUE(pixels == expected) << w << "x" << h;
  }
}

TEST(ServeByteOf, RoundsExactlyAsToByte) {
  // Around every rounding boundary (k + 0.5) / 255 by a few ulps, the ends,
  // out-of-range values, NaN and infinities, and a random sample.
  std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, 0.5f, std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                               std::numeric_limits<float>::denorm_min(), std::nextafter(1.0f, 0.0f)};
  for (int k = 0; k <= 255; ++k)
    for (float centre : {static_cast<float>((k + 0.5) / 255.0), static_cast<float>(k / 255.0)}) {
      float v = centre;
      for (int i = 0; i < 64; ++i) v = std::nextafter(v, 0.0f);
      for (int i = 0; i < 128; ++i, v = std::nextafter(v, 2.0f)) values.push_back(v);
    }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(-0.1f, 1.1f);
  for (int i = 0; i < 200000; ++i) values.push_back(uniform(rng));
  int differing = 0;
  for (float v : values)
    if (shadelab::serve::byte_of(v) != shadelab::to_byte(v)) ADD_FAILURE() << "byte_of(" << v << ") != to_byte", ++differing;
  EXPECT_EQ(differing, 0);
}

TEST_F(ServePngFast, DecodesToThePixelsOfEncodePng) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(-0.2f, 1.2f);
  // 1x1; one row; a panel's size; a tall narrow one: noise, and a flat
  // half (runs longer than one match of 258 bytes).
  for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 1}, std::pair{480, 360}, std::pair{3, 4000}}) {
    std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h, glm::vec3(0.0f));
    for (std::size_t i = 0; i < rgb.size() / 2; ++i) rgb[i] = {uniform(rng), uniform(rng), uniform(rng)};
    rgb[0] = {std::numeric_limits<float>::quiet_NaN(), 0.5f / 255.0f, 1.0f};
    const std::string tag = std::to_string(w) + "x" + std::to_string(h);
    const shadelab::Image mine = decoded(shadelab::serve::encode_png_fast(w, h, rgb), p("fast" + tag + ".png"));
    const shadelab::Image ref = decoded(shadelab::encode_png(w, h, rgb), p("stb" + tag + ".png"));
    ASSERT_EQ(mine.width, w) << tag;
    ASSERT_EQ(mine.height, h) << tag;
    EXPECT_TRUE(mine.rgb == ref.rgb) << tag;
  }
  EXPECT_THROW(shadelab::serve::encode_png_fast(2, 2, std::vector<glm::vec3>(3)), std::invalid_argument);
  EXPECT_THROW(shadelab::serve::encode_png_fast(0, 1, {}), std::invalid_argument);
}
