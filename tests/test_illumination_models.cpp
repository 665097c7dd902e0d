// One harness over every registered illumination model: the built-ins, and
// the example's Minnaert model loaded as a plugin (tests/CMakeLists.txt
// builds it from examples/custom-model/minnaert.cpp). Nothing here lists the
// models; a model without an independent reference below is reported as
// unchecked (skipped), not passed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <random>

#include <glm/geometric.hpp>

#include "illumination/lights.h"
#include "registered_models.h"
#include "shadelab/analytic.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/generators.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"

using namespace shadelab;
using glm::dvec3;
using glm::vec3;

namespace {

using shadelab::testing::models_under_test;
using shadelab::testing::model_test_name;

const IlluminationModel& model_named(const std::string& name) {
  const IlluminationModel* m = find_illumination_model(name);
  if (!m) throw std::logic_error("not registered: " + name);
  return *m;
}

// A value just inside an open bound, the bound itself when closed.
float low_edge(const IlluminationParamInfo& p) { return p.min_open ? std::nextafter(p.min_value, p.max_value) : p.min_value; }
float high_edge(const IlluminationParamInfo& p) { return p.max_open ? std::nextafter(p.max_value, p.min_value) : p.max_value; }

// Parameter sets across the declared ranges: every edge combination's
// corners (low, high) and random interior values.
std::vector<ModelParams> param_sets(const IlluminationModel& m, std::mt19937& rng) {
  std::vector<ModelParams> out;
  const auto& decl = m.info.params;
  ModelParams defaults;
  for (std::size_t i = 0; i < decl.size(); ++i) defaults.value[i] = decl[i].default_value;
  out.push_back(defaults);
  for (std::size_t i = 0; i < decl.size(); ++i) {
    ModelParams lo = defaults, hi = defaults;
    lo.value[i] = low_edge(decl[i]);
    hi.value[i] = high_edge(decl[i]);
    out.push_back(lo);
    out.push_back(hi);
  }
  for (int t = 0; t < 6 && !decl.empty(); ++t) {
    ModelParams p = defaults;
    for (std::size_t i = 0; i < decl.size(); ++i)
      p.value[i] = std::uniform_real_distribution<float>(low_edge(decl[i]), high_edge(decl[i]))(rng);
    out.push_back(p);
  }
  return out;
}

vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  for (;;) {
    const vec3 v(g(rng), g(rng), g(rng));
    if (glm::dot(v, v) > 1e-6f) return glm::normalize(v);
  }
}

// One batch: lane i has normal n[i] and sees the eye along e[i] (the eye at
// the origin, the point at -5 e[i]); one directional light of intensity 1
// along l. No ambient term, so the outputs are exactly the model's parts.
struct Lanes {
  ShadeBatch in;
  ShadeEnv env;
  std::vector<vec3> n, e;
  int count = kShadeBatch;
};

Lanes random_lanes(std::mt19937& rng, vec3 l) {
  Lanes s;
  s.env.eye = vec3(0.0f);
  prepare_lights({DirectionalLight{l, vec3(1.0f)}}, s.env.lights);
  for (int i = 0; i < kShadeBatch; ++i) {
    const vec3 n = random_unit(rng), e = random_unit(rng);
    s.n.push_back(n), s.e.push_back(e);
    s.in.nx[i] = n.x, s.in.ny[i] = n.y, s.in.nz[i] = n.z;
    s.in.px[i] = -5.0f * e.x, s.in.py[i] = -5.0f * e.y, s.in.pz[i] = -5.0f * e.z;
  }
  return s;
}

ShadeMaterial material(const ModelParams& p) {
  ShadeMaterial m;
  m.kd = vec3(0.8f, 0.5f, 0.2f), m.ks = vec3(0.6f, 0.4f, 0.9f), m.m = 40.0f, m.params = p;
  return m;
}

// ---- independent references, written from the formulas in double -------------

struct RefParts {
  dvec3 diffuse, specular;
};
using Reference = std::function<RefParts(dvec3 n, dvec3 l, dvec3 e, dvec3 kd, dvec3 ks, double m, const ModelParams& p)>;

