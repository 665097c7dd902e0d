// Scene files, the CLI's compact forms, framing and the resolved defaults.
#include <gtest/gtest.h>
#include <unistd.h>

#include <clocale>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "shadelab/error.h"
#include "shadelab/scene_file.h"

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

std::string error_of(const std::string& json, long* line = nullptr) {
  try {
    parse_scene_json_text(json, "scene.json");
  } catch (const InputError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  return "(no error)";
}

template <class F>
std::string usage_error_of(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           (std::string("shadelab_scene_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

const char* const kFullScene = R"({
  "comment": "everything at once",
  "model": "models/bunny.obj",
  "camera": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov": 40, "near": 0.5, "far": 50},
  "image": {"width": 640, "height": 480, "background": [0.1, 0.2, 0.3]},
  "shading": {"mode": "gouraud", "lighting": "phong", "terms": ["ambient", "diffuse"], "cull_back_faces": true},
  "ambient": 0.5,
  "material": {"ka": 0.2, "kd": [0.8, 0.1, 0.1], "ks": [0.5, 0.5, 0.5], "shininess": 64},
  "lights": [
    {"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]},
    {"type": "point", "position": [1, 2, 3], "color": 0.5, "attenuation": [1, 0.1, 0.01]},
    {"type": "spot", "position": [0, 5, 0], "axis": [0, -1, 0], "color": [1, 0.9, 0.8], "cutoff": 25,
     "exponent": 8, "attenuation": [1, 0, 0.05]},
    {"type": "area", "center": [0, 4, 0], "u": [2, 0, 0], "v": [0, 0, 1], "color": [2, 2, 2], "samples": [3, 5]}
  ],
  "transform": {"translate": [1, 2, 3], "rotate_deg": [0, 90, 0], "scale": 2}
})";

}  // namespace

TEST(SceneFile, FullSceneParsesToTheRightValues) {
  const SceneSpec s = parse_scene_json_text(kFullScene, "/data/scenes/bunny.json");
  ASSERT_TRUE(s.model);
  EXPECT_EQ(std::filesystem::path(*s.model), std::filesystem::path("/data/scenes/models/bunny.obj"));
  EXPECT_EQ(*s.eye, glm::vec3(0, 1, 5));
  EXPECT_EQ(*s.target, glm::vec3(0, 0.5f, 0));
  EXPECT_EQ(*s.up, glm::vec3(0, 1, 0));
  EXPECT_EQ(*s.fov_y_deg, 40.0f);
  EXPECT_EQ(*s.near, 0.5f);
  EXPECT_EQ(*s.far, 50.0f);
  EXPECT_EQ(*s.width, 640);
  EXPECT_EQ(*s.height, 480);
  EXPECT_EQ(*s.background, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(*s.shading, Shading::gouraud);
  EXPECT_EQ(*s.lighting, "phong");
  EXPECT_TRUE(s.terms->ambient);
  EXPECT_TRUE(s.terms->diffuse);
  EXPECT_FALSE(s.terms->specular);
  EXPECT_TRUE(*s.cull_back_faces);
  EXPECT_EQ(*s.ambient, glm::vec3(0.5f));
  EXPECT_TRUE(s.material.has_ka && s.material.has_kd && s.material.has_ks && s.material.has_shininess);
  EXPECT_EQ(s.material.ka, glm::vec3(0.2f));
  EXPECT_EQ(s.material.kd, glm::vec3(0.8f, 0.1f, 0.1f));
  EXPECT_EQ(s.material.shininess, 64.0f);

  ASSERT_EQ(s.lights->size(), 4u);
  const auto& d = std::get<DirectionalLight>((*s.lights)[0]);
  EXPECT_EQ(d.direction, glm::vec3(0, 0, 1));
  const auto& p = std::get<PointLight>((*s.lights)[1]);
  EXPECT_EQ(p.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(p.color, glm::vec3(0.5f));
  EXPECT_EQ(p.attenuation, glm::vec3(1, 0.1f, 0.01f));
  const auto& sp = std::get<SpotLight>((*s.lights)[2]);
  EXPECT_EQ(sp.axis, glm::vec3(0, -1, 0));
  EXPECT_EQ(sp.cutoff_deg, 25.0f);
  EXPECT_EQ(sp.exponent, 8.0f);
  EXPECT_EQ(sp.attenuation, glm::vec3(1, 0, 0.05f));
  const auto& a = std::get<AreaLight>((*s.lights)[3]);
  EXPECT_EQ(a.u, glm::vec3(2, 0, 0));
  EXPECT_EQ(a.samples_u, 3);
  EXPECT_EQ(a.samples_v, 5);

  // scale, then rotate 90 degrees about Y, then translate: +X -> -Z.
  const glm::vec4 x = *s.model_transform * glm::vec4(1, 0, 0, 1);
  EXPECT_NEAR(x.x, 1.0f, 1e-6f);
  EXPECT_NEAR(x.y, 2.0f, 1e-6f);
  EXPECT_NEAR(x.z, 1.0f, 1e-6f);
}

TEST(SceneFile, EmptyObjectIsAllDefaults) {
  const SceneSpec s = parse_scene_json_text("{}", "s.json");
  EXPECT_FALSE(s.model || s.eye || s.lights || s.width || s.shading || s.model_transform);
  EXPECT_FALSE(s.material.any());
  // Light defaults for the optional fields.
  const SceneSpec l = parse_scene_json_text(R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,-1]}]})",
                                            "s.json");
  const auto& sp = std::get<SpotLight>((*l.lights)[0]);
  EXPECT_EQ(sp.cutoff_deg, SpotLight{}.cutoff_deg);
  EXPECT_EQ(sp.color, glm::vec3(1.0f));
}

