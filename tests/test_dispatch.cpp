// Run-time instruction-set dispatch: the shading, rasterization and
// interpolation kernels exist in baseline (SSE2), AVX2 and AVX-512 variants;
// every variant this CPU supports must give bit-identical results.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "illumination/blinn_phong.h"
#include "illumination/lambert.h"
#include "illumination/phong.h"
#include "illumination/shade_kernel.h"
#include "shadelab/generators.h"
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

template <class Model>
void expect_same_batches() {
  IsaGuard guard;
  const ShadeEnv env = every_light_kind();
  ShadeMaterial mat;
  mat.ambient = glm::vec3(0.1f), mat.kd = glm::vec3(0.8f, 0.3f, 0.2f), mat.ks = glm::vec3(0.6f), mat.m = 40.0f;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (int trial = 0; trial < 50; ++trial) {
    ShadeBatch in;
    for (int i = 0; i < kShadeBatch; ++i) {
      in.px[i] = u(rng), in.py[i] = u(rng), in.pz[i] = u(rng);
      const glm::vec3 n = safe_normalize(glm::vec3(u(rng), u(rng), u(rng)));
      in.nx[i] = n.x, in.ny[i] = n.y, in.nz[i] = n.z;
    }
    const int count = trial % 2 ? kShadeBatch : 1 + trial % kShadeBatch;  // full batches and remainders
    set_kernel_isa(KernelIsa::baseline);
    ShadeBatch ref = in;
    shade_batch<Model>(env, mat, ref, count);
    for (KernelIsa isa : available_isas()) {
      ASSERT_EQ(set_kernel_isa(isa), isa);
      ShadeBatch got = in;
      shade_batch<Model>(env, mat, got, count);
      for (int i = 0; i < count; ++i) {
        ASSERT_EQ(std::memcmp(&got.r[i], &ref.r[i], sizeof(float)), 0) << kernel_isa_name(isa) << " lane " << i;
        ASSERT_EQ(std::memcmp(&got.g[i], &ref.g[i], sizeof(float)), 0) << kernel_isa_name(isa) << " lane " << i;
        ASSERT_EQ(std::memcmp(&got.b[i], &ref.b[i], sizeof(float)), 0) << kernel_isa_name(isa) << " lane " << i;
      }
    }
  }
}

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

TEST(Dispatch, ReportsAVariant) {
  EXPECT_LE(static_cast<int>(kernel_isa()), static_cast<int>(best_kernel_isa()));
  EXPECT_STRNE(kernel_isa_name(kernel_isa()), "");
  IsaGuard guard;
  EXPECT_EQ(set_kernel_isa(KernelIsa::baseline), KernelIsa::baseline);  // always available
}

TEST(Dispatch, ShadingKernelsAreBitIdenticalAcrossIsas) {
  expect_same_batches<BlinnPhong>();
  expect_same_batches<PhongReflection>();
  expect_same_batches<Lambert>();
}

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
