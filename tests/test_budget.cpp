// `shadelab budget` and the levels of detail behind it. Every answer of the
// search is checked by rendering the chosen configuration again here, with
// its own error computation (not budget_error), and checking that it meets
// the target while the next smaller geometry fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli_shell.h"
#include "scratch.h"
#include "shadelab/analytic.h"
#include "shadelab/lab/budget.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/lod.h"
#include "shadelab/obj_loader.h"
#include "shadelab/obj_writer.h"
#include "shadelab/scene_file.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;
using testing::run_shell;

// Union-region RMSE of `f` against `ref` (every pixel either covers; the
// background colour where one is uncovered), computed here from scratch.
double union_rmse(const Frame& f, const Frame& ref) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    if (!f.coverage[i] && !ref.coverage[i]) continue;
    const glm::vec3 d = f.color[i] - ref.color[i];
    sum += double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
    n += 3;
  }
  return n ? std::sqrt(sum / double(n)) : 0.0;
}

// The scene `shadelab budget --shape S --size WxH [--light L]` resolves.
ResolvedScene shape_scene(const AnalyticShape& shape, int w, int h, const std::vector<Light>& lights = {}) {
  SceneSpec spec;
  spec.width = w, spec.height = h;
  if (!lights.empty()) spec.lights = lights;
  frame_spec_for_shape(shape, spec);
  return resolve_scene(spec, RenderSettings{}, Limits{});
}

void set_samples(Scene& s, int n) {
  for (Light& l : s.lights)
    if (auto* a = std::get_if<AreaLight>(&l)) a->samples_u = a->samples_v = n;
}

// Renders `shape` tessellated at `level` in `mode` (area lights at n x n) and
// returns its union RMSE against the analytic render (area lights at ref_n).
double rerender_error(const AnalyticShape& shape, const ResolvedScene& rs, Shading mode, int level, int n = 0, int ref_n = 0) {
  Scene ref = rs.scene;
  if (ref_n > 0) set_samples(ref, ref_n);
  RenderSettings s = rs.settings;
  s.shading = Shading::phong;
  Frame truth;
  render_analytic(shape, ref, s, truth);
  Scene scene = rs.scene;
  if (n > 0) set_samples(scene, n);
  const std::vector<Material> materials = scene.mesh.materials;
  scene.mesh = tessellate(shape, level);
  scene.mesh.materials = materials;
  s.shading = mode;
  return union_rmse(render(scene, s), truth);
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(testing::read_file(p)); }

TEST(Budget, MonotoneSearchFindsTheLeastLevelOfEachMode) {
  const AnalyticShape shape = parse_shape("sphere:0,0,0,1");
  const ResolvedScene rs = shape_scene(shape, 96, 72);
  BudgetConfig c;
  c.scene = rs.scene, c.settings = rs.settings, c.shape = shape;
  c.target.metric = BudgetTarget::Metric::rmse, c.target.value = 0.02;
  c.max_level = 256, c.frames = 1;
  const BudgetResult r = run_budget(c);
  ASSERT_EQ(r.modes.size(), 3u);
  ASSERT_GE(r.recommended, 0);
  for (const BudgetModeResult& m : r.modes) {
    SCOPED_TRACE(shading_name(m.mode));
    ASSERT_TRUE(m.chosen.has_value());
    ASSERT_TRUE(m.next_smaller.has_value()) << "level 3 should not already meet RMSE 0.02";
    EXPECT_EQ(m.next_smaller->level, m.chosen->level - 1);
    const double chosen = rerender_error(shape, rs, m.mode, m.chosen->level);
    const double smaller = rerender_error(shape, rs, m.mode, m.chosen->level - 1);
    EXPECT_LE(chosen, c.target.value);
    EXPECT_GT(smaller, c.target.value);
    EXPECT_NEAR(chosen, m.chosen->error, 1e-9);
    EXPECT_NEAR(smaller, m.next_smaller->error, 1e-9);
    // Bisection, not a scan: far fewer renders than levels.
    EXPECT_LT(m.renders, 40);
  }
}