TEST(SceneFile, UnknownKeysSuggestAndPointAtTheLine) {
  struct Case {
    const char* json;
    const char* message;
    long line;
  };
  const Case cases[] = {
      {"{\n\"modle\": \"a.obj\"}", "unknown key 'modle' at the top level; did you mean 'model'?", 2},
      {"{\"camera\": {\n\"eyes\": [0,0,1]}}", "unknown key 'eyes' in camera; did you mean 'eye'?", 2},
      {"{\"image\": {\"widht\": 10}}", "unknown key 'widht' in image; did you mean 'width'?", 1},
      {"{\"shading\": {\"mdoe\": \"flat\"}}", "unknown key 'mdoe' in shading; did you mean 'mode'?", 1},
      {"{\"material\": {\"kdd\": 1}}", "unknown key 'kdd' in material; did you mean 'kd'?", 1},
      {"{\"lights\": [\n{\"type\": \"point\", \"position\": [0,0,0],\n\n \"colr\": [1,1,1]}]}",
       "unknown key 'colr' in lights[0]; did you mean 'color'?", 4},
      {"{\"lights\": [{\"type\": \"spot\", \"position\": [0,0,0], \"axis\": [0,0,1], \"cuttoff\": 10}]}",
       "did you mean 'cutoff'?", 1},
      {"{\"transform\": {\"scal\": 2}}", "unknown key 'scal' in transform; did you mean 'scale'?", 1},
      // Nothing close: list the known keys instead.
      {"{\"camera\": {\"zzzzzzzz\": 1}}", "(expected one of: eye, target, up, fov, near, far)", 1},
  };
  for (const Case& c : cases) {
    long line = -1;
    const std::string msg = error_of(c.json, &line);
    EXPECT_CONTAINS(msg, c.message);
    EXPECT_EQ(line, c.line) << msg;
  }
}

TEST(SceneFile, SyntaxErrorsGiveTheLine) {
  long line = 0;
  std::string msg = error_of("{\n  \"image\": {\n    \"width\": 10\n    \"height\": 20\n  }\n}", &line);
  EXPECT_EQ(line, 4) << msg;
  EXPECT_CONTAINS(msg, "scene.json:4:");
  EXPECT_CONTAINS(msg, "invalid JSON");
  msg = error_of("{\"a\":\n", &line);  // ends early
  EXPECT_GE(line, 1);
  EXPECT_CONTAINS(msg, "invalid JSON");
  msg = error_of("", &line);
  EXPECT_CONTAINS(msg, "invalid JSON");
  msg = error_of("{\n\"ambient\": 1e999}", &line);
  EXPECT_CONTAINS(msg, "out of range");
  EXPECT_EQ(line, 2);
  msg = error_of("{\"camera\": {\"eye\": [0,0,1],\n \"eye\": [0,0,2]}}", &line);
  EXPECT_CONTAINS(msg, "duplicate key 'eye' in camera");
  EXPECT_EQ(line, 2);
  EXPECT_CONTAINS(error_of(std::string(100, '[') + std::string(100, ']')), "nested");
  EXPECT_CONTAINS(error_of("[1, 2]"), "must be an object");
}

