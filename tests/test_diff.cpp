// Image comparison: metrics against hand-computed values, coverage rules,
// NaN handling, heatmap colours, and the `shadelab diff` exit codes.
#include <dirent.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <stb/stb_image_write.h>  // declarations only: the test links Debian's libstb

#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace {

using shadelab::Coverage;
using shadelab::DiffResult;
using shadelab::Image;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Image make_image(int w, int h, std::vector<glm::vec3> rgb) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb = std::move(rgb);
  return img;
}

Image with_alpha(Image img, std::vector<std::uint8_t> alpha) {
  img.has_alpha = true;
  img.alpha_mask = std::move(alpha);
  return img;
}

DiffResult diff_all(const Image& a, const Image& b, double threshold = shadelab::kDefaultDiffThreshold) {
  return shadelab::diff_images(a, b, shadelab::coverage_of(a), shadelab::coverage_of(b), threshold);
}

glm::vec3 at(const Image& img, int x, int y) {
  return img.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + x];
}

TEST(DiffMetrics, MatchHandComputedValues) {
  const Image a = make_image(2, 2, std::vector<glm::vec3>(4, glm::vec3(0.0f)));
  const Image b = make_image(2, 2, {{0.1f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0}, {0.5f, 0.5f, 0.5f}});
  const DiffResult d = diff_all(a, b);
  // 12 channel errors: 0.1, 0.2, 0.5, 0.5, 0.5 and seven zeros.
  EXPECT_EQ(d.width, 2);
  EXPECT_EQ(d.height, 2);
  EXPECT_EQ(d.compared_pixels, 4u);
  EXPECT_EQ(d.coverage_mismatch, 0u);
  EXPECT_NEAR(d.mae, 1.8 / 12, 1e-7);
  EXPECT_NEAR(d.rmse, std::sqrt(0.8 / 12), 1e-7);
  EXPECT_NEAR(d.max_abs, 0.5, 1e-7);
  EXPECT_EQ(d.max_abs_x, 1);
  EXPECT_EQ(d.max_abs_y, 1);
  EXPECT_NEAR(d.psnr_db, 10.0 * std::log10(12.0 / 0.8), 1e-5);  // 11.7609 dB
  EXPECT_EQ(d.over_threshold, 3u);
  EXPECT_DOUBLE_EQ(d.over_threshold_fraction, 0.75);
  EXPECT_EQ(d.nonfinite_pixels, 0u);
  EXPECT_FLOAT_EQ(d.error[1], 0.2f);
}

TEST(DiffMetrics, IdenticalImagesHaveInfinitePsnr) {
  const Image a = make_image(3, 1, {{0.1f, 0.2f, 0.3f}, {1, 1, 1}, {0, 0, 0}});
  const DiffResult d = diff_all(a, a);
  EXPECT_EQ(d.rmse, 0.0);
  EXPECT_EQ(d.mae, 0.0);
  EXPECT_EQ(d.max_abs, 0.0);
  EXPECT_TRUE(std::isinf(d.psnr_db) && d.psnr_db > 0);
  EXPECT_EQ(d.over_threshold, 0u);
  EXPECT_EQ(d.max_abs_x, 0);  // first compared pixel
}

TEST(DiffMetrics, DefaultThresholdIsMoreThanOneLsb) {
  const Image a = make_image(3, 1, {{100 / 255.0f, 0, 0}, {100 / 255.0f, 0, 0}, {0, 0, 1}});
  const Image b = make_image(3, 1, {{101 / 255.0f, 0, 0}, {102 / 255.0f, 0, 0}, {0, 0, 254 / 255.0f}});
  const DiffResult d = diff_all(a, b);
  EXPECT_EQ(d.over_threshold, 1u);  // only the 2-step pixel
  EXPECT_EQ(d.max_abs_x, 1);
  EXPECT_EQ(diff_all(a, b, 0.0).over_threshold, 3u);
  EXPECT_EQ(diff_all(a, b, 0.5).over_threshold, 0u);
  EXPECT_THROW(diff_all(a, b, -1.0), shadelab::UsageError);
}

TEST(DiffMetrics, SizeMismatchNamesBothSizes) {
  const Image a = make_image(2, 2, std::vector<glm::vec3>(4));
  const Image b = make_image(3, 2, std::vector<glm::vec3>(6));
  try {
    diff_all(a, b);
    ADD_FAILURE() << "size mismatch accepted";
  } catch (const shadelab::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("2x2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3x2"), std::string::npos) << e.what();
  }
}

