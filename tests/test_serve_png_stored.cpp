// The stored (uncompressed) PNG of POST /api/panels: a valid PNG that any
// decoder reads back to the pixels encode_png writes, at every size
// (deflate's stored blocks hold 65535 bytes: large images span many), and
// byte_of rounding exactly as to_byte.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "scratch.h"
#include "serve/png_stored.h"
#include "shadelab/image_io.h"

namespace {

using ServePngStored = shadelab::testing::ScratchDirTest;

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

}  // namespace

// The file itself, read without a PNG library (stb_image checks neither
// CRCs nor the Adler-32, browsers do): chunk CRCs, the zlib header, every
// stored block's LEN and NLEN, the Adler-32, and rows of filter 0 followed
// by to_byte of each channel.
TEST(ServePngStoredFile, ChunksBlocksAndChecksumsAreRight) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-0.2f, 1.2f);
  for (auto [w, h] : {std::pair{1, 1}, std::pair{1456, 15}, std::pair{1456, 16}, std::pair{200, 150}}) {
    std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h);
    for (glm::vec3& c : rgb) c = {uniform(rng), uniform(rng), uniform(rng)};
    const std::vector<std::uint8_t> bytes = shadelab::serve::encode_png_stored(w, h, rgb);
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
    std::string raw;
    std::size_t at = 2;
    for (bool last = false; !last;) {
      ASSERT_LE(at + 5, idat.size());
      const unsigned char flags = static_cast<unsigned char>(idat[at]);
      last = flags & 1;
      EXPECT_EQ(flags >> 1, 0) << "stored block";
      const unsigned len = static_cast<unsigned char>(idat[at + 1]) | static_cast<unsigned char>(idat[at + 2]) << 8;
      const unsigned nlen = static_cast<unsigned char>(idat[at + 3]) | static_cast<unsigned char>(idat[at + 4]) << 8;
      EXPECT_EQ(len ^ 0xFFFFu, nlen);
      raw += idat.substr(at + 5, len);
      at += 5 + len;
    }
    ASSERT_EQ(at + 4, idat.size()) << "the Adler-32 ends the stream";
    std::uint32_t a = 1, b = 0;
    for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    EXPECT_EQ(be32(idat, at), b << 16 | a) << "Adler-32";
    std::string expected;
    for (int y = 0; y < h; ++y) {
      expected += '\0';
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) expected += static_cast<char>(shadelab::to_byte(rgb[static_cast<std::size_t>(y) * w + x][c]));
    }
    EXPECT_TRUE(raw == expected) << w << "x" << h;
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

TEST_F(ServePngStored, DecodesToThePixelsOfEncodePng) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(-0.2f, 1.2f);
  // 1x1; one row; rows that fill one stored block exactly (15 rows of
  // 1 + 3 * 1456 bytes are 65535); several blocks; a tall narrow one.
  for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 1}, std::pair{1456, 15}, std::pair{480, 360}, std::pair{3, 4000}}) {
    std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h);
    for (glm::vec3& c : rgb) c = {uniform(rng), uniform(rng), uniform(rng)};
    rgb[0] = {std::numeric_limits<float>::quiet_NaN(), 0.5f / 255.0f, 1.0f};
    const std::string tag = std::to_string(w) + "x" + std::to_string(h);
    const shadelab::Image mine = decoded(shadelab::serve::encode_png_stored(w, h, rgb), p("stored" + tag + ".png"));
    const shadelab::Image ref = decoded(shadelab::encode_png(w, h, rgb), p("stb" + tag + ".png"));
    ASSERT_EQ(mine.width, w) << tag;
    ASSERT_EQ(mine.height, h) << tag;
    EXPECT_TRUE(mine.rgb == ref.rgb) << tag;
  }
  EXPECT_THROW(shadelab::serve::encode_png_stored(2, 2, std::vector<glm::vec3>(3)), std::invalid_argument);
  EXPECT_THROW(shadelab::serve::encode_png_stored(0, 1, {}), std::invalid_argument);
}