TEST(SceneFile, EveryRangeAndTypeRuleRejects) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"image": {"width": 0}})", "image.width must be at least 1"},
      {R"({"image": {"height": -5}})", "image.height must be at least 1"},
      {R"({"image": {"width": 10.5}})", "must be an integer"},
      {R"({"image": {"width": "800"}})", "must be an integer"},
      {R"({"image": {"width": 1e12}})", "out of range"},
      {R"({"image": {"background": [0, -1, 0]}})", ">= 0"},
      {R"({"image": {"background": [0, 1]}})", "must be a color"},
      {R"({"camera": {"fov": 0}})", "camera.fov must be in (0, 180)"},
      {R"({"camera": {"fov": 180}})", "camera.fov must be in (0, 180)"},
      {R"({"camera": {"near": 0}})", "camera.near must be finite and > 0"},
      {R"({"camera": {"near": 2, "far": 1}})", "camera.far must be greater than near"},
      {R"({"camera": {"near": 2, "far": 2}})", "camera.far must be greater than near"},
      {R"({"camera": {"eye": [0, 0]}})", "camera.eye must be an array of 3 numbers"},
      {R"({"camera": {"eye": [0, 0, "1"]}})", "camera.eye[2] must be a number"},
      {R"({"camera": {"eye": [0, 0, 1e39]}})", "out of range"},
      {R"({"camera": {"up": [0, 0, 0]}})", "camera.up must not be the zero vector"},
      {R"({"camera": {"eye": [1, 1, 1], "target": [1, 1, 1]}})", "eye and target must differ"},
      {R"({"camera": 5})", "camera must be an object"},
      {R"({"shading": {"mode": "phnog"}})", "did you mean 'phong'?"},
      {R"({"shading": {"lighting": "blinn_phong"}})", "did you mean 'blinn-phong'?"},
      {R"({"shading": {"terms": ["ambient", "difuse"]}})", "did you mean 'diffuse'?"},
      {R"({"shading": {"terms": ["ambient", "ambient"]}})", "listed twice"},
      {R"({"shading": {"terms": "ambient"}})", "must be an array"},
      {R"({"shading": {"cull_back_faces": 1}})", "must be true or false"},
      {R"({"ambient": -0.1})", "ambient must be finite and >= 0"},
      {R"({"material": {"kd": [1, 1, -1]}})", "material.kd must be finite and >= 0"},
      {R"({"material": {"shininess": -1}})", "material.shininess must be in [0, 10000]"},
      {R"({"material": {"shininess": 10001}})", "material.shininess must be in [0, 10000]"},
      {R"({"model": ""})", "model must not be empty"},
      {R"({"model": 3})", "model must be a string"},
      {R"({"lights": {}})", "lights must be an array"},
      {R"({"lights": [3]})", "lights[0] must be an object"},
      {R"({"lights": [{"position": [0,0,0]}]})", "lights[0] needs \"type\""},
      {R"({"lights": [{"type": "pointt", "position": [0,0,0]}]})", "did you mean 'point'?"},
      {R"({"lights": [{"type": "point"}]})", "lights[0] needs \"position\""},
      {R"({"lights": [{"type": "point", "position": [0,0,0], "color": [1,1,-1]}]})", "lights[0].color"},
      {R"({"lights": [{"type": "point", "position": [0,0,0], "attenuation": [0,0,0]}]})", "must not all be 0"},
      {R"({"lights": [{"type": "point", "position": [0,0,0], "attenuation": [1,-1,0]}]})", ">= 0"},
      {R"({"lights": [{"type": "directional", "direction": [0,0,0]}]})", "lights[0].direction must not be the zero"},
      {R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,0]}]})", "lights[0].axis must not be the zero"},
      {R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,1], "cutoff": 0}]})", "cutoff must be in (0, 90]"},
      {R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,1], "cutoff": 91}]})", "cutoff must be in (0, 90]"},
      {R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,1], "exponent": -1}]})", "exponent must be"},
      {R"({"lights": [{"type": "area", "center": [0,0,0], "u": [1,0,0], "v": [2,0,0]}]})", "must not be parallel to u"},
      {R"({"lights": [{"type": "area", "center": [0,0,0], "u": [1,0,0], "v": [0,1,0], "samples": [0, 4]}]})",
       "samples[0] must be in [1, 64]"},
      {R"({"lights": [{"type": "area", "center": [0,0,0], "u": [1,0,0], "v": [0,1,0], "samples": [4, 65]}]})",
       "samples[1] must be in [1, 64]"},
      {R"({"lights": [{"type": "area", "center": [0,0,0], "u": [1,0,0], "v": [0,1,0], "samples": 4}]})",
       "must be an array of 2 integers"},
      {R"({"transform": {"scale": 0}})", "transform.scale must be > 0"},
      {R"({"transform": {"scale": [1, -1, 1]}})", "transform.scale must be > 0"},
      {R"({"transform": {"rotate_deg": [0, 90]}})", "transform.rotate_deg must be an array of 3"},
  };
  for (const auto& [json, message] : cases) EXPECT_CONTAINS(error_of(json), message);
  // The edges of the accepted ranges.
  EXPECT_NO_THROW(parse_scene_json_text(
      R"({"lights": [{"type": "spot", "position": [0,0,0], "axis": [0,0,1], "cutoff": 90},
                     {"type": "spot", "position": [0,0,0], "axis": [0,0,1], "cutoff": 180}],
          "material": {"shininess": 0}, "image": {"width": 1, "height": 16384}, "shading": {"terms": []}})",
      "s.json"));
}

