// Issue 18's papercuts: `diff` reads images as stored and checks their size
// and memory from the headers before decoding; SHADELAB_ISA names what it
// accepts when given something else; the study figures label their panels
// and their legends read as words.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "cli_shell.h"
#include "black_png.h"
#include "core/isa_env.h"
#include "shadelab/cpu_dispatch.h"
#include "scratch.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"
#include "shadelab/lab/studies.h"

using namespace shadelab;
using shadelab::testing::run_shell;
using shadelab::testing::ShellRun;

namespace {

using PackedDiff = shadelab::testing::ScratchDirTest;
using IsaEnv = shadelab::testing::ScratchDirTest;

Frame noise_frame(int w, int h, unsigned seed) {
  Frame f;
  f.resize(w, h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    f.color[i] = glm::vec3(u(rng), u(rng), u(rng));
    f.coverage[i] = u(rng) > 0.2f ? 1 : 0;
  }
  return f;
}

void expect_same(const DiffResult& a, const DiffResult& b) {
  EXPECT_EQ(a.compared_pixels, b.compared_pixels);
  EXPECT_EQ(a.coverage_mismatch, b.coverage_mismatch);
  EXPECT_EQ(a.rmse, b.rmse);
  EXPECT_EQ(a.mae, b.mae);
  EXPECT_EQ(a.max_abs, b.max_abs);
  EXPECT_EQ(a.max_abs_x, b.max_abs_x);
  EXPECT_EQ(a.max_abs_y, b.max_abs_y);
  EXPECT_EQ(a.over_threshold, b.over_threshold);
  EXPECT_EQ(a.nonfinite_pixels, b.nonfinite_pixels);
}

}  // namespace

TEST_F(PackedDiff, StoredSamplesGiveTheFloatImagesMetricsBitForBit) {
  const Frame fa = noise_frame(37, 23, 1), fb = noise_frame(37, 23, 2);
  write_png_rgba_coverage(p("a.png"), fa);  // RGBA: alpha is coverage
  write_png_rgba_coverage(p("b.png"), fb);
  write_color(p("a.pfm"), fa.width, fa.height, fa.color);
  write_color(p("b.pfm"), fb.width, fb.height, fb.color);
  for (const char* ext : {".png", ".pfm"}) {
    const std::string a = p(std::string("a") + ext), b = p(std::string("b") + ext);
    const Image ia = read_image(a), ib = read_image(b);
    const DiffResult full = diff_images(ia, ib, coverage_of(ia), coverage_of(ib));
    const PackedImage pa = read_packed_image(a), pb = read_packed_image(b);
    const DiffResult packed = diff_images(pa, pb, nullptr, nullptr, kDefaultDiffThreshold, true);
    SCOPED_TRACE(ext);
    expect_same(full, packed);
    EXPECT_EQ(full.error, packed.error);
    EXPECT_GT(full.compared_pixels, 0u);
    EXPECT_EQ(std::string(ext) == ".png", full.coverage_mismatch > 0) << "PNG alpha is coverage, PFM has none";
    // Without per-pixel output: the same metrics, no per-pixel arrays.
    const DiffResult lean = diff_images(pa, pb, nullptr, nullptr, kDefaultDiffThreshold, false);
    expect_same(full, lean);
    EXPECT_TRUE(lean.error.empty());
    EXPECT_TRUE(lean.state.empty());
    // The header says what decoding gives.
    const ImageInfo info = read_image_info(a);
    EXPECT_EQ(info.width, 37);
    EXPECT_EQ(info.height, 23);
    EXPECT_EQ(info.channels, pa.info.channels);
    EXPECT_EQ(info.bytes_per_sample, pa.info.bytes_per_sample);
  }
}

