// The panels' pixels of POST /api/panels (rgba8.h): 8-bit RGBA, row 0 at
// the top, alpha 255, each channel rounded exactly as a PNG's (to_byte).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "serve/rgba8.h"
#include "shadelab/image_io.h"

namespace {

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

TEST(ServeRgba8, IsEachPixelsBytesRowMajorWithOpaqueAlpha) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(-0.2f, 1.2f);
  for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 1}, std::pair{1, 5}, std::pair{480, 360}}) {
    std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h);
    for (glm::vec3& p : rgb) p = {uniform(rng), uniform(rng), uniform(rng)};
    rgb[0] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.5f / 255.0f};
    const std::vector<std::uint8_t> bytes = shadelab::serve::encode_rgba8(w, h, rgb);
    ASSERT_EQ(bytes.size(), rgb.size() * 4) << w << "x" << h;
    std::size_t differing = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;  // row 0 first, left to right
        for (int c = 0; c < 3; ++c) differing += bytes[4 * i + c] != shadelab::to_byte(rgb[i][c]);
        differing += bytes[4 * i + 3] != 255;
      }
    EXPECT_EQ(differing, 0u) << w << "x" << h;
  }
  EXPECT_EQ(shadelab::serve::encode_rgba8(1, 1, {{0.0f, 1.0f, 0.5f}}), (std::vector<std::uint8_t>{0, 255, 128, 255}));
}

TEST(ServeRgba8, RefusesASizeThatIsNotThePixels) {
  EXPECT_THROW(shadelab::serve::encode_rgba8(2, 2, std::vector<glm::vec3>(3)), std::invalid_argument);
  EXPECT_THROW(shadelab::serve::encode_rgba8(0, 1, {}), std::invalid_argument);
  EXPECT_THROW(shadelab::serve::encode_rgba8(-1, -1, std::vector<glm::vec3>(1)), std::invalid_argument);
}

}  // namespace
