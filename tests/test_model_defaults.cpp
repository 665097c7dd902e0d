// Issue 14: a user's own OBJ model looks right with no flags. Each shared
// model (../shared/models) rendered at 400x300 with nothing but its path must
// be neither blown out nor black, fill the frame and not touch its border.
// Skipped (loudly) when the folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "image_measures.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"
#include "shared_models.h"

using namespace shadelab;
namespace fs = std::filesystem;

using shadelab::testing::shared_models;

TEST(ModelDefaults, SharedModelsLookRightWithNoFlags) {
  const auto models = shared_models();
  if (models.empty()) GTEST_SKIP() << "SKIPPED: " << SHADELAB_SHARED_MODELS << " not found; the default-look measures did not run";
  for (const fs::path& path : models) {
    SceneSpec spec;
    spec.model = path.string();
    RenderSettings base;
    base.width = 400, base.height = 300;
    const ResolvedScene rs = resolve_scene(spec, base, Limits{});
    const Frame frame = render(rs.scene, rs.settings);
    const shadelab::testing::FrameMeasures m = shadelab::testing::measure_frame(frame);
    const std::string name = path.parent_path().filename().string() + "/" + path.filename().string();
    std::printf("  %-40s %s\n", name.c_str(), shadelab::testing::measures_row(m).c_str());
    ASSERT_GT(m.covered, 0u) << name;
    EXPECT_LE(m.saturated, 0.10) << name;
    EXPECT_LE(m.black, 0.25) << name;
    // A known miss, reported rather than hidden (issue 14 stays open for it):
    // the sports car's paint is dark blue in its own file (Kd 0.01 0.1 0.3,
    // luminance 0.095 even fully lit and linear, as PNGs are written here), so
    // no faithful mapping of its colours reaches the 0.12 floor. The check
    // turns red when it starts passing, so the exception cannot outlive it.
    if (name == "sports-car/sportsCar.obj") {
      std::printf("  KNOWN MISS: %s mean luminance %.3f < 0.12 (dark paint in the file; see docs/models.md)\n",
                  name.c_str(), m.mean_luminance);
      EXPECT_LT(m.mean_luminance, 0.12) << name << " now meets the floor: remove its exception";
    } else {
      EXPECT_GE(m.mean_luminance, 0.12) << name;
    }
    EXPECT_LE(m.mean_luminance, 0.85) << name;
    EXPECT_GE(m.span, 0.65) << name;
    EXPECT_LE(m.border, 0.01) << name;
  }
}

// The textured examples the project generates (models/, each OBJ with an
// MTL beside it: gen --checker) meet the same measures with no flags.
TEST(ModelDefaults, GeneratedTexturedModelsLookRightWithNoFlags) {
  const fs::path models = fs::path(SHADELAB_SOURCE_DIR) / "models";
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".obj") continue;
    if (!fs::exists(fs::path(entry.path()).replace_extension(".mtl"))) continue;
    SceneSpec spec;
    spec.model = entry.path().string();
    RenderSettings base;
    base.width = 400, base.height = 300;
    const ResolvedScene rs = resolve_scene(spec, base, Limits{});
    EXPECT_TRUE(rs.warnings.empty()) << entry.path() << ": " << rs.warnings.front();
    bool textured = false;
    for (const Material& m : rs.scene.mesh.materials) textured |= m.map_kd != nullptr;
    EXPECT_TRUE(textured) << entry.path() << ": its MTL names a texture that did not load";
    EXPECT_EQ(rs.scene.mesh.uvs.size(), rs.scene.mesh.positions.size()) << entry.path();
    const shadelab::testing::FrameMeasures m = shadelab::testing::measure_frame(render(rs.scene, rs.settings));
    const std::string name = entry.path().filename().string();
    std::printf("  %-40s %s\n", name.c_str(), shadelab::testing::measures_row(m).c_str());
    ASSERT_GT(m.covered, 0u) << name;
    EXPECT_LE(m.saturated, 0.10) << name;
    EXPECT_LE(m.black, 0.25) << name;
    EXPECT_GE(m.mean_luminance, 0.12) << name;
    EXPECT_LE(m.mean_luminance, 0.85) << name;
    EXPECT_GE(m.span, 0.65) << name;
    EXPECT_LE(m.border, 0.01) << name;
    // The texture shows: the same scene with textures off (RenderSettings::
    // textures, as --no-textures) is a different image.
    RenderSettings untextured = rs.settings;
    untextured.textures = false;
    const Frame plain = render(rs.scene, untextured);
    EXPECT_NE(plain.color, render(rs.scene, rs.settings).color) << name << ": the checker texture changes nothing";
    ++checked;
  }
  EXPECT_GE(checked, 2) << "models/ should hold the generated textured examples (gen torus/plane --checker)";
}

// The measurements behind the two-sided default (docs/scene-format.md):
// each shared model with --two-sided off, on and auto. auto leaves at most
// 1 % more of a model's pixels black than off (a back face lit with -n can
// turn away from every light where its front faced one).
TEST(ModelDefaults, TwoSidedModesMeasured) {
  const auto models = shared_models();
  if (models.empty()) GTEST_SKIP() << "SKIPPED: " << SHADELAB_SHARED_MODELS << " not found; the two-sided measures did not run";
  for (const fs::path& path : models) {
    SceneSpec spec;
    spec.model = path.string();
    RenderSettings base;
    base.width = 400, base.height = 300;
    ResolvedScene rs = resolve_scene(spec, base, Limits{});
    const std::string name = path.parent_path().filename().string() + "/" + path.filename().string();
    double black_off = 0;
    for (TwoSided t : {TwoSided::off, TwoSided::on, TwoSided::automatic}) {
      rs.settings.two_sided = t;
      const shadelab::testing::FrameMeasures m = shadelab::testing::measure_frame(render(rs.scene, rs.settings));
      std::printf("  %-40s %-4s %s\n", name.c_str(), two_sided_name(t), shadelab::testing::measures_row(m).c_str());
      if (t == TwoSided::off) black_off = m.black;
      if (t == TwoSided::automatic) {
        EXPECT_LE(m.black, black_off + 0.01) << name;
      }
    }
  }
}