TEST(Budget, CommonRegionNeedsNoMoreTrianglesThanUnion) {
  const AnalyticShape shape = parse_shape("torus:0,0,0,1,0.35");
  const ResolvedScene rs = shape_scene(shape, 96, 72);
  BudgetConfig c;
  c.scene = rs.scene, c.settings = rs.settings, c.shape = shape;
  c.modes = {Shading::phong};
  c.target.value = 0.02, c.max_level = 256, c.frames = 1;
  const BudgetResult u = run_budget(c);
  c.target.region = BudgetTarget::Region::common;
  const BudgetResult cm = run_budget(c);
  ASSERT_TRUE(u.modes[0].chosen && cm.modes[0].chosen);
  EXPECT_LE(cm.modes[0].chosen->level, u.modes[0].chosen->level);
  EXPECT_LE(cm.modes[0].chosen->on_common.rmse, 0.02);
}

class BudgetCli : public testing::ScratchDirTest {
 protected:
  fs::path p(const std::string& name) const { return dir / name; }
};

TEST_F(BudgetCli, ChosenLevelMeetsTheTargetAndTheNextSmallerFailsWhenRenderedAgain) {
  const auto run = run_shell("budget --shape torus:0,0,0,1,0.35 --size 96x72 --target-rmse 0.03 --max-level 200 --frames 1 -q --json " +
                             p("b.json").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_EQ(j["target"]["metric"], "rmse");
  EXPECT_EQ(j["target"]["region"], "union");
  ASSERT_FALSE(j["recommended"].is_null());
  EXPECT_TRUE(j.contains("machine"));
  const AnalyticShape shape = parse_shape("torus:0,0,0,1,0.35");
  const ResolvedScene rs = shape_scene(shape, 96, 72);
  for (const auto& m : j["per_mode"]) {
    SCOPED_TRACE(m["mode"].get<std::string>());
    ASSERT_FALSE(m["chosen"].is_null());
    Shading mode;
    ASSERT_TRUE(parse_shading(m["mode"].get<std::string>(), mode));
    const int level = m["chosen"]["level"];
    EXPECT_LE(rerender_error(shape, rs, mode, level), 0.03);
    EXPECT_EQ(m["chosen"]["triangles"].get<std::size_t>(), tessellate(shape, level).triangle_count());
    ASSERT_FALSE(m["next_smaller"].is_null());
    EXPECT_EQ(m["next_smaller"]["level"].get<int>(), level - 1);
    EXPECT_GT(rerender_error(shape, rs, mode, level - 1), 0.03);
    EXPECT_GT(m["renders"].get<int>(), 0);
    EXPECT_TRUE(m.contains("level"));
  }
}

TEST_F(BudgetCli, ThePlaneIsSearchedFromOneSubdivision) {
  const auto run = run_shell("budget --shape plane:0,0,0,2 --size 64x48 --target-rmse 0.01 --max-level 64 --frames 1 -q --json " +
                             p("b.json").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_EQ(j["searched"]["levels"][0], 1);
  const AnalyticShape shape = parse_shape("plane:0,0,0,2");
  const ResolvedScene rs = shape_scene(shape, 64, 48);
  for (const auto& m : j["per_mode"]) {
    if (m["chosen"].is_null()) continue;
    Shading mode;
    ASSERT_TRUE(parse_shading(m["mode"].get<std::string>(), mode));
    const int level = m["chosen"]["level"];
    EXPECT_LE(rerender_error(shape, rs, mode, level), 0.01);
    if (level > 1) EXPECT_GT(rerender_error(shape, rs, mode, level - 1), 0.01);
    else EXPECT_TRUE(m["next_smaller"].is_null());
  }
}

// Percent of the union region's pixels whose largest channel error exceeds t.
double union_over_percent(const Frame& f, const Frame& ref, double t) {
  std::size_t n = 0, over = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    if (!f.coverage[i] && !ref.coverage[i]) continue;
    ++n;
    const glm::vec3 d = glm::abs(f.color[i] - ref.color[i]);
    over += std::max({d.x, d.y, d.z}) > t;
  }
  return n ? 100.0 * double(over) / double(n) : 0.0;
}

TEST_F(BudgetCli, TargetOverCountsPixelsAboveTheThreshold) {
  const auto run = run_shell("budget --shape sphere:0,0,0,1 --size 96x72 --target-over 0.02:4 --modes gouraud --max-level 200 --frames 1 -q "
                             "--json " + p("b.json").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_EQ(j["target"]["metric"], "over");
  EXPECT_DOUBLE_EQ(j["target"]["threshold"].get<double>(), 0.02);
  const int level = j["per_mode"][0]["chosen"]["level"];
  const AnalyticShape shape = parse_shape("sphere:0,0,0,1");
  const ResolvedScene rs = shape_scene(shape, 96, 72);
  auto percent_at = [&](int lv) {
    RenderSettings s = rs.settings;
    Frame truth;
    render_analytic(shape, rs.scene, s, truth);
    Scene scene = rs.scene;
    const std::vector<Material> materials = scene.mesh.materials;
    scene.mesh = tessellate(shape, lv);
    scene.mesh.materials = materials;
    s.shading = Shading::gouraud;
    return union_over_percent(render(scene, s), truth, 0.02);
  };
  EXPECT_LE(percent_at(level), 4.0);
  EXPECT_GT(percent_at(level - 1), 4.0);
  EXPECT_NEAR(percent_at(level), j["per_mode"][0]["chosen"]["error"].get<double>(), 1e-9);
}

TEST_F(BudgetCli, ATargetNothingMeetsExitsOneWithTheBestError) {
  const auto run = run_shell("budget --shape sphere:0,0,0,1 --size 96x72 --target-rmse 1e-6 --max-level 24 --frames 1 -q --json " +
                             p("b.json").string());
  EXPECT_EQ(run.code, 1) << run.out;
  EXPECT_NE(run.out.find("no configuration meets the target; best RMSE"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_TRUE(j["recommended"].is_null());
  for (const auto& m : j["per_mode"]) {
    EXPECT_TRUE(m["chosen"].is_null());
    EXPECT_GT(m["best_error"].get<double>(), 1e-6);
  }
}

TEST_F(BudgetCli, WriteMeshRoundTripsAndRendersAsReported) {
  const auto run = run_shell("budget --shape sphere:0,0,0,1 --size 96x72 --target-rmse 0.02 --modes gouraud --max-level 200 --frames 1 -q "
                             "--json " + p("b.json").string() + " --write-mesh " + p("m.obj").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  const ObjLoadResult loaded = load_obj(p("m.obj").string());
  EXPECT_TRUE(loaded.normals_from_file);
  EXPECT_EQ(loaded.mesh.triangle_count(), j["recommended"]["triangles"].get<std::size_t>());
  const AnalyticShape shape = parse_shape("sphere:0,0,0,1");
  ResolvedScene rs = shape_scene(shape, 96, 72);
  RenderSettings s = rs.settings;
  Frame truth;
  render_analytic(shape, rs.scene, s, truth);
  Scene scene = rs.scene;
  const std::vector<Material> materials = scene.mesh.materials;
  scene.mesh = loaded.mesh;
  scene.mesh.materials = materials;
  s.shading = Shading::gouraud;
  EXPECT_NEAR(union_rmse(render(scene, s), truth), j["recommended"]["error"].get<double>(), 1e-5);
}

TEST_F(BudgetCli, AreaLightSamplesAreSearchedAgainstAHighSampleReference) {
  const std::string light = "area:2,3,4:1,0,-0.6:0,1,0:1,1,1";
  const auto run = run_shell("budget --shape sphere:0,0,0,1 --size 96x72 --target-rmse 0.03 --modes phong --max-level 128 "
                             "--reference-samples 6 --frames 1 -q --light " + light + " --json " + p("b.json").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_EQ(j["searched"]["reference_area_samples"], 6);
  EXPECT_EQ(j["searched"]["area_samples"].size(), 6u);
  const auto& m = j["per_mode"][0];
  ASSERT_FALSE(m["chosen"].is_null());
  const int level = m["chosen"]["level"], n = m["chosen"]["area_samples"];
  EXPECT_GE(n, 1);
  EXPECT_LE(n, 6);
  ASSERT_TRUE(m.contains("area_samples"));
  const AnalyticShape shape = parse_shape("sphere:0,0,0,1");
  const ResolvedScene rs = shape_scene(shape, 96, 72, {parse_light(light)});
  EXPECT_LE(rerender_error(shape, rs, Shading::phong, level, n, 6), 0.03);
  EXPECT_GT(rerender_error(shape, rs, Shading::phong, level - 1, n, 6), 0.03);
  // Fewer samples at the chosen level: its reported error is what a render gives.
  if (n > 1) {
    const auto& fewer = m["area_samples"]["next_smaller"];
    ASSERT_FALSE(fewer.is_null());
    EXPECT_NEAR(rerender_error(shape, rs, Shading::phong, level, n - 1, 6), fewer["error"].get<double>(), 1e-9);
  }
  // One sample per light is a coarser image than the reference's 6 x 6.
  EXPECT_GT(rerender_error(shape, rs, Shading::phong, 128, 1, 6), rerender_error(shape, rs, Shading::phong, 128, 6, 6));
}

// A frame box-filtered k x k, covered where any sub-sample is (written here, not budget.cpp's).
Frame downsample(const Frame& f, int k) {
  Frame out;
  out.resize(f.width / k, f.height / k);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      glm::vec3 sum(0.0f);
      std::uint8_t cov = 0;
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
          sum += f.color[f.index(x * k + i, y * k + j)];
          cov |= f.coverage[f.index(x * k + i, y * k + j)];
        }
      out.color[out.index(x, y)] = sum / float(k * k);
      out.coverage[out.index(x, y)] = cov;
    }
  return out;
}

TEST_F(BudgetCli, SuperSamplingIsSearchedAgainstASuperSampledReference) {
  const auto run = run_shell("budget --shape sphere:0,0,0,1 --size 64x48 --target-rmse 0.015 --modes phong --max-level 128 --max-ssaa 2 "
                             "--frames 1 -q --json " + p("b.json").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  EXPECT_EQ(j["searched"]["ssaa"].size(), 2u);
  const auto& m = j["per_mode"][0];
  ASSERT_TRUE(m.contains("ssaa"));
  const int level = m["chosen"]["level"], k = m["chosen"]["ssaa"];
  const AnalyticShape shape = parse_shape("sphere:0,0,0,1");
  const ResolvedScene rs = shape_scene(shape, 64, 48);
  auto error_at = [&](int lv, int factor) {
    RenderSettings s = rs.settings;
    s.width *= 2, s.height *= 2, s.shading = Shading::phong;
    Frame truth;
    render_analytic(shape, rs.scene, s, truth);
    Scene scene = rs.scene;
    const std::vector<Material> materials = scene.mesh.materials;
    scene.mesh = tessellate(shape, lv);
    scene.mesh.materials = materials;
    s.width = rs.settings.width * factor, s.height = rs.settings.height * factor;
    return union_rmse(downsample(render(scene, s), factor), downsample(truth, 2));
  };
  EXPECT_LE(error_at(level, k), 0.015);
  EXPECT_GT(error_at(level - 1, k), 0.015);
  EXPECT_NEAR(error_at(level, k), m["chosen"]["error"].get<double>(), 1e-6);
}

TEST_F(BudgetCli, EveryRealModelGetsABudget) {
  const fs::path root(SHADELAB_SHARED_MODELS);
  if (!fs::is_directory(root)) GTEST_SKIP() << "SKIPPED: " << root << " not found; real models not tested";
  int tested = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".obj") continue;
    // The two largest files (armadillo, sports car: ~4 s each) are simplified
    // by Lod.EveryRealModelSimplifies; here the whole command runs on the rest.
    if (fs::file_size(e.path()) > 8u << 20) {
      std::printf("[ note ] %s: over 8 MiB, left to Lod.EveryRealModelSimplifies\n", e.path().filename().c_str());
      continue;
    }
    SCOPED_TRACE(e.path().string());
    const auto run = run_shell("budget '" + e.path().string() + "' --steps 2 --size 48x36 --modes gouraud,phong --frames 1 --target-rmse 0.05 -q "
                               "--json " + p("b.json").string());
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
    const nlohmann::json j = read_json(p("b.json"));
    EXPECT_GE(j["searched"]["lod_ladder_triangles"].size(), 2u);
    // Phong at the original mesh is the reference itself: it always meets the target.
    ASSERT_EQ(run.code, 0) << run.out;
    EXPECT_FALSE(j["per_mode"][1]["chosen"].is_null());
    ++tested;
  }
  EXPECT_GT(tested, 0);
}

TEST_F(BudgetCli, ObjModelSearchesALevelOfDetailLadder) {
  const fs::path model = p("ball.obj");
  write_obj(model.string(), make_uv_sphere(glm::vec3(0), 1, 48, 24), "test sphere");
  const auto run = run_shell("budget " + model.string() + " --size 96x72 --target-rmse 0.05 --steps 6 --frames 1 -q --json " +
                             p("b.json").string() + " --write-mesh " + p("m.obj").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json j = read_json(p("b.json"));
  const auto& ladder = j["searched"]["lod_ladder_triangles"];
  ASSERT_GE(ladder.size(), 3u);
  EXPECT_EQ(ladder[0].get<std::size_t>(), make_uv_sphere(glm::vec3(0), 1, 48, 24).triangle_count());
  for (const auto& m : j["per_mode"]) {
    if (m["chosen"].is_null()) continue;
    EXPECT_LE(m["chosen"]["error"].get<double>(), 0.05);
    if (!m["next_smaller"].is_null()) {
      EXPECT_GT(m["next_smaller"]["error"].get<double>(), 0.05);
      EXPECT_LT(m["next_smaller"]["triangles"].get<std::size_t>(), m["chosen"]["triangles"].get<std::size_t>());
    }
  }
  EXPECT_EQ(load_obj(p("m.obj").string()).mesh.triangle_count(), j["recommended"]["triangles"].get<std::size_t>());
}

TEST_F(BudgetCli, BadTargetsAndModelsThatCannotShrinkAreUsageErrors) {
  const std::string base = "budget --shape sphere:0,0,0,1 --size 32x24 --max-level 8 --frames 1 -q ";
  for (const char* bad : {"--target-rmse 0", "--target-rmse -0.01", "--target-max 0", "--target-over 1/255:0", "--target-over 0:1",
                                 "--target-over 1/255", "--target-rmse 0.01 --target-max 0.1", "", "--target-rmse 0.01 --region both",
                                 "--target-rmse nan"}) {
    const auto run = run_shell(base + std::string(bad));
    EXPECT_EQ(run.code, 2) << bad << "\n" << run.out;
  }
  // An output folder that does not exist fails before the search (exit 4).
  EXPECT_EQ(run_shell(base + "--target-rmse 0.01 --write-mesh " + p("no/such/m.obj").string()).code, 4);
  EXPECT_EQ(run_shell(base + "--target-rmse 0.01 --json " + p("no/such/b.json").string()).code, 4);
  const fs::path tiny = p("tri.obj");
  std::ofstream(tiny) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto run = run_shell("budget " + tiny.string() + " --size 32x24 --target-rmse 0.01 -q");
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("cannot get smaller"), std::string::npos) << run.out;
  const auto gen = run_shell("gen lod " + tiny.string() + " --triangles 1 -o " + p("out.obj").string());
  EXPECT_EQ(gen.code, 2) << gen.out;
}

// ---------------------------------------------------------------------------
// Levels of detail

void expect_valid_level(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], m.positions.size());
}

TEST(Lod, LadderLevelsAreWithinTheirBudgetsAndStrictlyDecreasing) {
  const Mesh sphere = make_uv_sphere(glm::vec3(0), 1, 96, 48);
  for (LodNormals normals : {LodNormals::carried, LodNormals::recomputed, LodNormals::creased}) {
    LodOptions o;
    o.normals = normals;
    const std::vector<LodLevel> ladder = lod_ladder(sphere, 16, o);
    ASSERT_GE(ladder.size(), 12u);
    EXPECT_EQ(ladder[0].mesh.triangle_count(), sphere.triangle_count());
    for (std::size_t i = 1; i < ladder.size(); ++i) {
      SCOPED_TRACE(i);
      EXPECT_LE(ladder[i].mesh.triangle_count(), ladder[i].budget);
      EXPECT_LT(ladder[i].mesh.triangle_count(), ladder[i - 1].mesh.triangle_count());
      expect_valid_level(ladder[i].mesh);
    }
  }
}

TEST(Lod, BudgetsAreGeometricAndStrictlyDecreasing) {
  const std::vector<std::size_t> b = lod_budgets(100000, 16);
  ASSERT_EQ(b.size(), 16u);
  EXPECT_LT(b.front(), 100000u);
  EXPECT_EQ(b.back(), 100000u / 256);
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_LT(b[i], b[i - 1]);
  EXPECT_TRUE(lod_budgets(20, 16).empty());  // already at the floor of 32
}

TEST(Lod, WeldingBySplitSeamsStillSimplifies) {
  // The cube has a split vertex at every corner (one normal per face): welded
  // by position, the flat faces collapse; unwelded, no edge could.
  const Mesh cube = make_cube(glm::vec3(0), 2, 8);
  const LodLevel l = simplify_mesh(cube, 100);
  EXPECT_LE(l.mesh.triangle_count(), 100u);
  EXPECT_GE(l.mesh.triangle_count(), 12u);
  expect_valid_level(l.mesh);
  // Carried and creased normals keep the hard edges: every normal is a face
  // axis. Recomputed smooth normals round the corners off.
  for (const glm::vec3& n : l.mesh.normals) EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-5f);
  LodOptions creased;
  creased.normals = LodNormals::creased;
  const LodLevel c = simplify_mesh(cube, 100, creased);
  expect_valid_level(c.mesh);
  for (const glm::vec3& n : c.mesh.normals) EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-5f);
  LodOptions smooth;
  smooth.normals = LodNormals::recomputed;
  const LodLevel r = simplify_mesh(cube, 100, smooth);
  int rounded = 0;
  for (const glm::vec3& n : r.mesh.normals) rounded += std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}) < 0.99f;
  EXPECT_GT(rounded, 0);
}