TEST(SceneFile, ReadsFilesAndRefusesNonFiles) {
  TempDir dir;
  const std::string path = dir.write("s.json", R"({"model": "m/x.obj", "image": {"width": 32}})");
  const SceneSpec s = parse_scene_json(path);
  EXPECT_EQ(*s.width, 32);
  EXPECT_EQ(std::filesystem::path(*s.model), dir.path / "m/x.obj");
  const SceneSpec abs = parse_scene_json(dir.write("a.json", R"({"model": "/abs/x.obj"})"));
  EXPECT_EQ(*abs.model, "/abs/x.obj");

  EXPECT_THROW(parse_scene_json((dir.path / "missing.json").string()), InputError);
  EXPECT_THROW(parse_scene_json(dir.path.string()), InputError);  // a directory
  EXPECT_THROW(parse_scene_json("/dev/null"), InputError);         // a device
  const std::string huge = dir.write("huge.json", "{}");
  std::filesystem::resize_file(huge, (16u << 20) + 1);  // sparse, so cheap
  try {
    parse_scene_json(huge);
    ADD_FAILURE() << "a 16 MiB + 1 file was accepted";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "16 MiB");
  }
  const std::string bad = dir.write("bad.json", "{\n\n  \"image\": {\"width\": 0}\n}");
  try {
    parse_scene_json(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), bad);
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(SceneFile, MergeSpecOverWins) {
  SceneSpec base, over;
  base.width = 100;
  base.height = 50;
  base.eye = glm::vec3(1, 2, 3);
  base.material.has_kd = true;
  base.material.kd = glm::vec3(0.5f);
  base.material.has_ks = true;
  base.material.ks = glm::vec3(0.1f);
  over.width = 200;
  over.lighting = "lambert";
  over.material.has_ks = true;
  over.material.ks = glm::vec3(0.9f);
  merge_spec(base, over);
  EXPECT_EQ(*base.width, 200);
  EXPECT_EQ(*base.height, 50);
  EXPECT_EQ(*base.eye, glm::vec3(1, 2, 3));
  EXPECT_EQ(*base.lighting, "lambert");
  EXPECT_EQ(base.material.kd, glm::vec3(0.5f));
  EXPECT_EQ(base.material.ks, glm::vec3(0.9f));
  EXPECT_FALSE(base.material.has_ka);
}

// ---------------------------------------------------------------------------

TEST(CompactParsers, Vec3) {
  EXPECT_EQ(parse_vec3("1,2,3", "--eye"), glm::vec3(1, 2, 3));
  EXPECT_EQ(parse_vec3("-1.5,+2e1, .25", "--eye"), glm::vec3(-1.5f, 20.0f, 0.25f));
  for (const char* bad : {"", "1,2", "1,2,3,4", "1,2,3x", "1,,3", "a,b,c", "nan,0,0", "0,inf,0", "1e999,0,0",
                          "0x10,0,0", "1;2;3", "+-1,0,0", "1 2,3,4"}) {
    const std::string msg = usage_error_of([&] { parse_vec3(bad, "--eye"); });
    EXPECT_CONTAINS(msg, "--eye") << "input '" << bad << "'";
  }
}

TEST(CompactParsers, Size) {
  EXPECT_EQ(parse_size("800x600"), glm::ivec2(800, 600));
  EXPECT_EQ(parse_size("1x1"), glm::ivec2(1, 1));
  for (const char* bad : {"", "800", "800x", "x600", "800x600x3", "0x600", "-800x600", "800.5x600", "800 x 600a",
                          "99999999999x1", "800*600"})
    EXPECT_CONTAINS(usage_error_of([&] { parse_size(bad); }), "--size") << "input '" << bad << "'";
}

