// The illumination equation, term by term, against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "illumination/lights.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"

using namespace shadelab;
using glm::vec3;

namespace {

// Shades one point through the registered kernel of `model`.
vec3 shade_one(const char* model, vec3 p, vec3 n, vec3 eye, const ShadeMaterial& mat, const std::vector<Light>& lights) {
  ShadeEnv env;
  env.eye = eye;
  prepare_lights(lights, env.lights);
  ShadeBatch b;
  b.px[0] = p.x, b.py[0] = p.y, b.pz[0] = p.z;
  b.nx[0] = n.x, b.ny[0] = n.y, b.nz[0] = n.z;
  const IlluminationModel* e = find_illumination_model(model);
  EXPECT_NE(e, nullptr);
  ShadeMaterial with_defaults = mat;
  with_defaults.params = model_param_values(*e, {});  // the model's declared defaults
  e->shade(env, with_defaults, b, 1);
  return {b.r[0], b.g[0], b.b[0]};
}

ShadeMaterial mat(vec3 ambient, vec3 kd, vec3 ks, float m) {
  ShadeMaterial s;
  s.ambient = ambient, s.kd = kd, s.ks = ks, s.m = m;
  return s;
}

}  // namespace

// Every file in src/illumination/models/ is a registered built-in model
// (named as the file, '_' -> '-'), and nothing else is built in: the static
// library keeps every model (see src/CMakeLists.txt).
TEST(Illumination, EveryModelFileIsRegistered) {
  std::set<std::string> files;
  for (const auto& f : std::filesystem::directory_iterator(std::filesystem::path(SHADELAB_SOURCE_DIR) / "src/illumination/models")) {
    std::string stem = f.path().stem().string();
    for (char& c : stem) c = c == '_' ? '-' : c;
    if (f.path().extension() == ".cpp") files.insert(stem);
  }
  std::set<std::string> builtin;
  for (const auto& m : illumination_models())
    if (m.origin == "built-in") builtin.insert(m.name);
  EXPECT_EQ(builtin, files);
  EXPECT_TRUE(has_illumination_model(RenderSettings{}.lighting));  // the default exists
  EXPECT_FALSE(has_illumination_model("gooch"));
}

TEST(Illumination, DeclaredParamsAreListedWithValidDefaults) {
  for (const auto& m : illumination_models()) {
    std::set<std::string> names;
    for (const auto& p : m.params) {
      EXPECT_TRUE(names.insert(p.name).second) << m.name << ": " << p.name << " declared twice";
      EXPECT_EQ(model_param_problem(p, p.default_value), "") << m.name;
      EXPECT_NE(model_param_problem(p, std::nextafter(p.min_value, -1e30f)), "") << m.name << " " << p.name;
      EXPECT_NE(model_param_problem(p, std::nextafter(p.max_value, 1e30f)), "") << m.name << " " << p.name;
      EXPECT_NE(model_param_problem(p, NAN), "") << m.name;
      EXPECT_FALSE(p.summary.empty());
    }
  }
}

TEST(Illumination, ParamValuesCheckNamesAndRanges) {
  const IlluminationModel* ct = find_illumination_model("cook-torrance");
  ASSERT_NE(ct, nullptr);
  EXPECT_EQ(model_param_values(*ct, {}).value[0], 0.5f);  // the default
  EXPECT_EQ(model_param_values(*ct, {{"roughness", 0.25f}}).value[0], 0.25f);
  try {
    model_param_values(*ct, {{"rougness", 0.25f}});
    FAIL() << "an unknown parameter was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'roughness'?"), std::string::npos) << e.what();
  }
  try {
    model_param_values(*ct, {{"roughness", 0.0f}});
    FAIL() << "roughness 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("roughness = 0 is out of range (0, 1]"), std::string::npos) << e.what();
  }
  // A non-strict (MTL) parameter applies only where the model declares it.
  const IlluminationModel* bp = find_illumination_model("blinn-phong");
  ASSERT_NE(bp, nullptr);
  EXPECT_NO_THROW(model_param_values(*bp, {{"roughness", 0.3f, false}}));
  EXPECT_THROW(model_param_values(*bp, {{"roughness", 0.3f, true}}), std::invalid_argument);
}

