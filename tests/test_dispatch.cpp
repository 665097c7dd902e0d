// Run-time instruction-set dispatch: the shading, rasterization and
// interpolation kernels exist in baseline (SSE2), AVX2 and AVX-512 variants;
// every variant this CPU supports must give bit-identical results.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "illumination/lights.h"
#include "registered_models.h"
#include "shadelab/cpu_dispatch.h"
#include "shadelab/generators.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

// Restores the automatic choice when a test ends.
struct IsaGuard {
  KernelIsa saved = kernel_isa();
  ~IsaGuard() { set_kernel_isa(saved); }
};

std::vector<KernelIsa> available_isas() {
  std::vector<KernelIsa> out;
  for (KernelIsa k : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512})
    if (static_cast<int>(k) <= static_cast<int>(best_kernel_isa())) out.push_back(k);
  return out;
}

ShadeEnv every_light_kind() {
  ShadeEnv env;
  env.eye = glm::vec3(0.3f, -0.2f, 3.0f);
  std::vector<Light> lights = {
      PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)},
      PointLight{glm::vec3(-2, 1, 2), glm::vec3(0.5f, 0.7f, 0.2f), glm::vec3(1, 0.2f, 0.05f)},
      DirectionalLight{glm::vec3(-1, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.4f)},
      SpotLight{glm::vec3(0, 2, 2), glm::vec3(0, -1, -1), glm::vec3(0.6f), 35.0f, 8.0f, glm::vec3(1, 0.1f, 0.01f)},
  };
  prepare_lights(lights, env.lights);
  return env;
}

// The CPU's feature flags as the kernel reports them, for an answer that
// does not go through __builtin_cpu_supports.
std::set<std::string> cpu_flags() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("flags", 0) == 0) {
      std::istringstream words(line.substr(line.find(':') + 1));
      std::set<std::string> out;
      for (std::string w; words >> w;) out.insert(w);
      return out;
    }
  return {};
}

const char* isa_test_name(KernelIsa isa) { return kernel_isa_name(isa); }

Scene sphere_scene(int segments, glm::vec3 eye) {
  Scene s;
  s.mesh = make_uv_sphere(glm::vec3(0), 1.0f, segments, segments / 2);
  Material m;
  m.ka = glm::vec3(0.1f), m.kd = glm::vec3(0.8f, 0.3f, 0.2f), m.ks = glm::vec3(0.6f), m.shininess = 40;
  s.mesh.materials = {m};
  s.camera.eye = eye, s.camera.target = glm::vec3(0), s.camera.near = 0.1f, s.camera.far = 100;
  s.lights = {PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)},
              DirectionalLight{glm::vec3(-1, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.4f)}};
  return s;
}

}  // namespace

// The best variant is what /proc/cpuinfo says the CPU has; forcing a
// variant sets exactly that one (or the best, when asked for more).
TEST(Dispatch, PicksTheVariantTheCpuHas) {
  const std::set<std::string> f = cpu_flags();
  if (f.empty()) GTEST_SKIP() << "no /proc/cpuinfo flags line: cannot check the detection independently";
  auto has = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (!f.count(n)) return false;
    return true;
  };
  const KernelIsa want = has({"avx512f", "avx512vl", "avx512bw", "avx512dq", "avx512cd", "avx2"}) ? KernelIsa::avx512
                         : has({"avx2", "bmi2"})                                                 ? KernelIsa::avx2
                                                                                                 : KernelIsa::baseline;
  EXPECT_EQ(kernel_isa_name(best_kernel_isa()), std::string(kernel_isa_name(want)));
  IsaGuard guard;
  for (KernelIsa k : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    const KernelIsa expect = static_cast<int>(k) <= static_cast<int>(want) ? k : want;
    EXPECT_EQ(set_kernel_isa(k), expect) << kernel_isa_name(k);
    EXPECT_EQ(kernel_isa(), expect) << kernel_isa_name(k);
  }
}

// Every registered model's kernel, in every variant, against the baseline
// bit for bit, across every light kind and parameters across the declared range.
class ModelIsa : public ::testing::TestWithParam<std::tuple<std::string, KernelIsa>> {};

