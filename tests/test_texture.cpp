// Texture sampling with OpenGL's conventions (shadelab/texture.h) against
// an independent computation written here, and texture files read with the
// loader's rules: bad files are clear errors, never a crash or a huge
// allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "scratch.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"
#include "shadelab/texture.h"
#include "shadelab/texture_file.h"

using namespace shadelab;

namespace {

// Texel (i, j) of a W x H test image, j counted from the bottom row.
glm::vec4 texel_value(int i, int j) { return glm::vec4(i * 0.125f, j * 0.25f, (i + j) % 2, 1.0f); }

Texture test_texture(int w, int h) {
  std::vector<glm::vec4> t;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) t.push_back(texel_value(i, j));
  return make_texture(w, h, t);
}

// GL_LINEAR with GL_REPEAT, from the GL spec's formulas in double.
glm::dvec4 reference_bilinear(int w, int h, double u, double v) {
  const double x = u * w - 0.5, y = v * h - 0.5;
  const double i0 = std::floor(x), j0 = std::floor(y), a = x - i0, b = y - j0;
  auto at = [&](double i, double j) {
    const int ii = static_cast<int>(((static_cast<long long>(i) % w) + w) % w);
    const int jj = static_cast<int>(((static_cast<long long>(j) % h) + h) % h);
    return glm::dvec4(texel_value(ii, jj));
  };
  return (1 - a) * (1 - b) * at(i0, j0) + a * (1 - b) * at(i0 + 1, j0) + (1 - a) * b * at(i0, j0 + 1) +
         a * b * at(i0 + 1, j0 + 1);
}

void expect_near4(glm::vec4 a, glm::dvec4 b, double tol, const std::string& what) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " channel " << k;
}

}  // namespace

TEST(Texture, TexelCentersReturnTheTexelExactly) {
  const Texture t = test_texture(8, 4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 8; ++i) {
      const glm::vec4 c = sample_texture(t, glm::vec2((i + 0.5f) / 8.0f, (j + 0.5f) / 4.0f), 0.0f);
      EXPECT_EQ(c, texel_value(i, j)) << i << "," << j;
    }
}

TEST(Texture, BilinearWithRepeatMatchesTheSpecFormula) {
  const Texture t = test_texture(8, 4);
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f);
  for (int k = 0; k < 2000; ++k) {
    const float u = coord(rng), v = coord(rng);
    expect_near4(sample_texture(t, glm::vec2(u, v), -1.0f), reference_bilinear(8, 4, u, v), 2e-5,
                 "uv " + std::to_string(u) + "," + std::to_string(v));
  }
  // Repeat: a whole period away is the same point.
  EXPECT_EQ(sample_texture(t, glm::vec2(0.3125f, 0.625f), 0.0f), sample_texture(t, glm::vec2(2.3125f, -1.375f), 0.0f));
}

TEST(Texture, MipChainAndTrilinear) {
  const Texture t = test_texture(8, 4);
  ASSERT_EQ(t.levels.size(), 4u);  // 8x4, 4x2, 2x1, 1x1
  EXPECT_EQ(t.levels[1].width, 4);
  EXPECT_EQ(t.levels[1].height, 2);
  EXPECT_EQ(t.levels[3].width, 1);
  // Level 1 texel (1, 0) is the mean of level 0's (2..3, 0..1).
  glm::dvec4 mean(0.0);
  for (int j = 0; j < 2; ++j)
    for (int i = 2; i < 4; ++i) mean += glm::dvec4(texel_value(i, j)) / 4.0;
  expect_near4(t.levels[1].at(1, 0), mean, 1e-6, "level 1");
  // The last level is the image's mean.
  glm::dvec4 all(0.0);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 8; ++i) all += glm::dvec4(texel_value(i, j)) / 32.0;
  expect_near4(t.levels.back().at(0, 0), all, 1e-6, "1x1");
  // Trilinear: lod 1.25 is 3/4 of level 1 and 1/4 of level 2 at the same uv.
  const glm::vec2 uv(0.4f, 0.7f);
  const glm::dvec4 want = 0.75 * glm::dvec4(sample_bilinear(t.levels[1], uv)) + 0.25 * glm::dvec4(sample_bilinear(t.levels[2], uv));
  expect_near4(sample_texture(t, uv, 1.25f), want, 1e-6, "trilinear");
  // lod from derivatives: one texel per pixel is lod 0; four texels, lod 2.
  EXPECT_NEAR(texture_lod(t, glm::vec2(1.0f / 8, 0), glm::vec2(0, 1.0f / 4)), 0.0f, 1e-6f);
  EXPECT_NEAR(texture_lod(t, glm::vec2(4.0f / 8, 0), glm::vec2(0, 1.0f / 4)), 2.0f, 1e-6f);
}

class TextureFile : public shadelab::testing::ScratchDirTest {};

TEST_F(TextureFile, RowsAreFlippedSoVZeroIsTheBottomRow) {
  // A 2x2 PNG: top row red, green; bottom row blue, white (file order: top first).
  write_color(p("t.png"), 2, 2, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}});
  const Texture t = load_texture_file(p("t.png"), Limits{});
  ASSERT_EQ(t.levels[0].width, 2);
  EXPECT_EQ(t.levels[0].at(0, 0), glm::vec4(0, 0, 1, 1));  // bottom left: blue
  EXPECT_EQ(t.levels[0].at(1, 1), glm::vec4(0, 1, 0, 1));  // top right: green
  EXPECT_EQ(sample_texture(t, glm::vec2(0.25f, 0.75f), 0.0f), glm::vec4(1, 0, 0, 1));  // top left: red
}

TEST_F(TextureFile, BadFilesAreClearErrors) {
  write_color(p("good.png"), 4, 4, std::vector<glm::vec3>(16, glm::vec3(0.5f)));
  const std::string good = shadelab::testing::read_file(p("good.png"));
  std::ofstream(p("empty.png")).close();
  std::ofstream(p("text.png")) << "not an image at all";
  std::ofstream(p("truncated.png"), std::ios::binary) << good.substr(0, 40);
  // A PNG header that claims 17000 x 1 pixels: refused from the header, before decoding.
  std::string huge = good.substr(0, 33);
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) huge[at + k] = static_cast<char>((v >> (24 - 8 * k)) & 0xff);
  };
  put32(16, 17000), put32(20, 1);
  std::ofstream(p("huge.png"), std::ios::binary) << huge;
  std::filesystem::create_directory(p("dir.png"));
  const std::pair<std::string, std::string> cases[] = {
      {"missing.png", "cannot open texture"}, {"dir.png", "not a regular file"},
      {"empty.png", "empty"},                 {"text.png", "not a PNG or JPEG"},
      {"truncated.png", "cannot be decoded"}, {"huge.png", "over the limit of 16384 per side"}};
  for (const auto& [name, message] : cases) {
    try {
      load_texture_file(p(name), Limits{});
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  Limits small;
  small.max_image_side = 2;
  EXPECT_THROW(load_texture_file(p("good.png"), small), InputError);
  small = Limits{};
  small.max_file_bytes = 10;
  EXPECT_THROW(load_texture_file(p("good.png"), small), InputError);
}