TEST(CompactParsers, Terms) {
  const Terms all = parse_terms("ambient,diffuse,specular");
  EXPECT_TRUE(all.ambient && all.diffuse && all.specular);
  const Terms d = parse_terms("diffuse");
  EXPECT_TRUE(!d.ambient && d.diffuse && !d.specular);
  const Terms sa = parse_terms("specular,ambient");
  EXPECT_TRUE(sa.ambient && !sa.diffuse && sa.specular);
  const Terms none = parse_terms("none");
  EXPECT_TRUE(!none.ambient && !none.diffuse && !none.specular);
  EXPECT_CONTAINS(usage_error_of([] { parse_terms("ambient,difuse"); }), "did you mean 'diffuse'?");
  EXPECT_CONTAINS(usage_error_of([] { parse_terms("ambient,ambient"); }), "listed twice");
  EXPECT_THROW(parse_terms(""), UsageError);
  EXPECT_THROW(parse_terms("ambient,"), UsageError);
  EXPECT_THROW(parse_terms("none,ambient"), UsageError);
}

TEST(CompactParsers, LightAllFourForms) {
  const auto p = std::get<PointLight>(parse_light("point:1,2,3:0.5,0.6,0.7"));
  EXPECT_EQ(p.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(p.color, glm::vec3(0.5f, 0.6f, 0.7f));
  EXPECT_EQ(p.attenuation, glm::vec3(1, 0, 0));
  const auto pa = std::get<PointLight>(parse_light("point:1,2,3:1,1,1:1,0.5,0.25"));
  EXPECT_EQ(pa.attenuation, glm::vec3(1, 0.5f, 0.25f));

  const auto d = std::get<DirectionalLight>(parse_light("dir:0,1,1:0.2,0.2,0.3"));
  EXPECT_EQ(d.direction, glm::vec3(0, 1, 1));
  EXPECT_EQ(d.color, glm::vec3(0.2f, 0.2f, 0.3f));

  const auto s = std::get<SpotLight>(parse_light("spot:0,5,0:0,-1,0:1,1,1:30"));
  EXPECT_EQ(s.position, glm::vec3(0, 5, 0));
  EXPECT_EQ(s.axis, glm::vec3(0, -1, 0));
  EXPECT_EQ(s.cutoff_deg, 30.0f);
  EXPECT_EQ(s.exponent, 0.0f);
  EXPECT_EQ(std::get<SpotLight>(parse_light("spot:0,5,0:0,-1,0:1,1,1:45:16")).exponent, 16.0f);
  EXPECT_EQ(std::get<SpotLight>(parse_light("spot:0,5,0:0,-1,0:1,1,1:180")).cutoff_deg, 180.0f);

  const auto a = std::get<AreaLight>(parse_light("area:0,4,0:2,0,0:0,0,2:3,3,3"));
  EXPECT_EQ(a.center, glm::vec3(0, 4, 0));
  EXPECT_EQ(a.u, glm::vec3(2, 0, 0));
  EXPECT_EQ(a.v, glm::vec3(0, 0, 2));
  EXPECT_EQ(a.color, glm::vec3(3.0f));
  EXPECT_EQ(a.samples_u, AreaLight{}.samples_u);
  const auto an = std::get<AreaLight>(parse_light("area:0,4,0:2,0,0:0,0,2:3,3,3:2,8"));
  EXPECT_EQ(an.samples_u, 2);
  EXPECT_EQ(an.samples_v, 8);
}

TEST(CompactParsers, LightMalformed) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "unknown light type"},
      {"pont:1,2,3:1,1,1", "did you mean 'point'?"},
      {"point", "expected point:X,Y,Z:R,G,B[:KC,KL,KQ]"},
      {"point:1,2,3", "expected point:X,Y,Z:R,G,B"},
      {"point:1,2,3:1,1,1:1,0,0:9", "expected point:"},
      {"point:1,2:1,1,1", "position: expected X,Y,Z"},
      {"point:1,2,3x:1,1,1", "'3x' is not a number"},
      {"point:1,2,3:1,1,1x", "not a number"},
      {"point:nan,0,0:1,1,1", "not a finite number"},
      {"point:1e999,0,0:1,1,1", "out of the float range"},
      {"point:0,0,0:1,-1,1", "color must be finite and >= 0"},
      {"point:0,0,0:1,1,1:0,0,0", "must not all be 0"},
      {"point:0,0,0:1,1,1:1,-1,0", ">= 0"},
      {"dir:0,0,0:1,1,1", "direction must not be the zero vector"},
      {"dir:0,0,1", "expected dir:X,Y,Z:R,G,B"},
      {"dir:0,0,1:1,1,1:1,0,0", "expected dir:"},
      {"spot:0,0,0:0,0,-1:1,1,1", "expected spot:X,Y,Z:AX,AY,AZ:R,G,B:CUTOFF_DEG[:EXPONENT]"},
      {"spot:0,0,0:0,0,0:1,1,1:30", "axis must not be the zero vector"},
      {"spot:0,0,0:0,0,-1:1,1,1:95", "cutoff must be in (0, 90]"},
      {"spot:0,0,0:0,0,-1:1,1,1:0", "cutoff must be in (0, 90]"},
      {"spot:0,0,0:0,0,-1:1,1,1:30:-2", "exponent must be finite and >= 0"},
      {"spot:0,0,0:0,0,-1:1,1,1:30deg", "not a number"},
      {"area:0,0,0:1,0,0:0,0,1", "expected area:CX,CY,CZ:UX,UY,UZ:VX,VY,VZ:R,G,B[:NU,NV]"},
      {"area:0,0,0:1,0,0:2,0,0:1,1,1", "not parallel"},
      {"area:0,0,0:0,0,0:0,0,1:1,1,1", "not parallel"},
      {"area:0,0,0:1,0,0:0,0,1:1,1,1:4", "samples must be NU,NV"},
      {"area:0,0,0:1,0,0:0,0,1:1,1,1:0,4", "samples (u) must be in [1, 64]"},
      {"area:0,0,0:1,0,0:0,0,1:1,1,1:4,65", "samples (v) must be in [1, 64]"},
      {"area:0,0,0:1,0,0:0,0,1:1,1,1:4,2.5", "not an integer"},
  };
  for (const auto& [text, message] : cases) {
    const std::string msg = usage_error_of([&] { parse_light(text); });
    EXPECT_CONTAINS(msg, message) << "input '" << text << "'";
    EXPECT_CONTAINS(msg, "--light");
  }
}

