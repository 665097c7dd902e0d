// Illumination models from shared objects: load_illumination_plugin and the
// CLI's global --plugin flag, with the example's Minnaert plugin and two
// that must be refused (another shadelab version; not a plugin at all).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_shell.h"
#include "registered_models.h"
#include "scratch.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/limits.h"
#include "shadelab/scene_file.h"

using namespace shadelab;
using shadelab::testing::run_shell;

namespace {

std::string load_error(const char* path) {
  try {
    load_illumination_plugin(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string tmp_png(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("shadelab-plugin-") + name + ".png")).string();
}

}  // namespace

TEST(Plugins, ExampleRegistersMinnaertWithItsParameter) {
  shadelab::testing::models_under_test();  // loads the plugin once
  const IlluminationModel* m = find_illumination_model("minnaert");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->info.origin, SHADELAB_TEST_PLUGIN);
  ASSERT_EQ(m->info.params.size(), 1u);
  EXPECT_EQ(m->info.params[0].name, "k");
  EXPECT_EQ(m->info.params[0].default_value, 1.5f);
  EXPECT_NE(load_error(SHADELAB_TEST_PLUGIN).find("this plugin is already loaded"), std::string::npos);
  // A copy is another file to the loader, but its model's name is taken.
  const auto copy = std::filesystem::temp_directory_path() / "shadelab-minnaert-copy.so";
  std::filesystem::copy_file(SHADELAB_TEST_PLUGIN, copy, std::filesystem::copy_options::overwrite_existing);
  EXPECT_NE(load_error(copy.c_str()).find("registers the illumination model 'minnaert', but that name is already taken"),
            std::string::npos);
  std::filesystem::remove(copy);
}

TEST(Plugins, AnotherVersionIsRefusedAndRegistersNothing) {
  const std::string e = load_error(SHADELAB_TEST_PLUGIN_OTHER_VERSION);
  EXPECT_NE(e.find("built against shadelab 0.0.0-other, but this is shadelab " SHADELAB_VERSION), std::string::npos) << e;
  EXPECT_FALSE(has_illumination_model("other-version"));
}

TEST(Plugins, NotAPluginAndMissingFilesAreRefused) {
  EXPECT_NE(load_error(SHADELAB_TEST_NOT_A_PLUGIN).find("not a shadelab plugin"), std::string::npos);
  EXPECT_NE(load_error("/nonexistent/libnothing.so").find("cannot load plugin"), std::string::npos);
}

TEST(Plugins, CliRendersWithAPluginModelAndItsParameter) {
  const std::string plugin = std::string("--plugin ") + SHADELAB_TEST_PLUGIN;
  const std::string out = tmp_png("minnaert");
  auto r = run_shell(plugin + " render --lighting minnaert --param k=1.8 --size 32x24 -o " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove(out);
  r = run_shell(plugin + " models");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("minnaert  [" SHADELAB_TEST_PLUGIN "]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--param k=1.5  range [1, 4]"), std::string::npos) << r.out;
}