double blinn_phong_spec(dvec3 n, dvec3 l, dvec3 e, double m) {
  if (glm::dot(n, l) <= 0) return 0;
  const dvec3 h = glm::normalize(l + e);
  return std::pow(std::max(glm::dot(h, n), 0.0), m);
}

const std::map<std::string, Reference>& references() {
  static const std::map<std::string, Reference> refs = {
      {"blinn-phong",
       [](dvec3 n, dvec3 l, dvec3 e, dvec3 kd, dvec3 ks, double m, const ModelParams&) {
         return RefParts{kd * std::max(glm::dot(n, l), 0.0), ks * blinn_phong_spec(n, l, e, m)};
       }},
      {"phong",
       [](dvec3 n, dvec3 l, dvec3 e, dvec3 kd, dvec3 ks, double m, const ModelParams&) {
         const double nl = glm::dot(n, l);
         const dvec3 r = 2.0 * nl * n - l;
         const double s = nl > 0 ? std::pow(std::clamp(glm::dot(r, e), 0.0, 1.0), m) : 0.0;
         return RefParts{kd * std::max(nl, 0.0), ks * s};
       }},
      {"lambert",
       [](dvec3 n, dvec3 l, dvec3, dvec3 kd, dvec3, double, const ModelParams&) {
         return RefParts{kd * std::max(glm::dot(n, l), 0.0), dvec3(0)};
       }},
      {"oren-nayar",
       [](dvec3 n, dvec3 l, dvec3 e, dvec3 kd, dvec3 ks, double m, const ModelParams& p) {
         const double sigma = p[0], s2 = sigma * sigma;
         const double A = 1 - 0.5 * s2 / (s2 + 0.33), B = 0.45 * s2 / (s2 + 0.09);
         const double ti = std::acos(std::clamp(glm::dot(n, l), -1.0, 1.0));
         const double tr = std::acos(std::clamp(glm::dot(n, e), -1.0, 1.0));
         const double alpha = std::max(ti, tr), beta = std::min(ti, tr);
         const dvec3 lt = l - glm::dot(n, l) * n, et = e - glm::dot(n, e) * n;
         const double cos_dphi =
             glm::length(lt) > 0 && glm::length(et) > 0 ? glm::dot(lt, et) / (glm::length(lt) * glm::length(et)) : 0.0;
         const double nl = std::max(glm::dot(n, l), 0.0);
         const double w = nl > 0 ? nl * (A + B * std::max(0.0, cos_dphi) * std::sin(alpha) * std::tan(beta)) : 0.0;
         return RefParts{kd * w, ks * blinn_phong_spec(n, l, e, m)};
       }},
      {"cook-torrance",
       [](dvec3 n, dvec3 l, dvec3 e, dvec3 kd, dvec3 ks, double, const ModelParams& p) {
         const double nl = glm::dot(n, l), ne = glm::dot(n, e);
         RefParts out{kd * std::max(nl, 0.0), dvec3(0)};
         if (!(nl > 0 && ne > 0)) return out;
         const double alpha = std::max(double(p[0]) * p[0], 1e-4);  // the model's documented floor
         const dvec3 h = glm::normalize(l + e);
         const double nh = glm::dot(n, h), a2 = alpha * alpha;
         const double D = a2 / (M_PI * std::pow(nh * nh * (a2 - 1) + 1, 2));
         const double k = alpha / 2;
         auto g1 = [k](double x) { return x / (x * (1 - k) + k); };
         const double G = g1(nl) * g1(ne);
         const double c = std::pow(1 - std::clamp(glm::dot(h, e), 0.0, 1.0), 5);
         const dvec3 F = ks + (dvec3(1) - ks) * c;
         out.specular = F * (D * G / (4 * ne));
         return out;
       }},
  };
  return refs;
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

}  // namespace

INSTANTIATE_TEST_SUITE_P(Registry, EveryModel, ::testing::ValuesIn(models_under_test()),
                         [](const auto& info) { return model_test_name(info.param); });