TEST(CompactParsers, LocaleIndependent) {
  // A C++ global locale with a decimal comma, and a C locale with one if the
  // system has such a locale installed: neither may change what "1.5" means.
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };
  const std::locale saved = std::locale::global(std::locale(std::locale::classic(), new Comma));
  const std::string saved_c = std::setlocale(LC_NUMERIC, nullptr);
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "ru_RU.UTF-8"})
    if (std::setlocale(LC_NUMERIC, name)) break;
  const glm::vec3 v = parse_vec3("1.5,-0.25,3e-2", "--eye");
  const auto light = std::get<SpotLight>(parse_light("spot:0,1.5,0:0,-1,0:0.5,0.5,0.5:22.5:1.5"));
  const bool comma_rejected = [] {
    try {
      parse_vec3("1,5,2,3", "--eye");  // four numbers in any locale
    } catch (const UsageError&) {
      return true;
    }
    return false;
  }();
  std::setlocale(LC_NUMERIC, saved_c.c_str());
  std::locale::global(saved);
  EXPECT_EQ(v, glm::vec3(1.5f, -0.25f, 0.03f));
  EXPECT_EQ(light.cutoff_deg, 22.5f);
  EXPECT_EQ(light.exponent, 1.5f);
  EXPECT_TRUE(comma_rejected);
}

// ---------------------------------------------------------------------------

namespace {

// Every corner of `b` inside the clip volume of camera `c`.
void expect_corners_visible(const Bounds& b, const Camera& c, float aspect) {
  const glm::mat4 vp = c.projection(aspect) * c.view();
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
    const glm::vec4 p = vp * glm::vec4(corner, 1.0f);
    ASSERT_GT(p.w, 0.0f);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(p[k]), p.w) << "corner " << i << " axis " << k << " aspect " << aspect;
    }
  }
}

}  // namespace

TEST(SceneFile, FrameBoundsKeepsEveryCornerInView) {
  const Bounds boxes[] = {
      {glm::vec3(-1), glm::vec3(1), false},
      {glm::vec3(-1, -2, -0.5f), glm::vec3(3, 1, 2), false},
      {glm::vec3(10, 10, 10), glm::vec3(10.5f, 30, 10.1f), false},  // tall and off-center
      {glm::vec3(-5, 0, -5), glm::vec3(5, 0, 5), false},            // flat
      {glm::vec3(2, 2, 2), glm::vec3(2, 2, 2), false},              // one point
  };
  for (const Bounds& b : boxes)
    for (float fov : {10.0f, 45.0f, 90.0f, 150.0f})
      for (float aspect : {0.25f, 0.75f, 1.0f, 16.0f / 9.0f, 4.0f}) {
        const Camera c = frame_bounds(b, fov, aspect);
        EXPECT_EQ(c.fov_y_deg, fov);
        EXPECT_GT(c.near, 0.0f);
        EXPECT_GT(c.far, c.near);
        EXPECT_LT(c.far / c.near, 2000.0f);  // depth precision
        EXPECT_EQ(c.target, 0.5f * (b.min + b.max));
        EXPECT_GT(c.eye.z, c.target.z);  // from +Z
        EXPECT_GT(c.eye.y, c.target.y);  // a little above
        expect_corners_visible(b, c, aspect);
      }
  EXPECT_THROW(frame_bounds(Bounds{}, 45.0f, 1.0f), UsageError);
  EXPECT_THROW(frame_bounds(boxes[0], 0.0f, 1.0f), UsageError);
  EXPECT_THROW(frame_bounds(boxes[0], 45.0f, 0.0f), UsageError);
}