TEST(Illumination, AmbientTermIsKaTimesIa) {
  // Only k_a I_a: 0.25 * (1, 0.5, 0.2) folded into ambient.
  const vec3 c = shade_one("blinn-phong", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0.25f, 0.125f, 0.05f), vec3(0), vec3(0), 10), {});
  EXPECT_FLOAT_EQ(c.r, 0.25f);
  EXPECT_FLOAT_EQ(c.g, 0.125f);
  EXPECT_FLOAT_EQ(c.b, 0.05f);
}

TEST(Illumination, DiffuseTermIsKdIjCosTheta) {
  // Directional light at 60 degrees from the normal: n.l = 0.5.
  const vec3 l(std::sin(1.0471976f), 0, std::cos(1.0471976f));
  const vec3 c = shade_one("lambert", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(0.8f, 0.4f, 0.2f), vec3(0), 1),
                           {DirectionalLight{l, vec3(1.0f, 0.5f, 1.0f)}});
  EXPECT_NEAR(c.r, 0.8f * 1.0f * 0.5f, 1e-6);
  EXPECT_NEAR(c.g, 0.4f * 0.5f * 0.5f, 1e-6);
  EXPECT_NEAR(c.b, 0.2f * 1.0f * 0.5f, 1e-6);
}

TEST(Illumination, BlinnPhongSpecularUsesHalfVector) {
  // Eye along the normal, light at 60 degrees: h is at 30 degrees, h.n = cos 30.
  const vec3 l(std::sin(1.0471976f), 0, std::cos(1.0471976f));
  const float m = 8;
  const vec3 c = shade_one("blinn-phong", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(0), vec3(1), m),
                           {DirectionalLight{l, vec3(1)}});
  EXPECT_NEAR(c.r, std::pow(std::cos(0.5235988), m), 2e-6);
}

TEST(Illumination, PhongSpecularUsesMirrorVector) {
  // r is l mirrored about n (at -60 degrees); eye along the normal: r.e = cos 60 = 0.5.
  const vec3 l(std::sin(1.0471976f), 0, std::cos(1.0471976f));
  const vec3 c = shade_one("phong", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(0), vec3(1), 3),
                           {DirectionalLight{l, vec3(1)}});
  EXPECT_NEAR(c.r, 0.125f, 2e-6);
}

TEST(Illumination, NoSpecularWhereLightIsBehindTheSurface) {
  // n.l < 0 but h.n > 0 (eye in front): every model must give exactly 0.
  for (const auto& info : illumination_models()) {
    const vec3 l = glm::normalize(vec3(1, 0, -0.2f));
    const vec3 c = shade_one(info.name.c_str(), vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(1), vec3(1), 1),
                             {DirectionalLight{l, vec3(1)}});
    EXPECT_EQ(c, vec3(0)) << info.name;
  }
}

TEST(Illumination, PointLightUsesLocalDirectionAndAttenuation) {
  // Light 2 units above the point: n.l = 1, distance 2, attenuation 1/(1 + 0.5*2 + 0.25*4) = 1/3.
  PointLight pl{vec3(0, 0, 2), vec3(0.9f), vec3(1, 0.5f, 0.25f)};
  const vec3 c = shade_one("lambert", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(1), vec3(0), 1), {pl});
  EXPECT_NEAR(c.r, 0.3f, 1e-6);
  // Moved sideways to (2,0,2): n.l = cos 45, no attenuation.
  pl = PointLight{vec3(2, 0, 2), vec3(1), vec3(1, 0, 0)};
  EXPECT_NEAR(shade_one("lambert", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0), vec3(1), vec3(0), 1), {pl}).r,
              std::sqrt(0.5f), 1e-6);
}

