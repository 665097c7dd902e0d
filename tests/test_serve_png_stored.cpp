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

}  // namespace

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