// Finite, non-negative parts for random unit vectors and parameters across
// the declared range, edges included; the clamped color in [0, 1].
TEST_P(EveryModel, FiniteNonNegativeAndClampedForAnyVectorsAndParams) {
  const IlluminationModel& m = model_named(GetParam());
  std::mt19937 rng(7);
  for (const ModelParams& p : param_sets(m, rng))
    for (int trial = 0; trial < 8; ++trial) {
      Lanes s = random_lanes(rng, random_unit(rng));
      ShadeBatch parts = s.in, color = s.in;
      ShadeSpecular spec;
      m.shade_split(s.env, material(p), parts, spec, s.count);
      m.shade(s.env, material(p), color, s.count);
      for (int i = 0; i < s.count; ++i) {
        for (float v : {parts.r[i], parts.g[i], parts.b[i], spec.r[i], spec.g[i], spec.b[i]}) {
          ASSERT_TRUE(std::isfinite(v)) << "lane " << i << " p0=" << p[0];
          ASSERT_GE(v, 0.0f) << "lane " << i << " p0=" << p[0];
        }
        for (float v : {color.r[i], color.g[i], color.b[i]}) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << v;
      }
    }
}

// Where n.l <= 0 the light is behind the surface: no diffuse, no specular.
TEST_P(EveryModel, NoLightFromBehind) {
  const IlluminationModel& m = model_named(GetParam());
  std::mt19937 rng(11);
  for (const ModelParams& p : param_sets(m, rng))
    for (int trial = 0; trial < 4; ++trial) {
      const vec3 l = random_unit(rng);
      Lanes s = random_lanes(rng, l);
      for (int i = 0; i < s.count; ++i) {  // turn every normal away from l
        vec3 n = s.n[i];
        if (glm::dot(n, l) > 0) n = -n;
        s.in.nx[i] = n.x, s.in.ny[i] = n.y, s.in.nz[i] = n.z;
      }
      ShadeBatch parts = s.in;
      ShadeSpecular spec;
      m.shade_split(s.env, material(p), parts, spec, s.count);
      for (int i = 0; i < s.count; ++i)
        for (float v : {parts.r[i], parts.g[i], parts.b[i], spec.r[i], spec.g[i], spec.b[i]}) ASSERT_EQ(v, 0.0f) << "lane " << i;
    }
}

// The float kernel against the formula evaluated in double at the same inputs.
TEST_P(EveryModel, MatchesAnIndependentDoublePrecisionReference) {
  const auto it = references().find(GetParam());
  if (it == references().end())
    GTEST_SKIP() << "UNCHECKED: no independent reference for '" << GetParam() << "' in " << __FILE__;
  const IlluminationModel& m = model_named(GetParam());
  std::mt19937 rng(3);
  int compared = 0;
  for (const ModelParams& p : param_sets(m, rng))
    for (int trial = 0; trial < 6; ++trial) {
      const vec3 l = random_unit(rng);
      Lanes s = random_lanes(rng, l);
      const ShadeMaterial mat = material(p);
      ShadeBatch parts = s.in;
      ShadeSpecular spec;
      m.shade_split(s.env, mat, parts, spec, s.count);
      for (int i = 0; i < s.count; ++i) {
        // The kernel's own e and l (float) are the inputs of the reference.
        const vec3 ef = safe_normalize(s.env.eye - vec3(s.in.px[i], s.in.py[i], s.in.pz[i]));
        const RefParts want = it->second(dvec3(s.n[i]), dvec3(s.env.lights[0].direction), dvec3(ef), dvec3(mat.kd),
                                         dvec3(mat.ks), mat.m, p);
        const dvec3 got_d(parts.r[i], parts.g[i], parts.b[i]), got_s(spec.r[i], spec.g[i], spec.b[i]);
        for (int c = 0; c < 3; ++c) {
          ASSERT_NEAR(got_d[c], want.diffuse[c], 2e-5 + 1e-4 * std::fabs(want.diffuse[c])) << "diffuse lane " << i << " p0=" << p[0];
          ASSERT_NEAR(got_s[c], want.specular[c], 2e-5 + 1e-3 * std::fabs(want.specular[c]))
              << "specular lane " << i << " p0=" << p[0] << " n.l=" << glm::dot(s.n[i], l);
        }
        ++compared;
      }
    }
  EXPECT_GT(compared, 0);
}