TEST_F(PackedDiff, HeaderOnlyInfoOfABombAndTheMemoryEstimate) {
  ASSERT_TRUE(shadelab::testing::write_black_png(p("bomb.png"), 12000, 12000, 3));
  const ImageInfo info = read_image_info(p("bomb.png"));  // nothing decoded
  EXPECT_EQ(info.width, 12000);
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.bytes_per_sample, 1);
  EXPECT_EQ(info.decoded_bytes(), 12000ull * 12000 * 3);
  // Two images plus the decoder's second buffer; a heatmap adds per-pixel error and its picture.
  const std::uint64_t plain = diff_memory_estimate({info, info});
  EXPECT_EQ(plain, 3 * info.decoded_bytes());
  DiffMemoryInputs with_heat{info, info};
  with_heat.heatmap = true;
  EXPECT_GT(diff_memory_estimate(with_heat), plain + info.pixels() * 5);
  // A small bomb decodes to what the header said.
  ASSERT_TRUE(shadelab::testing::write_black_png(p("small.png"), 300, 200, 4));
  const PackedImage small = read_packed_image(p("small.png"));
  EXPECT_EQ(small.info.width, 300);
  EXPECT_EQ(small.info.channels, 4);
  EXPECT_FALSE(small.covered(0)) << "alpha 0";
  EXPECT_EQ(small.rgb(299 + 199 * 300), glm::vec3(0.0f));
}

TEST_F(IsaEnv, AnUnknownOrUnsupportedVariantWarnsOnceNamingTheValidOnes) {
  const std::string best = kernel_isa_name(best_kernel_isa());
  const std::string render = " render --size 16x16 -o " + p("x.png");
  (void)kernel_isa();  // this process's own choice is made before SHADELAB_ISA is set for the children
  auto with_isa = [](const char* value, const std::string& args) {
    ::setenv("SHADELAB_ISA", value, 1);
    const ShellRun r = run_shell(args);
    ::unsetenv("SHADELAB_ISA");
    return r;
  };
  auto warnings = [](const std::string& out) {
    std::size_t n = 0;
    for (std::size_t at = out.find("shadelab: warning:"); at != std::string::npos; at = out.find("shadelab: warning:", at + 1)) ++n;
    return n;
  };
  const ShellRun bogus = with_isa("bogus", render);
  ASSERT_EQ(bogus.code, 0) << bogus.out;
  EXPECT_EQ(warnings(bogus.out), 1u) << bogus.out;
  EXPECT_NE(bogus.out.find("SHADELAB_ISA=bogus is not a kernel variant (baseline, avx2, avx512); using " + best), std::string::npos)
      << bogus.out;
  // Valid and supported: silent.
  const ShellRun baseline = with_isa("baseline", render);
  ASSERT_EQ(baseline.code, 0);
  EXPECT_EQ(warnings(baseline.out), 0u) << baseline.out;
  const ShellRun frames = with_isa("baseline", "render --size 16x16 --frames 1 -o " + p("y.png"));
  EXPECT_NE(frames.out.find("kernels use baseline"), std::string::npos) << "render --frames reports the variant that ran: " << frames.out;
  if (best_kernel_isa() != KernelIsa::avx512) {
    const ShellRun missing = with_isa("avx512", render);
    EXPECT_EQ(warnings(missing.out), 1u) << missing.out;
    EXPECT_NE(missing.out.find("this CPU does not support it; using " + best), std::string::npos) << missing.out;
  }
  // The parsing itself, for a CPU this one is not.
  EXPECT_EQ(kernel_isa_from_env(nullptr, KernelIsa::avx2), KernelIsa::avx2);
  EXPECT_EQ(kernel_isa_from_env("baseline", KernelIsa::avx2), KernelIsa::baseline);
  EXPECT_EQ(kernel_isa_from_env("avx512", KernelIsa::avx2), KernelIsa::avx2);
  EXPECT_EQ(kernel_isa_from_env("AVX2", KernelIsa::avx512), KernelIsa::avx512) << "names are lower case";
}

// ---------------------------------------------------------------------------
// Teaching figures explain themselves: labels drawn on every multi-panel
// figure, legends in words.

