// The stability studies: each study's expected behaviour, asserted on the
// numbers `shadelab study` reports (bounds, not exact floats), plus the
// command's outputs and exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli_shell.h"
#include "shadelab/error.h"
#include "shadelab/lab/studies.h"

using namespace shadelab;
namespace fs = std::filesystem;

using shadelab::testing::run_shell;
using shadelab::testing::ShellRun;

namespace {

// Each study runs once per test binary; the tests read its numbers.
const StudyResult& study(const std::string& name) {
  static std::map<std::string, StudyResult> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, run_study(name, 1)).first;  // one thread: small frames, and no OpenMP spinning on a busy machine
  return it->second;
}

double m(const std::string& name, const std::string& key) { return study(name).metric(key); }

}  // namespace

TEST(Study, UnknownNameIsAUsageError) { EXPECT_THROW(run_study("no-such-study"), UsageError); }

TEST(Study, EveryStudyIsFiniteAndMakesItsOutputs) {
  for (const StudyInfo& s : study_list()) {
    const StudyResult& r = study(s.name);
    EXPECT_EQ(r.metric("nonfinite_pixels"), 0) << s.name;
    for (const auto& [key, value] : r.metrics)
      if (key.find("centroid") == std::string::npos && key.find("fraction") == std::string::npos) {
        EXPECT_TRUE(std::isfinite(value)) << s.name << " " << key;
      }
    EXPECT_FALSE(r.figures.empty()) << s.name;
    EXPECT_FALSE(r.rows.empty()) << s.name;
    for (const auto& row : r.rows) ASSERT_EQ(row.size(), r.columns.size()) << s.name;
  }
}

TEST(Study, HighlightMotionPhongStaysWhileGouraudPops) {
  const std::string s = "highlight-motion";
  EXPECT_LT(m(s, "truth.peak_range"), 0.01);
  // Coarse sphere: Phong's peak barely moves and its centroid follows the
  // truth within a pixel; Gouraud's and flat's peak jumps between frames.
  EXPECT_LT(m(s, "coarse.phong.peak_range"), 0.02);
  EXPECT_LT(m(s, "coarse.phong.centroid_rms_px"), 1.0);
  EXPECT_GT(m(s, "coarse.gouraud.peak_range"), 0.3);
  EXPECT_GT(m(s, "coarse.gouraud.centroid_rms_px"), 3.0);
  EXPECT_GT(m(s, "coarse.gouraud.peak_range"), 10 * m(s, "coarse.phong.peak_range"));
  EXPECT_GT(m(s, "coarse.flat.peak_error_max"), 0.5);  // flat loses the highlight altogether
  // Fine sphere: the error falls for every mode, Phong's to almost nothing.
  for (const char* mode : {"flat", "gouraud", "phong"})
    EXPECT_LT(m(s, std::string("fine.") + mode + ".peak_error_max"), m(s, std::string("coarse.") + mode + ".peak_error_max")) << mode;
  EXPECT_LT(m(s, "fine.phong.peak_error_max"), 0.01);
  EXPECT_LT(m(s, "fine.gouraud.centroid_rms_px"), 0.5);
}

TEST(Study, TriangulationChangesGouraudMuchMoreThanPhong) {
  const std::string s = "triangulation";
  for (const char* mode : {"flat", "gouraud", "phong"}) EXPECT_EQ(m(s, std::string("subdiv4.") + mode + ".coverage_mismatch"), 0);
  EXPECT_GT(m(s, "subdiv4.gouraud.rmse"), 0.01);
  EXPECT_GT(m(s, "subdiv4.gouraud.rmse"), 5 * m(s, "subdiv4.phong.rmse"));
  EXPECT_GT(m(s, "subdiv4.gouraud.max_abs"), 5 * m(s, "subdiv4.phong.max_abs"));
  EXPECT_LT(m(s, "subdiv4.phong.max_abs"), 0.05);
}

TEST(Study, MachBandKinksSitOnProjectedEdges) {
  const std::string s = "mach-bands";
  ASSERT_GE(m(s, "creases_analysed"), 3);
  EXPECT_LT(m(s, "exact.max_second_difference"), 2e-3);  // the truth is smooth
  for (const char* mode : {"flat", "gouraud"}) {
    const std::string k = mode;
    EXPECT_GE(m(s, k + ".kinks"), m(s, "creases_analysed")) << mode;
    EXPECT_EQ(m(s, k + ".kinks_at_edges"), m(s, k + ".kinks")) << mode;  // every kink is at an edge
    EXPECT_EQ(m(s, k + ".creases_with_kink_fraction"), 1.0) << mode;   // and every crease has one
    EXPECT_LT(m(s, k + ".max_second_difference_off_edges"), 1e-4) << mode;
  }
  EXPECT_GT(m(s, "flat.max_second_difference"), 10 * m(s, "gouraud.max_second_difference"));  // a step, not a kink
  // Phong's normal is only continuous too, so kinks remain, weaker and rarer than Gouraud's.
  EXPECT_GT(m(s, "gouraud.mean_kink_at_creases"), 1.5 * m(s, "phong.mean_kink_at_creases"));
  EXPECT_LT(m(s, "phong.creases_with_kink_fraction"), 1.0);
}