TEST_P(ModelIsa, ShadingKernelIsBitIdenticalToBaseline) {
  const auto& [name, isa] = GetParam();
  if (static_cast<int>(isa) > static_cast<int>(best_kernel_isa()))
    GTEST_SKIP() << "this CPU has no " << kernel_isa_name(isa) << ": that variant is not checked here";
  const IlluminationModel* model = find_illumination_model(name);
  ASSERT_NE(model, nullptr);
  IsaGuard guard;
  const ShadeEnv env = every_light_kind();
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f), t(0.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    ShadeMaterial mat;
    mat.ambient = glm::vec3(0.1f), mat.kd = glm::vec3(0.8f, 0.3f, 0.2f), mat.ks = glm::vec3(0.6f), mat.m = 40.0f;
    if (trial % 5 == 1) mat.kd = glm::vec3(0.0f);  // the masked instantiations too
    if (trial % 5 == 2) mat.ks = glm::vec3(0.0f);
    for (std::size_t i = 0; i < model->info.params.size(); ++i) {
      const IlluminationParamInfo& p = model->info.params[i];
      const float lo = p.min_open ? std::nextafter(p.min_value, p.max_value) : p.min_value;
      const float hi = p.max_open ? std::nextafter(p.max_value, p.min_value) : p.max_value;
      mat.params.value[i] = trial == 0 ? lo : trial == 3 ? hi : lo + (hi - lo) * t(rng);
    }
    ShadeBatch in;
    for (int i = 0; i < kShadeBatch; ++i) {
      in.px[i] = u(rng), in.py[i] = u(rng), in.pz[i] = u(rng);
      const glm::vec3 n = safe_normalize(glm::vec3(u(rng), u(rng), u(rng)));
      in.nx[i] = n.x, in.ny[i] = n.y, in.nz[i] = n.z;
    }
    const int count = trial % 2 ? kShadeBatch : 1 + trial % kShadeBatch;  // full batches and remainders
    ASSERT_EQ(set_kernel_isa(KernelIsa::baseline), KernelIsa::baseline);
    ShadeBatch ref = in, ref_split = in;
    ShadeSpecular ref_spec;
    model->shade(env, mat, ref, count);
    model->shade_split(env, mat, ref_split, ref_spec, count);
    ASSERT_EQ(set_kernel_isa(isa), isa);
    ShadeBatch got = in, got_split = in;
    ShadeSpecular got_spec;
    model->shade(env, mat, got, count);
    model->shade_split(env, mat, got_split, got_spec, count);
    for (int i = 0; i < count; ++i) {
      ASSERT_EQ(std::memcmp(&got.r[i], &ref.r[i], sizeof(float)), 0) << "lane " << i;
      ASSERT_EQ(std::memcmp(&got.g[i], &ref.g[i], sizeof(float)), 0) << "lane " << i;
      ASSERT_EQ(std::memcmp(&got.b[i], &ref.b[i], sizeof(float)), 0) << "lane " << i;
      ASSERT_EQ(std::memcmp(&got_split.r[i], &ref_split.r[i], sizeof(float)), 0) << "split lane " << i;
      ASSERT_EQ(std::memcmp(&got_spec.g[i], &ref_spec.g[i], sizeof(float)), 0) << "split lane " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, ModelIsa,
                         ::testing::Combine(::testing::ValuesIn(shadelab::testing::models_under_test()),
                                            ::testing::Values(KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512)),
                         [](const auto& info) {
                           return shadelab::testing::model_test_name(std::get<0>(info.param)) + "_" +
                                  isa_test_name(std::get<1>(info.param));
                         });

TEST(Dispatch, RenderedImagesAreBitIdenticalAcrossIsas) {
  IsaGuard guard;
  // A far view (tiny, micro triangles), a near one (large triangles) and one
  // crossing the near plane (clipped pieces).
  const Scene scenes[] = {sphere_scene(160, glm::vec3(0, 0, 9)), sphere_scene(48, glm::vec3(0.2f, 0.1f, 2.5f)),
                          sphere_scene(48, glm::vec3(0.3f, 0.2f, 1.05f))};
  for (const Scene& s : scenes)
    for (Shading mode : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong})
      for (bool persp : {true, false}) {
        RenderSettings rs;
        rs.width = 160, rs.height = 120, rs.shading = mode, rs.perspective_correct = persp, rs.threads = 2;
        rs.tile_size = 32;
        set_kernel_isa(KernelIsa::baseline);
        const Frame ref = render(s, rs);
        for (KernelIsa isa : available_isas()) {
          set_kernel_isa(isa);
          const Frame f = render(s, rs);
          ASSERT_EQ(std::memcmp(f.color.data(), ref.color.data(), f.color.size() * sizeof(glm::vec3)), 0)
              << kernel_isa_name(isa) << " " << shading_name(mode) << (persp ? "" : " affine");
          ASSERT_EQ(f.depth, ref.depth) << kernel_isa_name(isa);
          ASSERT_EQ(f.coverage, ref.coverage) << kernel_isa_name(isa);
        }
      }
}
