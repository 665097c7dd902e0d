// Golden images: every mode x illumination model x light type on small
// scenes, compared the way graphics conformance suites compare images.
//
// Tolerances (see docs/testing.md for the reasoning):
//   - coverage may differ only on silhouette pixels (a pixel whose 3x3
//     neighbourhood in the golden has both covered and uncovered pixels);
//   - elsewhere, on pixels both images cover, every channel within 2 LSB
//     (2/255), which absorbs float rounding differences between compilers
//     and CPUs, but not a changed formula, mode or light.
//
// Regenerate after an intended change:  cmake --build build --target update-goldens
// (runs this test with SHADELAB_UPDATE_GOLDENS=1; it prints, per image, how
// much moved, and `git diff --stat tests/golden` shows which files changed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "shadelab/generators.h"
#include "shadelab/image_io.h"
#include "shadelab/render.h"

using namespace shadelab;
namespace fs = std::filesystem;
using glm::vec3;

namespace {

constexpr int kW = 96, kH = 72;
constexpr float kLsbTolerance = 2.0f / 255.0f;

struct GoldenCase {
  std::string name;
  std::string shape;  // sphere | torus | cube
  Shading shading;
  std::string lighting;
  std::string light;  // point | dir | spot | area
};
[[maybe_unused]] void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

std::vector<GoldenCase> cases() {
  std::vector<GoldenCase> out;
  for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong})
    for (const char* model : {"blinn-phong", "phong", "lambert"})
      for (const char* light : {"point", "dir", "spot", "area"})
        out.push_back({std::string("torus_") + shading_name(s) + "_" + model + "_" + light, "torus", s, model, light});
  for (const char* shape : {"sphere", "torus", "cube"}) {
    out.push_back({std::string(shape) + "_mask", shape, Shading::mask, "blinn-phong", "point"});
    for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong})
      if (std::string(shape) != "torus") out.push_back({std::string(shape) + "_" + shading_name(s), shape, s, "blinn-phong", "point"});
  }
  return out;
}

Scene scene_for(const GoldenCase& c) {
  Scene s;
  if (c.shape == "sphere") s.mesh = make_uv_sphere(vec3(0), 1.0f, 16, 8);
  if (c.shape == "torus") s.mesh = make_torus(vec3(0), 1.0f, 0.35f, 24, 12);
  if (c.shape == "cube") s.mesh = make_cube(vec3(0), 1.4f, 2);
  Material m;
  m.ka = vec3(0.1f), m.kd = vec3(0.8f, 0.35f, 0.2f), m.ks = vec3(0.7f), m.shininess = 30;
  s.mesh.materials = {m};
  s.model = glm::mat4(1.0f);
  s.camera.eye = vec3(0.6f, 1.6f, 2.6f), s.camera.target = vec3(0), s.camera.near = 0.5f, s.camera.far = 20;
  if (c.light == "point") s.lights = {PointLight{vec3(2, 3, 3), vec3(1), vec3(1, 0, 0)}};
  if (c.light == "dir") s.lights = {DirectionalLight{vec3(1, 2, 1.5f), vec3(0.9f, 0.9f, 1.0f)}};
  if (c.light == "spot") {
    SpotLight sp;
    sp.position = vec3(0.5f, 3, 1), sp.axis = vec3(-0.5f, -3, -1), sp.color = vec3(1.2f), sp.cutoff_deg = 25, sp.exponent = 4;
    s.lights = {sp};
  }
  if (c.light == "area") {
    AreaLight a;
    a.center = vec3(0, 3, 2), a.u = vec3(2, 0, 0), a.v = vec3(0, 0, 1), a.color = vec3(1), a.samples_u = 4, a.samples_v = 2;
    s.lights = {a};
  }
  return s;
}

fs::path golden_path(const std::string& name) { return fs::path(SHADELAB_SOURCE_DIR) / "tests" / "golden" / (name + ".png"); }

bool silhouette(const Image& g, int x, int y) {
  bool any_in = false, any_out = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= g.width || yy >= g.height) continue;
      (g.alpha_mask[static_cast<std::size_t>(yy * g.width + xx)] ? any_in : any_out) = true;
    }
  return any_in && any_out;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

}  // namespace

TEST_P(Golden, MatchesWithinTolerance) {
  const GoldenCase& c = GetParam();
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.shading = c.shading, rs.lighting = c.lighting;
  const Frame f = render(scene_for(c), rs);
  const fs::path path = golden_path(c.name);
  const bool update = std::getenv("SHADELAB_UPDATE_GOLDENS") != nullptr;
  if (update && !fs::exists(path)) {
    write_png_rgba_coverage(path.string(), f);
    std::printf("golden %s: new\n", c.name.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(path)) << path << " missing; run: cmake --build build --target update-goldens";
  const Image g = read_image(path.string());
  ASSERT_TRUE(g.has_alpha);
  ASSERT_EQ(g.width, kW);
  ASSERT_EQ(g.height, kH);
  int bad_coverage = 0, bad_color = 0, moved = 0;
  float worst = 0.0f;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * kW + x);
      const bool gc = g.alpha_mask[i] != 0, fc = f.coverage[i] != 0;
      if (gc != fc) {
        ++moved;
        if (!silhouette(g, x, y)) ++bad_coverage;
        continue;
      }
      if (!gc) continue;
      // Compare what the golden stored: the 8-bit value of our float.
      for (int ch = 0; ch < 3; ++ch) {
        const float got = static_cast<float>(to_byte(f.color[i][ch])) / 255.0f;
        const float d = std::fabs(got - g.rgb[i][ch]);
        worst = std::max(worst, d);
        if (d > 0.0f) ++moved;
        if (d > kLsbTolerance + 1e-6f) ++bad_color;
      }
    }
  if (update) {
    if (moved > 0) {
      write_png_rgba_coverage(path.string(), f);
      std::printf("golden %s: updated (%d values moved, max %.0f LSB)\n", c.name.c_str(), moved, worst * 255.0f);
    }
    return;
  }
  if (bad_coverage == 0 && bad_color == 0) return;
  // Keep the new image so the difference can be looked at.
  const fs::path out = fs::temp_directory_path() / "shadelab_golden_failures" / (c.name + ".png");
  fs::create_directories(out.parent_path());
  write_png_rgba_coverage(out.string(), f);
  ADD_FAILURE() << c.name << ": " << bad_coverage << " coverage differences away from the silhouette, " << bad_color
                << " channel values off by more than 2 LSB (max " << worst * 255.0f << " LSB).\n  see: shadelab diff "
                << out.string() << " " << path.string() << " --heatmap heat.png";
}

INSTANTIATE_TEST_SUITE_P(All, Golden, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& i) {
                           std::string n = i.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(GoldenSuite, EveryGoldenFileBelongsToACase) {
  std::set<std::string> names;
  for (const auto& c : cases()) names.insert(c.name + ".png");
  for (const auto& e : fs::directory_iterator(fs::path(SHADELAB_SOURCE_DIR) / "tests" / "golden"))
    EXPECT_TRUE(names.count(e.path().filename().string())) << "stale golden " << e.path();
}