TEST(Plugins, CliNeverLoadsAPluginImplicitly) {
  const auto r = run_shell("render --lighting minnaert --size 16x16 -o " + tmp_png("implicit"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown --lighting 'minnaert'"), std::string::npos) << r.out;
}

TEST(Plugins, CliRefusesAnotherVersionWithExitCode3) {
  const auto r = run_shell(std::string("--plugin ") + SHADELAB_TEST_PLUGIN_OTHER_VERSION + " models");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("built against shadelab 0.0.0-other"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rebuild the plugin"), std::string::npos) << r.out;
}

TEST(Plugins, CliPluginAfterTheSubcommandIsAnUnknownFlag) {
  const auto r = run_shell(std::string("models --plugin ") + SHADELAB_TEST_PLUGIN);
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(Params, CliUnknownParameterIsAUsageErrorWithASuggestion) {
  auto r = run_shell("render --lighting cook-torrance --param rougness=0.3 --size 16x16 -o " + tmp_png("p1"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("has no parameter 'rougness'; did you mean 'roughness'?"), std::string::npos) << r.out;
  r = run_shell("render --param roughness=0.3 --size 16x16 -o " + tmp_png("p2"));  // blinn-phong has none
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("(it has none)"), std::string::npos) << r.out;
}

TEST(Params, CliOutOfRangeNamesTheParameterAndRange) {
  auto r = run_shell("render --lighting oren-nayar --param sigma=2 --size 16x16 -o " + tmp_png("p3"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sigma = 2 is out of range [0, 1.5708]"), std::string::npos) << r.out;
  r = run_shell("render --lighting cook-torrance --param roughness=abc --size 16x16 -o " + tmp_png("p4"));
  EXPECT_EQ(r.code, 2) << r.out;
  r = run_shell("render --lighting cook-torrance --param roughness --size 16x16 -o " + tmp_png("p5"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("must be NAME=VALUE"), std::string::npos) << r.out;
}

TEST(Params, ParameterChangesTheImage) {
  const std::string a = tmp_png("rough1"), b = tmp_png("rough2");
  auto r1 = run_shell("render --lighting cook-torrance --param roughness=0.2 --size 48x36 -o " + a);
  auto r2 = run_shell("render --lighting cook-torrance --param roughness=0.8 --size 48x36 -o " + b);
  ASSERT_EQ(r1.code, 0) << r1.out;
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(shadelab::testing::read_file(a), shadelab::testing::read_file(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

// Scene JSON "material": {"params": ...} and MTL's Pr reach the material;
// the scene's names are checked against the model in use.
class ParamSources : public shadelab::testing::ScratchDirTest {};

TEST_F(ParamSources, SceneJsonParamsAreCheckedAgainstTheModel) {
  SceneSpec spec = parse_scene_json_text(
      R"({"shading": {"lighting": "cook-torrance"}, "material": {"params": {"roughness": 0.2}}})", "s.json");
  ResolvedScene rs = resolve_scene(spec, RenderSettings{}, Limits{});
  ASSERT_EQ(rs.scene.mesh.materials[0].params.size(), 1u);
  EXPECT_EQ(rs.scene.mesh.materials[0].params[0].name, "roughness");
  EXPECT_EQ(rs.scene.mesh.materials[0].params[0].value, 0.2f);
  spec = parse_scene_json_text(R"({"shading": {"lighting": "cook-torrance"}, "material": {"params": {"roughnes": 0.2}}})",
                               "s.json");
  try {
    resolve_scene(spec, RenderSettings{}, Limits{});
    FAIL() << "an unknown scene parameter was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'roughness'?"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene_json_text(R"({"material": {"params": {"roughness": "x"}}})", "s.json"), InputError);
  EXPECT_THROW(parse_scene_json_text(R"({"material": {"params": [0.2]}})", "s.json"), InputError);
}

TEST_F(ParamSources, MtlPrIsRoughnessWhereTheModelHasOne) {
  {
    std::ofstream(p("m.obj")) << "mtllib m.mtl\nusemtl shiny\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(p("m.mtl")) << "newmtl shiny\nKd 0.5 0.5 0.5\nPr 0.25\n";
  }
  SceneSpec spec;
  spec.model = p("m.obj");
  spec.lighting = "cook-torrance";
  ResolvedScene rs = resolve_scene(spec, RenderSettings{}, Limits{});
  const Material& m = rs.scene.mesh.materials.at(0);
  ASSERT_EQ(m.params.size(), 1u);
  EXPECT_EQ(m.params[0].name, "roughness");
  EXPECT_EQ(m.params[0].value, 0.25f);
  EXPECT_FALSE(m.params[0].strict);
  EXPECT_EQ(model_param_values(*find_illumination_model("cook-torrance"), m.params).value[0], 0.25f);
  spec.lighting = "blinn-phong";  // no roughness: Pr is ignored, not an error
  EXPECT_NO_THROW(resolve_scene(spec, RenderSettings{}, Limits{}));
}
