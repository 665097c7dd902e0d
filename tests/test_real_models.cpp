// The public models in ../shared/models: each loads, and renders in every
// mode without NaN, with some coverage. Skipped (loudly) when the folder is
// not there, so the suite passes on machines without it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "shadelab/obj_loader.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"
#include "shared_models.h"

using namespace shadelab;
namespace fs = std::filesystem;

using shadelab::testing::shared_models;

TEST(RealModels, RenderInEveryModeWithoutNaN) {
  const auto models = shared_models();
  if (models.empty()) GTEST_SKIP() << "SKIPPED: " << SHADELAB_SHARED_MODELS << " not found; real-model tests did not run";
  for (const fs::path& path : models) {
    SceneSpec spec;
    spec.model = path.string();
    RenderSettings base;
    base.width = 96, base.height = 72;
    const ResolvedScene rs = resolve_scene(spec, base, Limits{});
    for (const auto& w : rs.warnings) std::printf("  %s: %s\n", path.filename().c_str(), w.c_str());
    Renderer renderer;
    for (Shading mode : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong}) {
      RenderSettings s = rs.settings;
      s.shading = mode;
      renderer.set_settings(s);
      const Frame& f = renderer.render(rs.scene);
      std::size_t covered = 0;
      for (std::size_t i = 0; i < f.color.size(); ++i) {
        covered += f.coverage[i];
        ASSERT_TRUE(std::isfinite(f.color[i].r) && std::isfinite(f.color[i].g) && std::isfinite(f.color[i].b))
            << path << " " << shading_name(mode);
        ASSERT_GE(f.depth[i], 0.0f);
        ASSERT_LE(f.depth[i], 1.0f);
      }
      // The default camera frames the model, so a good part of the image is covered.
      EXPECT_GT(covered, f.color.size() / 50) << path << " " << shading_name(mode);
    }
  }
}