TEST(Illumination, SpotLightConeAndExponent) {
  // Spot at (0,0,2) pointing down -Z with a 30 degree cutoff and exponent 2.
  SpotLight s;
  s.position = vec3(0, 0, 2), s.axis = vec3(0, 0, -1), s.color = vec3(1), s.cutoff_deg = 30, s.exponent = 2;
  const ShadeMaterial m = mat(vec3(0), vec3(1), vec3(0), 1);
  // On the axis: factor 1, n.l = 1.
  EXPECT_NEAR(shade_one("lambert", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), m, {s}).r, 1.0f, 1e-6);
  // 20 degrees off axis: cos(20)^2 * n.l (n.l = cos 20).
  const float x = 2.0f * std::tan(0.34906585f);
  EXPECT_NEAR(shade_one("lambert", vec3(x, 0, 0), vec3(0, 0, 1), vec3(0, 0, 5), m, {s}).r, std::pow(std::cos(0.34906585f), 3.0f), 1e-5);
  // 40 degrees off axis: outside the cone.
  const float x2 = 2.0f * std::tan(0.6981317f);
  EXPECT_EQ(shade_one("lambert", vec3(x2, 0, 0), vec3(0, 0, 1), vec3(0, 0, 5), m, {s}).r, 0.0f);
}

TEST(Illumination, AreaLightIsTheMeanOfItsGridSamples) {
  AreaLight a;
  a.center = vec3(0, 0, 2), a.u = vec3(2, 0, 0), a.v = vec3(0, 2, 0), a.color = vec3(1), a.samples_u = 2, a.samples_v = 2;
  const ShadeMaterial m = mat(vec3(0), vec3(1), vec3(0), 1);
  // Samples at (+-0.5, +-0.5, 2), each 1/4: n.l = 2 / sqrt(0.5 + 4) for all four.
  EXPECT_NEAR(shade_one("lambert", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), m, {a}).r, 2.0f / std::sqrt(4.5f), 1e-6);
}

TEST(Illumination, SumIsClampedToOne) {
  const vec3 c = shade_one("blinn-phong", vec3(0), vec3(0, 0, 1), vec3(0, 0, 5), mat(vec3(0.5f), vec3(1), vec3(1), 1),
                           {DirectionalLight{vec3(0, 0, 1), vec3(2)}});
  EXPECT_EQ(c, vec3(1.0f));
}

TEST(Illumination, DarkLightsAreDroppedAtPreparation) {
  std::vector<PreparedLight> out;
  prepare_lights({PointLight{vec3(1), vec3(0), vec3(1, 0, 0)}, DirectionalLight{vec3(0, 0, 1), vec3(0.5f)}}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, PreparedLight::directional);
}

TEST(Illumination, Pow01MatchesStdPowAcrossShininess) {
  for (float m : {0.0f, 0.5f, 1.0f, 7.0f, 40.0f, 128.0f, 1000.0f, 10000.0f})
    for (int i = 0; i <= 1000; ++i) {
      const float x = static_cast<float>(i) / 1000.0f;
      ASSERT_NEAR(pow01(x, m), std::pow(static_cast<double>(x), static_cast<double>(m)), 2e-7) << "x=" << x << " m=" << m;
    }
  EXPECT_EQ(pow01(0.0f, 0.0f), 1.0f);  // as std::pow
  EXPECT_EQ(pow01(0.0f, 2.0f), 0.0f);
  EXPECT_EQ(pow01(1.0f, 1e4f), 1.0f);
}

TEST(Illumination, ZeroLengthHalfVectorGivesNoNaN) {
  // Light exactly opposite the eye: l + e = 0.
  const vec3 c = shade_one("blinn-phong", vec3(0), vec3(1, 0, 0), vec3(0, 0, 5), mat(vec3(0), vec3(1), vec3(1), 10),
                           {DirectionalLight{vec3(0, 0, -1), vec3(1)}});
  EXPECT_FALSE(std::isnan(c.r));
  EXPECT_EQ(c, vec3(0));
}