TEST(Lod, EveryRealModelSimplifies) {
  const fs::path root(SHADELAB_SHARED_MODELS);
  if (!fs::is_directory(root)) GTEST_SKIP() << "SKIPPED: " << root << " not found; real models not tested";
  int tested = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".obj") continue;
    SCOPED_TRACE(e.path().string());
    const Mesh mesh = load_obj(e.path().string()).mesh;
    const std::size_t n = mesh.triangle_count();
    const std::size_t budget = std::max<std::size_t>(n / 4, 1);
    const LodLevel l = simplify_mesh(mesh, budget);
    expect_valid_level(l.mesh);
    EXPECT_EQ(l.mesh.materials.size(), mesh.materials.size());
    if (n >= 64) {
      EXPECT_LT(l.mesh.triangle_count(), n) << "a model of " << n << " triangles did not get smaller";
    }
    if (l.mesh.triangle_count() > budget) std::printf("[ note ] %s: %zu -> %zu (budget %zu)\n", e.path().filename().c_str(), n,
                                                      l.mesh.triangle_count(), budget);
    ++tested;
  }
  EXPECT_GT(tested, 0);
}

TEST_F(BudgetCli, GenLodWritesOneLevel) {
  const fs::path model = p("ball.obj");
  write_obj(model.string(), make_uv_sphere(glm::vec3(0), 1, 64, 32), "test sphere");
  const auto run = run_shell("gen lod " + model.string() + " --triangles 500 -o " + p("lod.obj").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const Mesh m = load_obj(p("lod.obj").string()).mesh;
  EXPECT_LE(m.triangle_count(), 500u);
  EXPECT_GT(m.triangle_count(), 250u);
  const auto ratio = run_shell("gen lod " + model.string() + " --ratio 0.1 --normals recomputed -o " + p("lod2.obj").string());
  ASSERT_EQ(ratio.code, 0) << ratio.out;
  EXPECT_LE(load_obj(p("lod2.obj").string()).mesh.triangle_count(), make_uv_sphere(glm::vec3(0), 1, 64, 32).triangle_count() / 10);
  EXPECT_EQ(run_shell("gen lod " + model.string() + " --ratio 1.5 -o " + p("x.obj").string()).code, 2);
  EXPECT_EQ(run_shell("gen lod " + model.string() + " -o " + p("x.obj").string()).code, 2);
}

}  // namespace
}  // namespace shadelab