// Terms switched off contribute nothing, whatever the model returns.
TEST_P(EveryModel, SwitchedOffTermsAreMasked) {
  const IlluminationModel& m = model_named(GetParam());
  std::mt19937 rng(5);
  Lanes s = random_lanes(rng, random_unit(rng));
  ShadeMaterial mat = material(ModelParams{});
  for (std::size_t i = 0; i < m.info.params.size(); ++i) mat.params.value[i] = m.info.params[i].default_value;
  ShadeMaterial no_diffuse = mat, no_specular = mat;
  no_diffuse.kd = vec3(0.0f);
  no_specular.ks = vec3(0.0f);
  ShadeBatch full = s.in, d_only = s.in, s_only = s.in;
  ShadeSpecular full_s, d_only_s, s_only_s;
  m.shade_split(s.env, mat, full, full_s, s.count);
  m.shade_split(s.env, no_specular, d_only, d_only_s, s.count);
  m.shade_split(s.env, no_diffuse, s_only, s_only_s, s.count);
  for (int i = 0; i < s.count; ++i) {
    EXPECT_EQ(d_only_s.r[i], 0.0f);
    EXPECT_EQ(s_only.r[i], 0.0f);
    EXPECT_EQ(d_only.r[i], full.r[i]);  // the other part is unchanged
    EXPECT_EQ(s_only_s.r[i], full_s.r[i]);
  }
}

// The combined kernel is the clamped sum of the split one's two parts.
TEST_P(EveryModel, SplitPartsSumToTheColor) {
  const IlluminationModel& m = model_named(GetParam());
  std::mt19937 rng(9);
  Lanes s = random_lanes(rng, random_unit(rng));
  ShadeMaterial mat = material(ModelParams{});
  for (std::size_t i = 0; i < m.info.params.size(); ++i) mat.params.value[i] = m.info.params[i].default_value;
  mat.ambient = vec3(0.05f, 0.1f, 0.02f);
  ShadeBatch color = s.in, parts = s.in;
  ShadeSpecular spec;
  m.shade(s.env, mat, color, s.count);
  m.shade_split(s.env, mat, parts, spec, s.count);
  for (int i = 0; i < s.count; ++i) {
    EXPECT_NEAR(color.r[i], std::clamp(parts.r[i] + spec.r[i], 0.0f, 1.0f), 1e-6f);
    EXPECT_NEAR(color.b[i], std::clamp(parts.b[i] + spec.b[i], 0.0f, 1.0f), 1e-6f);
  }
}

// On the analytic sphere, Phong shading converges to the per-pixel exact
// render as the tessellation grows (silhouette pixels aside).
TEST_P(EveryModel, PhongModeConvergesToTheAnalyticSphere) {
  const AnalyticShape sphere;  // unit sphere at the origin
  Scene scene;
  Material mat;
  mat.kd = vec3(0.8f, 0.3f, 0.2f), mat.ks = vec3(0.6f), mat.shininess = 40;
  scene.mesh.materials = {mat};
  scene.camera.eye = vec3(0, 0, 3), scene.camera.target = vec3(0), scene.camera.near = 0.1f, scene.camera.far = 10;
  scene.lights = {PointLight{vec3(3, 4, 5), vec3(1), vec3(1, 0, 0)}};
  RenderSettings rs;
  rs.width = 96, rs.height = 72, rs.lighting = GetParam(), rs.shading = Shading::phong, rs.threads = 1;
  Frame truth;
  render_analytic(sphere, scene, rs, truth);
  std::vector<double> errors;
  for (int level : {8, 32, 128}) {
    Scene s = scene;
    s.mesh = tessellate(sphere, level);
    s.mesh.materials = {mat};
    const Frame f = render(s, rs);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.color.size(); ++i) {
      if (!f.coverage[i] || !truth.coverage[i]) continue;
      const vec3 d = f.color[i] - truth.color[i];
      sum += glm::dot(d, d) / 3.0;
      ++n;
    }
    errors.push_back(std::sqrt(sum / static_cast<double>(n)));
  }
  EXPECT_LT(errors[1], errors[0]) << GetParam();
  EXPECT_LT(errors[2], errors[1]) << GetParam();
  EXPECT_LT(errors[2], 0.01) << GetParam();
}