TEST(Study, NormalLengthShrinksToCosHalfAngleWithoutRenormalization) {
  const std::string s = "normal-length";
  EXPECT_LT(m(s, "triangle.weight_sum_error_max"), 1e-5);
  EXPECT_NEAR(m(s, "edge.midpoint_length"), std::sqrt(0.5), 0.003);
  EXPECT_NEAR(m(s, "triangle.min_length"), 1 / std::sqrt(3.0), 0.003);
  for (int level : {16, 32, 64}) {
    const std::string k = "sphere" + std::to_string(level);
    EXPECT_GT(m(s, k + ".raw.rmse"), 3 * m(s, k + ".renormalized.rmse")) << level;
  }
  EXPECT_LT(m(s, "sphere64.raw.rmse"), m(s, "sphere16.raw.rmse") / 4);  // second order in the facet size
}

TEST(Study, GrazingSpecularIsExactlyZeroWhereTheLightIsBehind) {
  const std::string s = "grazing";
  EXPECT_EQ(m(s, "terminator.max_specular_nl_le_0"), 0.0);
  EXPECT_EQ(m(s, "terminator.diffuse_at_0"), 0.0);
  EXPECT_EQ(m(s, "backlit_plane.max_specular"), 0.0);
  EXPECT_EQ(m(s, "terminator_sphere.exact.max_specular_beyond"), 0.0);
  // Blinn-Phong's specular is cut off at n.l = 0: just above it, it is not small.
  EXPECT_GT(m(s, "terminator.specular_jump_m1"), 0.5);
  EXPECT_GT(m(s, "terminator.specular_jump_m10"), m(s, "terminator.specular_jump_m40"));
  // Interpolation moves the terminator: the mesh modes leak specular past it, Phong the least.
  EXPECT_GT(m(s, "terminator_sphere.gouraud.leak_pixels"), m(s, "terminator_sphere.phong.leak_pixels"));
}

TEST(Study, GrazingBackFacesLightOnSurfaceAndShininessSweep) {
  const std::string s = "grazing";
  // One-sided lighting: the back face shows the front's shading ...
  EXPECT_EQ(m(s, "back_face.front_minus_back_max"), 0.0);
  EXPECT_GT(m(s, "back_face.back_seen_light_on_front"), 0.5);
  // ... and lit from the side we see, it is ambient only (k_a I_a = 0.1).
  EXPECT_NEAR(m(s, "back_face.back_seen_light_on_back"), 0.1, 1e-6);
  EXPECT_LT(m(s, "light_on_surface.max_deviation_from_ambient"), 1e-6);
  EXPECT_EQ(m(s, "light_at_vertex.nonfinite_pixels"), 0);
  // Shininess: 0^0 = 1 at m = 0, continuous into m > 0, never rising with m.
  EXPECT_GT(m(s, "shininess.m0.phong_mean"), 0.5);
  EXPECT_LT(std::abs(m(s, "shininess.m0_minus_m1e-4_mean")), 1e-3);
  EXPECT_LE(m(s, "shininess.max_mean_rise"), 1e-6);
  EXPECT_GT(m(s, "shininess.m1e4.exact_peak"), 0.0);
}

TEST(Study, AffineInterpolationIsWorseThanPerspectiveCorrect) {
  const std::string s = "perspective";
  for (const char* level : {"subdiv1", "subdiv8"}) {
    const std::string k = std::string(level) + ".phong";
    EXPECT_LT(m(s, k + ".correct_rmse"), 1e-3) << level;  // Phong is exact on a plane
    EXPECT_GT(m(s, k + ".affine_rmse"), 0.05) << level;
    EXPECT_GT(m(s, k + ".affine_vs_correct_max"), 0.3) << level;
    EXPECT_EQ(m(s, std::string(level) + ".flat.affine_vs_correct_max"), 0.0) << level;  // nothing to interpolate
    EXPECT_GT(m(s, std::string(level) + ".gouraud.affine_vs_correct_max"), 0.0) << level;
  }
  EXPECT_LT(m(s, "subdiv8.phong.affine_rmse"), m(s, "subdiv1.phong.affine_rmse"));  // smaller triangles, smaller error
}

// ---- the command ------------------------------------------------------------

TEST(StudyCli, ListAndUsageErrors) {
  const ShellRun list = run_shell("study --list");
  EXPECT_EQ(list.code, 0);
  for (const StudyInfo& s : study_list()) EXPECT_NE(list.out.find(s.name), std::string::npos) << s.name;
  const ShellRun typo = run_shell("study grazeing --out /tmp");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.out.find("did you mean grazing"), std::string::npos) << typo.out;
  EXPECT_EQ(run_shell("study").code, 2);
}

TEST(StudyCli, WritesJsonCsvAndFigures) {
  const fs::path dir = fs::temp_directory_path() / ("shadelab_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ShellRun r = run_shell("study normal-length --threads 1 --out " + (dir / "sub").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "sub" / "normal-length.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["study"], "normal-length");
  EXPECT_NEAR(j["metrics"]["edge.midpoint_length"].get<double>(), std::sqrt(0.5), 0.003);
  EXPECT_TRUE(fs::file_size(dir / "sub" / "normal-length.csv") > 100);
  for (const auto& f : j["figures"]) EXPECT_TRUE(fs::exists(dir / "sub" / f.get<std::string>())) << f;
  fs::remove_all(dir);
}