TEST(DiffCoverage, AlphaDecidesWhatIsCompared) {
  // Pixel 0 covered in both, 1 only in A, 2 only in B, 3 in neither. Pixels
  // 1-3 have huge errors that must not reach the metrics.
  const Image a = with_alpha(make_image(4, 1, {{0.5f, 0.5f, 0.5f}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}), {1, 1, 0, 0});
  const Image b = with_alpha(make_image(4, 1, {{0.6f, 0.5f, 0.5f}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), {1, 0, 1, 0});
  const DiffResult d = diff_all(a, b);
  EXPECT_EQ(d.compared_pixels, 1u);
  EXPECT_EQ(d.coverage_mismatch, 2u);
  EXPECT_NEAR(d.max_abs, 0.1, 1e-6);
  EXPECT_NEAR(d.mae, 0.1 / 3, 1e-6);
  EXPECT_EQ(d.state[0], shadelab::PixelState::kCompared);
  EXPECT_EQ(d.state[1], shadelab::PixelState::kMismatch);
  EXPECT_EQ(d.state[2], shadelab::PixelState::kMismatch);
  EXPECT_EQ(d.state[3], shadelab::PixelState::kUncovered);
}

TEST(DiffCoverage, MaskImagesAndDefaults) {
  const Image mask = make_image(4, 1, {{0.4f, 0.4f, 0.4f}, {0.6f, 0.6f, 0.6f}, {0, 0, 0.9f}, {0.5f, 0.5f, 0.5f}});
  EXPECT_EQ(shadelab::coverage_from_mask(mask), (Coverage{0, 1, 1, 0}));
  EXPECT_EQ(shadelab::coverage_of(mask), (Coverage{1, 1, 1, 1}));  // no alpha: all covered
  const Image a = make_image(4, 1, std::vector<glm::vec3>(4, glm::vec3(0.0f)));
  const Image b = make_image(4, 1, std::vector<glm::vec3>(4, glm::vec3(1.0f)));
  const DiffResult d = shadelab::diff_images(a, b, shadelab::coverage_from_mask(mask), Coverage{1, 1, 0, 0});
  EXPECT_EQ(d.compared_pixels, 1u);    // pixel 1
  EXPECT_EQ(d.coverage_mismatch, 2u);  // pixels 0 and 2
  EXPECT_EQ(d.max_abs_x, 1);
  EXPECT_THROW(shadelab::diff_images(a, b, Coverage{1, 1}, Coverage{1, 1, 1, 1}), shadelab::UsageError);
}

TEST(DiffNonFinite, NanAndInfAreMaximalError) {
  const Image a = make_image(4, 1, {{0, 0, 0}, {0, 0, 0}, {kInf, 0, 0}, {0.25f, 0, 0}});
  const Image b = make_image(4, 1, {{0, 0, 0}, {0, kNan, 0}, {kInf, 0, 0}, {0.5f, 0, 0}});
  const DiffResult d = diff_all(a, b, 0.9);
  EXPECT_TRUE(std::isinf(d.max_abs));
  EXPECT_EQ(d.max_abs_x, 1);  // the first non-finite pixel
  EXPECT_EQ(d.nonfinite_pixels, 2u);
  EXPECT_EQ(d.over_threshold, 2u);  // both, though the threshold is large
  EXPECT_TRUE(std::isinf(d.error[2]));
  // The finite samples still give finite metrics: 10 samples, one of 0.25.
  EXPECT_NEAR(d.mae, 0.025, 1e-9);
  EXPECT_TRUE(std::isfinite(d.rmse));
  EXPECT_TRUE(std::isfinite(d.psnr_db));
}

TEST(DiffHeatmap, RampIsBlackToWhiteAndBrightens) {
  EXPECT_EQ(shadelab::heat_color(0.0), glm::vec3(0.0f));
  EXPECT_EQ(shadelab::heat_color(-1.0), glm::vec3(0.0f));
  EXPECT_EQ(shadelab::heat_color(1.0), glm::vec3(1.0f));
  EXPECT_EQ(shadelab::heat_color(5.0), glm::vec3(1.0f));
  EXPECT_EQ(shadelab::heat_color(std::nan("")), glm::vec3(1.0f));
  const glm::vec3 low = shadelab::heat_color(0.2);
  EXPECT_GT(low.b, low.r);  // dark blue near zero
  const auto luma = [](glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; };
  for (int k = 1; k <= 100; ++k)
    EXPECT_GE(luma(shadelab::heat_color(k / 100.0)), luma(shadelab::heat_color((k - 1) / 100.0))) << k;
}

TEST(DiffHeatmap, PixelColoursScaleAndLegend) {
  const Image a = with_alpha(make_image(4, 1, std::vector<glm::vec3>(4, glm::vec3(0.0f))), {1, 1, 1, 0});
  const Image b =
      with_alpha(make_image(4, 1, {{0, 0, 0}, {0.2f, 0.2f, 0.2f}, {0, 0, 0}, {0, 0, 0}}), {1, 1, 0, 0});
  const DiffResult d = diff_all(a, b);
  EXPECT_FLOAT_EQ(static_cast<float>(shadelab::default_heatmap_scale(d)), 0.2f);

  const Image heat = shadelab::render_heatmap(d, shadelab::default_heatmap_scale(d));
  EXPECT_GT(heat.width, 4 + 20);  // room for the colour bar and labels
  EXPECT_EQ(heat.height, 64);     // small images get a legend-sized canvas
  EXPECT_EQ(at(heat, 0, 0), glm::vec3(0.0f));             // no error: black
  EXPECT_EQ(at(heat, 1, 0), glm::vec3(1.0f));             // at the scale: white
  EXPECT_EQ(at(heat, 2, 0), shadelab::kMismatchColor);    // covered in A only
  EXPECT_EQ(at(heat, 3, 0), shadelab::kUncoveredColor);   // covered in neither

  // Twice the scale: the same error is half way up the ramp.
  const Image half = shadelab::render_heatmap(d, 0.4);
  const glm::vec3 mid = shadelab::heat_color(0.5);
  EXPECT_NEAR(at(half, 1, 0).r, mid.r, 1e-5);
  EXPECT_NEAR(at(half, 1, 0).g, mid.g, 1e-5);

  // The colour bar: some column right of the image runs from white down to black.
  bool found_bar = false;
  for (int x = 4; x < heat.width && !found_bar; ++x) {
    int white_y = -1, black_y = -1;
    for (int y = 0; y < heat.height; ++y) {
      if (at(heat, x, y) == glm::vec3(1.0f) && white_y < 0) white_y = y;
      if (at(heat, x, y) == glm::vec3(0.0f)) black_y = y;
    }
    found_bar = white_y >= 0 && black_y > white_y + 40;
  }
  EXPECT_TRUE(found_bar);
  EXPECT_THROW(shadelab::render_heatmap(d, 0.0), shadelab::UsageError);
}

TEST(DiffHeatmap, DefaultScaleIgnoresNonFiniteAndZero) {
  const Image a = make_image(2, 1, {{0, 0, 0}, {0, 0, 0}});
  EXPECT_DOUBLE_EQ(shadelab::default_heatmap_scale(diff_all(a, a)), 1.0 / 255.0);
  const Image b = make_image(2, 1, {{kNan, 0, 0}, {0.25f, 0, 0}});
  EXPECT_DOUBLE_EQ(shadelab::default_heatmap_scale(diff_all(a, b)), 0.25);
}

TEST(DiffHeatmap, SideBySideLaysOutABAndHeatmap) {
  const Image a = make_image(2, 1, {{1, 0, 0}, {0, 1, 0}});
  const Image b = make_image(2, 1, {{0, 0, 1}, {1, 1, 0}});
  const Image heat = shadelab::render_heatmap(diff_all(a, b), 1.0);
  const Image s = shadelab::side_by_side(a, b, heat);
  EXPECT_EQ(s.height, heat.height);
  EXPECT_EQ(s.width, 2 + 2 + heat.width + 2 * 4);
  EXPECT_EQ(at(s, 0, 0), a.rgb[0]);
  EXPECT_EQ(at(s, 1, 0), a.rgb[1]);
  EXPECT_EQ(at(s, 6, 0), b.rgb[0]);
  EXPECT_EQ(at(s, 7, 0), b.rgb[1]);
  EXPECT_EQ(at(s, 12, 0), at(heat, 0, 0));
  EXPECT_EQ(at(s, 12 + heat.width - 1, heat.height - 1), at(heat, heat.width - 1, heat.height - 1));
}

// ---- the CLI -----------------------------------------------------------------

class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/shadelab_diff_XXXXXX";
    const char* made = ::mkdtemp(tmpl);
    ASSERT_NE(made, nullptr);
    dir_ = made;
    // 2x2: B differs from A by 0.2 in one channel of one pixel (25% over).
    const std::vector<glm::vec3> base = {{0.2f, 0.4f, 0.6f}, {0.8f, 0.8f, 0.8f}, {0, 0, 0}, {1, 1, 1}};
    std::vector<glm::vec3> changed = base;
    changed[3].g = 0.8f;
    shadelab::write_color(file("a.png"), 2, 2, base);
    shadelab::write_color(file("a2.png"), 2, 2, base);
    shadelab::write_color(file("b.png"), 2, 2, changed);
    shadelab::write_color(file("wide.png"), 3, 2, std::vector<glm::vec3>(6));
    // RGBA: alpha 0 on one pixel in each, different pixels -> 2 mismatches.
    const unsigned char rgba_a[] = {0, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0, 255, 0, 0, 0, 255};
    const unsigned char rgba_b[] = {0, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0, 255};
    ASSERT_NE(stbi_write_png(file("alpha_a.png").c_str(), 2, 2, 4, rgba_a, 8), 0);
    ASSERT_NE(stbi_write_png(file("alpha_b.png").c_str(), 2, 2, 4, rgba_b, 8), 0);
    // Mask for A: only the top row covered.
    shadelab::write_color(file("mask.png"), 2, 2, {glm::vec3(1), glm::vec3(1), glm::vec3(0), glm::vec3(0)});
    std::ofstream(file("garbage.png")) << "not a png";
  }
  void TearDown() override {
    if (DIR* d = ::opendir(dir_.c_str())) {
      while (dirent* e = ::readdir(d))
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
          ::unlink(file(e->d_name).c_str());
      ::closedir(d);
    }
    ::rmdir(dir_.c_str());
  }

  std::string file(const std::string& name) const { return dir_ + "/" + name; }

  // Runs `shadelab diff <args>` in the temp dir; returns the exit status and
  // keeps stdout in out_.
  int diff(const std::string& args) {
    const std::string cmd = "cd '" + dir_ + "' && '" SHADELAB_CLI "' diff " + args + " 2>'" + file("stderr.txt") + "'";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return -1;
    out_.clear();
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out_.append(buf, n);
    const int status = ::pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string err() const {
    std::ifstream in(file("stderr.txt"));
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  std::string dir_;
  std::string out_;
};

TEST_F(DiffCli, IdenticalPassesWithTextReport) {
  EXPECT_EQ(diff("a.png a2.png --fail 0"), 0) << err();
  EXPECT_NE(out_.find("compared_pixels: 4\n"), std::string::npos) << out_;
  EXPECT_NE(out_.find("psnr_db: inf\n"), std::string::npos) << out_;
  EXPECT_NE(out_.find("pass: true\n"), std::string::npos) << out_;
}

TEST_F(DiffCli, WithoutAGatePassIsNullAndTheExitZero) {
  // b differs from a in one of four pixels: nothing was asked, so nothing passed or failed.
  ASSERT_EQ(diff("a.png b.png --json"), 0) << err();
  const auto j = nlohmann::json::parse(out_);
  ASSERT_TRUE(j.contains("pass"));
  EXPECT_TRUE(j["pass"].is_null()) << out_;
  EXPECT_EQ(j["over_threshold"], 1);
  ASSERT_EQ(diff("a.png b.png"), 0);
  EXPECT_NE(out_.find("pass: none (no gate given)\n"), std::string::npos) << out_;
  // Any one gate makes it a boolean.
  for (const char* gate : {"--fail 0.3", "--fail-percent 30", "--max-mismatch 0"}) {
    ASSERT_EQ(diff(std::string("a.png b.png --json ") + gate), 0) << gate;
    EXPECT_EQ(nlohmann::json::parse(out_)["pass"], true) << gate;
  }
}

TEST_F(DiffCli, GatesDecideTheExitCode) {
  EXPECT_EQ(diff("a.png b.png"), 0) << err();  // no gate: pass
  EXPECT_EQ(diff("a.png b.png --fail 0.1"), 1);
  EXPECT_NE(out_.find("pass: false\n"), std::string::npos) << out_;
  EXPECT_EQ(diff("a.png b.png --fail 0.3"), 0);
  EXPECT_EQ(diff("a.png b.png --fail-percent 20"), 1);  // 25% over the threshold
  EXPECT_EQ(diff("a.png b.png --fail-percent 30"), 0);
  EXPECT_EQ(diff("a.png b.png --threshold 0.5 --fail-percent 0"), 0);
  EXPECT_EQ(diff("alpha_a.png alpha_b.png --max-mismatch 1"), 1);
  EXPECT_EQ(diff("alpha_a.png alpha_b.png --max-mismatch 2"), 0);
}

TEST_F(DiffCli, JsonReportHasTheDocumentedKeys) {
  ASSERT_EQ(diff("a.png b.png --json --fail 0.1"), 1);
  const auto j = nlohmann::json::parse(out_);
  for (const char* key : {"width", "height", "compared_pixels", "coverage_mismatch", "rmse", "mae", "max_abs",
                          "max_abs_x", "max_abs_y", "psnr_db", "threshold", "over_threshold",
                          "over_threshold_fraction", "pass"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["width"], 2);
  EXPECT_EQ(j["compared_pixels"], 4);
  EXPECT_EQ(j["over_threshold"], 1);
  EXPECT_EQ(j["max_abs_x"], 1);
  EXPECT_EQ(j["max_abs_y"], 1);
  EXPECT_NEAR(j["max_abs"].get<double>(), 0.2, 1.0 / 255);
  EXPECT_TRUE(j["psnr_db"].is_number());
  EXPECT_EQ(j["pass"], false);

  ASSERT_EQ(diff("a.png a2.png --json --fail-percent 0"), 0);
  const auto same = nlohmann::json::parse(out_);
  EXPECT_EQ(same["psnr_db"], "inf");
  EXPECT_EQ(same["pass"], true);
}

TEST_F(DiffCli, MasksOverrideAlpha) {
  ASSERT_EQ(diff("alpha_a.png alpha_b.png --json"), 0);
  EXPECT_EQ(nlohmann::json::parse(out_)["coverage_mismatch"], 2);
  // A covers the top row only; B (alpha) covers all but pixel 2 (bottom left):
  // compared 0,1; mismatch 3.
  ASSERT_EQ(diff("alpha_a.png alpha_b.png --mask-a mask.png --json"), 0);
  const auto j = nlohmann::json::parse(out_);
  EXPECT_EQ(j["compared_pixels"], 2);
  EXPECT_EQ(j["coverage_mismatch"], 1);
  EXPECT_EQ(diff("a.png b.png --mask-a wide.png"), 2);  // mask of the wrong size
}

TEST_F(DiffCli, ErrorsAreExitTwo) {
  EXPECT_EQ(diff("a.png missing.png"), 2);
  EXPECT_NE(err().find("missing.png"), std::string::npos) << err();
  EXPECT_EQ(diff("a.png wide.png"), 2);
  EXPECT_NE(err().find("2x2"), std::string::npos) << err();
  EXPECT_NE(err().find("3x2"), std::string::npos) << err();
  EXPECT_EQ(diff("a.png garbage.png"), 2);
  EXPECT_EQ(diff("a.png ."), 2);
  EXPECT_EQ(diff("a.png b.png --threshold -1"), 2);
  EXPECT_EQ(diff("a.png b.png --fail-percent 101"), 2);
  EXPECT_EQ(diff("a.png b.png --scale 0 --heatmap h.png"), 2);
  EXPECT_EQ(diff("a.png b.png --heatmap h.jpg"), 2);     // unwritable type
  EXPECT_EQ(diff("a.png b.png --heatmap nodir/h.png"), 2);  // unwritable place
  EXPECT_EQ(diff("a.png b.png --no-such-flag"), 2);
  EXPECT_EQ(diff("a.png"), 2);
}

TEST_F(DiffCli, WritesHeatmapAndSideBySide) {
  ASSERT_EQ(diff("a.png b.png --heatmap h.png --side-by-side s.png --scale 0.5"), 0) << err();
  const Image h = shadelab::read_image(file("h.png"));
  const Image s = shadelab::read_image(file("s.png"));
  EXPECT_GT(h.width, 2);
  EXPECT_EQ(h.height, 64);
  EXPECT_EQ(s.width, 2 + 2 + h.width + 8);
  EXPECT_EQ(at(h, 0, 0), glm::vec3(0.0f));  // unchanged pixel is black
  EXPECT_NE(at(h, 1, 1), glm::vec3(0.0f));  // the changed one is not
}

}  // namespace