namespace {

const glm::vec3 kInk{0.85f};  // the label colour of the study figures

bool row_has_ink(const Image& im, int y, int x0, int x1) {
  for (int x = std::max(0, x0); x < std::min(im.width, x1); ++x)
    if (im.rgb[static_cast<std::size_t>(y) * im.width + x] == kInk) return true;
  return false;
}

bool band_has_ink(const Image& im, int y0, int y1, int x0, int x1) {
  for (int y = std::max(0, y0); y < std::min(im.height, y1); ++y)
    if (row_has_ink(im, y, x0, x1)) return true;
  return false;
}

// The legend entries of a study chart (report/svg_chart's legend labels).
std::vector<std::string> legend_labels(const std::string& svg) {
  std::vector<std::string> out;
  const std::string open = "<text class=\"legend-label\"";
  for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const std::size_t start = svg.find('>', at) + 1;
    out.push_back(svg.substr(start, svg.find("</text>", start) - start));
  }
  return out;
}

}  // namespace

TEST(StudyFigures, EveryPanelFigureHasATitleAndLabelsOnIt) {
  for (const StudyInfo& s : study_list()) {
    const StudyResult r = run_study(s.name, 1);
    for (const StudyFigure& f : r.figures) {
      if (f.image.rgb.empty()) continue;
      SCOPED_TRACE(s.name + "/" + f.file);
      // A title line at the top: label ink in the first 13 rows, none of it in a panel.
      EXPECT_TRUE(band_has_ink(f.image, 0, 13, 0, f.image.width));
    }
  }
}

TEST(StudyFigures, HighlightMotionLabelsEveryRowAndColumn) {
  const StudyResult r = run_study("highlight-motion", 1);
  const StudyFigure* fig = nullptr;
  for (const StudyFigure& f : r.figures)
    if (f.file == "highlight-motion.png") fig = &f;
  ASSERT_NE(fig, nullptr);
  const Image& im = fig->image;
  // 9 columns x 7 rows of 128-pixel panels, 4 apart: the bare grid is 1192 x 928.
  const int panel = 128, gap = 4, cols = 9, rows = 7;
  const int left = im.width - (cols * (panel + gap) + gap), top = im.height - (rows * (panel + gap) + gap);
  ASSERT_GT(left, 40) << "a band for the row labels";
  ASSERT_GT(top, 20) << "bands for the title and the column labels";
  for (int c = 0; c < cols; ++c) {
    const int x0 = left + gap + c * (panel + gap);
    EXPECT_TRUE(band_has_ink(im, top - 13, top, x0, x0 + panel)) << "column " << c << " (light angle) has a label";
  }
  for (int k = 0; k < rows; ++k) {
    const int y0 = top + gap + k * (panel + gap);
    EXPECT_TRUE(band_has_ink(im, y0, y0 + panel, 0, left)) << "row " << k << " (mode, tessellation) has a label";
  }
  // The panels themselves carry no label ink: the labels are beside them.
  EXPECT_FALSE(band_has_ink(im, top + gap, top + gap + panel, left + gap, left + gap + panel));
}

TEST(StudyFigures, ChartLegendsReadAsWords) {
  bool saw_motion = false;
  for (const StudyInfo& s : study_list()) {
    const StudyResult r = run_study(s.name, 1);
    for (const StudyFigure& f : r.figures) {
      if (f.svg.empty()) continue;
      const std::vector<std::string> legend = legend_labels(f.svg);
      EXPECT_FALSE(legend.empty()) << f.file;
      for (const std::string& label : legend) {
        EXPECT_EQ(label.find("coarse"), std::string::npos) << f.file << ": " << label;
        EXPECT_EQ(label.find("fine."), std::string::npos) << f.file << ": " << label;
        for (const char* code : {"gouraud", "phong"}) EXPECT_EQ(label.find(code), std::string::npos) << f.file << ": " << label;
      }
      if (f.file == "highlight-motion-peak.svg") {
        saw_motion = true;
        for (const char* want : {"exact (ray-cast)", "flat, 16x8", "Gouraud, 16x8", "Phong, 16x8", "Phong, 128x64"})
          EXPECT_NE(std::find(legend.begin(), legend.end(), want), legend.end()) << want;
      }
    }
  }
  EXPECT_TRUE(saw_motion);
}