TEST(SceneFile, DefaultLightsKeyAndFill) {
  const Bounds b{glm::vec3(-1), glm::vec3(1), false};
  const Camera c = frame_bounds(b, 45.0f, 1.0f);
  const auto lights = default_lights(c, b);
  ASSERT_EQ(lights.size(), 2u);
  const auto& key = std::get<PointLight>(lights[0]);
  const glm::vec3 to_key = key.position - c.target, to_eye = c.eye - c.target;
  const glm::vec3 right = glm::cross(c.up, to_eye);  // the camera looks along -to_eye
  EXPECT_GT(glm::dot(to_key, to_eye), 0.0f);                                   // in front
  EXPECT_GT(glm::dot(to_key, right), 0.0f);                                // right of the view
  EXPECT_GT(key.position.y, c.eye.y);                                          // above
  EXPECT_EQ(key.color, glm::vec3(1.0f));
  const auto& fill = std::get<DirectionalLight>(lights[1]);
  EXPECT_LT(fill.color.r, fill.color.b);  // bluish
  EXPECT_LT(fill.color.b, key.color.b);   // dimmer
  EXPECT_LT(glm::dot(fill.direction, right), 0.0f);  // from the other side
}

TEST(SceneFile, ResolveDefaults) {
  RenderSettings base;
  base.width = 320;
  base.height = 200;
  const ResolvedScene r = resolve_scene(SceneSpec{}, base, Limits{});
  EXPECT_EQ(r.scene.mesh.triangle_count(), 2u * 64 * 31);
  ASSERT_EQ(r.scene.mesh.materials.size(), 1u);
  EXPECT_EQ(r.scene.mesh.materials[0].ka, Material{}.ka);
  EXPECT_EQ(r.scene.ambient, glm::vec3(1.0f));
  EXPECT_EQ(r.scene.background, glm::vec3(0.0f));
  EXPECT_EQ(r.scene.lights.size(), 2u);
  EXPECT_EQ(r.settings.width, 320);
  EXPECT_EQ(r.settings.lighting, "blinn-phong");
  EXPECT_EQ(r.scene.camera.target, glm::vec3(0.0f));
  // The default model is a unit sphere: framed by its tight radius, every
  // vertex is in view (its bounding box corners need not be).
  const glm::mat4 vp = r.scene.camera.projection(320.0f / 200.0f) * r.scene.camera.view();
  for (const glm::vec3& v : r.scene.mesh.positions) {
    const glm::vec4 p = vp * glm::vec4(v, 1.0f);
    ASSERT_GT(p.w, 0.0f);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(p[k]), p.w) << "vertex axis " << k;
  }
}

TEST(SceneFile, ResolveAppliesTheSpec) {
  SceneSpec s = parse_scene_json_text(R"({
    "camera": {"eye": [0, 0, 30]},
    "image": {"width": 64, "height": 64, "background": 0.5},
    "shading": {"mode": "flat", "lighting": "lambert", "terms": ["diffuse"], "cull_back_faces": true},
    "ambient": [0.2, 0.2, 0.2],
    "material": {"kd": [1, 0, 0], "shininess": 5},
    "lights": [{"type": "directional", "direction": [0, 0, 1]}],
    "transform": {"translate": [0, 0, 1]}
  })", "s.json");
  const ResolvedScene r = resolve_scene(s, RenderSettings{}, Limits{});
  EXPECT_EQ(r.settings.width, 64);
  EXPECT_EQ(r.settings.shading, Shading::flat);
  EXPECT_EQ(r.settings.lighting, "lambert");
  EXPECT_FALSE(r.settings.terms.ambient);
  EXPECT_TRUE(r.settings.cull_back_faces);
  EXPECT_EQ(r.scene.mesh.materials[0].kd, glm::vec3(1, 0, 0));
  EXPECT_EQ(r.scene.mesh.materials[0].shininess, 5.0f);
  EXPECT_EQ(r.scene.mesh.materials[0].ks, Material{}.ks);  // not overridden
  EXPECT_EQ(r.scene.lights.size(), 1u);
  EXPECT_EQ(r.scene.ambient, glm::vec3(0.2f));
  EXPECT_EQ(r.scene.background, glm::vec3(0.5f));
  // Only the eye was given: target framed on the moved sphere, and near/far
  // follow the far-away eye so the sphere is still between them.
  EXPECT_EQ(r.scene.camera.eye, glm::vec3(0, 0, 30));
  EXPECT_EQ(r.scene.camera.target, glm::vec3(0, 0, 1));
  EXPECT_LT(r.scene.camera.near, 28.0f);
  EXPECT_GT(r.scene.camera.far, 30.0f);
}

TEST(SceneFile, ResolveRejectsBadCombinations) {
  auto reject = [](SceneSpec s, const char* message, Limits limits = {}) {
    EXPECT_CONTAINS(usage_error_of([&] { resolve_scene(s, RenderSettings{}, limits); }), message);
  };
  SceneSpec s;
  s.width = 16385;
  reject(s, "--max-size");
  Limits small;
  small.max_image_side = 100;
  s.width = 101;
  reject(s, "[1, 100]", small);
  s = {};
  s.height = 0;
  reject(s, "out of range");
  s = {};
  s.lighting = "blin-phong";
  reject(s, "did you mean 'blinn-phong'?");
  s = {};
  s.near = 5.0f;
  s.far = 4.0f;
  reject(s, "far distance must be greater than near");
  s = {};
  s.eye = glm::vec3(0, 5, 0);
  s.up = glm::vec3(0, 1, 0);
  reject(s, "parallel to the view direction");
  s = {};
  s.eye = glm::vec3(0, 0, 0);
  s.target = glm::vec3(0, 0, 0);
  reject(s, "must differ");
  s = {};
  s.lights = std::vector<Light>{SpotLight{glm::vec3(0), glm::vec3(0, 0, -1), glm::vec3(1), 120.0f}};
  reject(s, "light 0 (spot): cutoff");
  s = {};
  s.material.has_shininess = true;
  s.material.shininess = -1;
  reject(s, "shininess");
  s = {};
  Limits tiny_memory;
  tiny_memory.max_memory_bytes = 1 << 20;
  reject(s, "--max-memory-mb", tiny_memory);
  // Looking straight down without an explicit up: a fallback up is chosen.
  s = {};
  s.eye = glm::vec3(0, 5, 0);
  EXPECT_NO_THROW(resolve_scene(s, RenderSettings{}, Limits{}));
}

TEST(SceneFile, DocumentedExampleParses) {
  // docs/scene-format.md's complete example must stay valid.
  std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/docs/scene-format.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = doc.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const SceneSpec s = parse_scene_json_text(doc.substr(begin + 8, end - begin - 8), "/docs/example.json");
  EXPECT_EQ(s.lights->size(), 4u);
  EXPECT_TRUE(s.model_transform.has_value());
}

TEST(SceneFile, TexturesKeyTurnsTextureMapsOff) {
  EXPECT_FALSE(parse_scene_json_text("{}", "s.json").textures.has_value());
  const SceneSpec off = parse_scene_json_text(R"({"textures": false})", "s.json");
  ASSERT_TRUE(off.textures.has_value());
  EXPECT_FALSE(*off.textures);
  EXPECT_TRUE(*parse_scene_json_text(R"({"textures": true})", "s.json").textures);
  EXPECT_CONTAINS(error_of(R"({"textures": "no"})"), "textures");
  EXPECT_CONTAINS(error_of(R"({"texture": false})"), "did you mean 'textures'?");
  SceneSpec base = off;
  merge_spec(base, SceneSpec{});
  EXPECT_FALSE(*base.textures);  // an unset key does not win
  // Settings and loader both follow it: a model whose texture cannot be read
  // warns with textures on and says nothing with them off (the file is not opened).
  const fs::path dir = fs::temp_directory_path() / ("shadelab_textures_key_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n";
  std::ofstream(dir / "m.mtl") << "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd junk.png\n";
  std::ofstream(dir / "junk.png") << "junk";
  SceneSpec s;
  s.model = (dir / "m.obj").string();
  const ResolvedScene on = resolve_scene(s, RenderSettings{}, Limits{});
  EXPECT_TRUE(on.settings.textures);
  ASSERT_EQ(on.warnings.size(), 1u);
  EXPECT_CONTAINS(on.warnings[0], "junk.png: not a PNG or JPEG texture");
  s.textures = false;
  const ResolvedScene r = resolve_scene(s, RenderSettings{}, Limits{});
  EXPECT_FALSE(r.settings.textures);
  EXPECT_TRUE(r.warnings.empty());
  fs::remove_all(dir);
}
