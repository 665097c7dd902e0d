// The illumination equation, evaluated for a batch of surface points:
//
//   I = k_a I_a + sum_j I_j ( k_d Model::diffuse(n, l_j) + k_s Model::specular(n, l_j, e, m) )
//
// clamped to [0,1] per channel. Points come in structure-of-arrays batches so
// that each loop below runs over consecutive floats and the compiler emits
// SIMD code; the model's two functions are inlined into those loops. One
// batch call replaces what would otherwise be a per-pixel virtual call.
//
// Instruction sets: the library is built for baseline x86-64 (SSE2, 4 floats
// per instruction). shade_batch<Model> also carries copies of the same loops
// compiled for AVX2 (8 floats) and AVX-512 (16 floats), and picks the widest
// one the CPU supports at run time (see kernel_isa() below). All three use
// only IEEE-exact operations (+ - * / sqrt, compares, conversions, bit
// casts; no FMA contraction, no approximate reciprocals), so every variant
// produces bit-identical colors; tests/test_dispatch.cpp checks it.
#pragma once
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <glm/vec3.hpp>

#include "illumination/isa_env.h"
#include "illumination/lights.h"
#include "illumination/model_math.h"

namespace shadelab {

// Points per batch: long enough that the per-call work (light records,
// loop setup) is small against the per-point work (256 instead of 64: -2 %
// instructions a phong frame), short enough that a batch and the kernel's
// temporaries (~12 KB) stay in L1.
inline constexpr int kShadeBatch = 256;

// Input positions and unit normals (world space), output colors.
struct ShadeBatch {
  alignas(64) float px[kShadeBatch], py[kShadeBatch], pz[kShadeBatch];
  alignas(64) float nx[kShadeBatch], ny[kShadeBatch], nz[kShadeBatch];
  alignas(64) float r[kShadeBatch], g[kShadeBatch], b[kShadeBatch];
};

// A material with the enabled terms folded in: a disabled term has its
// coefficient zeroed, and the ambient term is premultiplied by I_a.
struct ShadeMaterial {
  glm::vec3 ambient{0.0f};  // k_a * I_a
  glm::vec3 kd{0.0f};       // k_d
  glm::vec3 ks{0.0f};       // k_s
  float m = 1.0f;           // shininess
};

struct ShadeEnv {
  glm::vec3 eye{0.0f};  // world-space eye position: e = normalize(eye - p), a local viewer
  std::vector<PreparedLight> lights;
};

using ShadeFn = void (*)(const ShadeEnv&, const ShadeMaterial&, ShadeBatch&, int count);

// ---- run-time instruction-set selection ------------------------------------

enum class KernelIsa : int { baseline = 0, avx2 = 1, avx512 = 2 };

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define SHADELAB_ISA_DISPATCH 1
// The target strings of the variants: x86-64-v3's vector part (AVX2) and
// x86-64-v4's (AVX-512 F/CD/BW/DQ/VL, 512-bit vectors preferred).
#define SHADELAB_TARGET_AVX2 gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3"), gnu::flatten
#if defined(__clang__)
#define SHADELAB_TARGET_AVX512                                                                                  \
  gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3,avx512f,avx512cd,avx512bw,avx512dq,avx512vl"), \
      gnu::flatten, clang::min_vector_width(512)
#else
#define SHADELAB_TARGET_AVX512                                                                        \
  gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3,avx512f,avx512cd,avx512bw,avx512dq," \
              "avx512vl,prefer-vector-width=512"),                                                    \
      gnu::flatten
#endif
#else
#define SHADELAB_ISA_DISPATCH 0
#endif

// The widest variant this CPU (and OS) supports.
inline KernelIsa best_kernel_isa() {
#if SHADELAB_ISA_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx2"))
    return KernelIsa::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2"))
    return KernelIsa::avx2;
#endif
  return KernelIsa::baseline;
}

inline const char* kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::avx512: return "avx512";
    case KernelIsa::avx2: return "avx2";
    case KernelIsa::baseline: break;
  }
  return "baseline";
}

namespace detail {
// The variant in use: the best one, or SHADELAB_ISA=baseline|avx2|avx512 from
// the environment if the CPU supports it (for benchmarks; isa_env.h warns
// about other values).
inline std::atomic<int>& kernel_isa_slot() {
  static std::atomic<int> slot{static_cast<int>(kernel_isa_from_env(std::getenv("SHADELAB_ISA"), best_kernel_isa()))};
  return slot;
}
}  // namespace detail

inline KernelIsa kernel_isa() { return static_cast<KernelIsa>(detail::kernel_isa_slot().load(std::memory_order_relaxed)); }

// The variant of a kernel for the current instruction set, one function
// pointer per variant: SHADELAB_PICK_KERNEL(f_baseline, f_avx2, f_avx512).
// (In builds without dispatch only the baseline variant exists.)
template <class Fn>
Fn pick_kernel(Fn baseline, [[maybe_unused]] Fn avx2, [[maybe_unused]] Fn avx512) {
  switch (kernel_isa()) {
    case KernelIsa::avx512: return avx512;
    case KernelIsa::avx2: return avx2;
    case KernelIsa::baseline: break;
  }
  return baseline;
}
#if SHADELAB_ISA_DISPATCH
#define SHADELAB_PICK_KERNEL(baseline, avx2, avx512) ::shadelab::pick_kernel(&baseline, &avx2, &avx512)
#else
#define SHADELAB_PICK_KERNEL(baseline, avx2, avx512) (&baseline)
#endif

// Forces a variant (for tests: every variant must give the same bits). A
// variant the CPU lacks is clamped to the best one it has; returns the one set.
inline KernelIsa set_kernel_isa(KernelIsa isa) {
  const KernelIsa best = best_kernel_isa();
  const KernelIsa use = static_cast<int>(isa) < static_cast<int>(best) ? isa : best;
  detail::kernel_isa_slot().store(static_cast<int>(use), std::memory_order_relaxed);
  return use;
}

namespace detail {

inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0

// Adds light `L`'s contribution for every point. LightVector computes, for
// point i, the unnormalized vector toward the light and the intensity factor
// (attenuation, spot cone) that multiplies I_j. Every coefficient is copied
// into a local first (and the light vector closures capture the light by
// value): the loop stores floats into `b`, so values read through references
// inside it would have to be reloaded on every iteration, which keeps the
// compiler from vectorizing it.
template <class Model, bool Diffuse, bool Specular, class LightVector>
inline void add_light(const ShadeMaterial& mat, const PreparedLight& L, ShadeBatch& b, const float* ex,
                      const float* ey, const float* ez, int count, LightVector light_vector) {
  const float cr = L.color.r, cg = L.color.g, cb = L.color.b;
  const float kdr = mat.kd.r, kdg = mat.kd.g, kdb = mat.kd.b;
  const float ksr = mat.ks.r, ksg = mat.ks.g, ksb = mat.ks.b;
  const float m = mat.m;
  for (int i = 0; i < count; ++i) {
    const vec3 n(b.nx[i], b.ny[i], b.nz[i]);
    const vec3 e(ex[i], ey[i], ez[i]);
    float factor;
    const vec3 l = light_vector(vec3(b.px[i], b.py[i], b.pz[i]), factor);
    const float fd = Diffuse ? Model::diffuse(n, l) : 0.0f;
    const float fs = Specular ? Model::specular(n, l, e, m) : 0.0f;
    b.r[i] += factor * cr * (kdr * fd + ksr * fs);
    b.g[i] += factor * cg * (kdg * fd + ksg * fs);
    b.b[i] += factor * cb * (kdb * fd + ksb * fs);
  }
}

template <class Model, bool Diffuse, bool Specular>
void shade_terms(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, int count) {
  alignas(64) float ex[kShadeBatch], ey[kShadeBatch], ez[kShadeBatch];
  const vec3 eye = env.eye;
  const float ar = mat.ambient.r, ag = mat.ambient.g, ab = mat.ambient.b;
  for (int i = 0; i < count; ++i) {  // e: unit vector toward the eye
    const vec3 e = safe_normalize(eye - vec3(b.px[i], b.py[i], b.pz[i]));
    ex[i] = e.x;
    ey[i] = e.y;
    ez[i] = e.z;
    b.r[i] = ar;  // k_a I_a
    b.g[i] = ag;
    b.b[i] = ab;
  }
  if constexpr (Diffuse || Specular) {
    for (const PreparedLight& light : env.lights) {
      const PreparedLight L = light;
      switch (L.kind) {
        case PreparedLight::directional:
          add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [dx = L.direction.x, dy = L.direction.y, dz = L.direction.z](vec3, float& f) {
            f = 1.0f;
            return vec3(dx, dy, dz);
          });
          break;
        case PreparedLight::point:
          if (!L.attenuated) {
            add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [pos = L.position](vec3 p, float& f) {
              f = 1.0f;
              return safe_normalize(pos - p);
            });
          } else {
            add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [L](vec3 p, float& f) {
              const vec3 d = L.position - p;
              const float dist = std::sqrt(glm::dot(d, d));
              f = 1.0f / (L.attenuation.x + dist * (L.attenuation.y + dist * L.attenuation.z));
              return safe_normalize(d);
            });
          }
          break;
        case PreparedLight::spot:
          add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [L](vec3 p, float& f) {
            const vec3 d = L.position - p;
            const float dist = std::sqrt(glm::dot(d, d));
            const vec3 l = safe_normalize(d);
            // OpenGL 1.x: inside the cone, max(-l . axis, 0)^exponent; outside, 0.
            const float c = -glm::dot(l, L.axis);
            const float cone = c >= L.cos_cutoff ? pow01(c > 0.0f ? c : 0.0f, L.exponent) : 0.0f;
            const float att = L.attenuated ? 1.0f / (L.attenuation.x + dist * (L.attenuation.y + dist * L.attenuation.z)) : 1.0f;
            f = cone * att;
            return l;
          });
          break;
      }
    }
  }
  for (int i = 0; i < count; ++i) {  // display range: clamp to [0,1]
    b.r[i] = clamp01(b.r[i]);
    b.g[i] = clamp01(b.g[i]);
    b.b[i] = clamp01(b.b[i]);
  }
}

// The same loops compiled for the wider instruction sets: `flatten` inlines
// everything shade_terms calls (the model's functions, glm, pow01) into the
// variant, so all of it is compiled for that target.
#if SHADELAB_ISA_DISPATCH
template <class Model, bool Diffuse, bool Specular>
[[SHADELAB_TARGET_AVX2]] void shade_terms_avx2(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b,
                                               int count) {
  shade_terms<Model, Diffuse, Specular>(env, mat, b, count);
}
template <class Model, bool Diffuse, bool Specular>
[[SHADELAB_TARGET_AVX512]] void shade_terms_avx512(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b,
                                                   int count) {
  shade_terms<Model, Diffuse, Specular>(env, mat, b, count);
}
#endif

template <class Model, bool Diffuse, bool Specular>
void shade_terms_dispatch(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, int count) {
#if SHADELAB_ISA_DISPATCH
  switch (kernel_isa()) {
    case KernelIsa::avx512: return shade_terms_avx512<Model, Diffuse, Specular>(env, mat, b, count);
    case KernelIsa::avx2: return shade_terms_avx2<Model, Diffuse, Specular>(env, mat, b, count);
    case KernelIsa::baseline: break;
  }
#endif
  shade_terms<Model, Diffuse, Specular>(env, mat, b, count);
}

}  // namespace detail

template <class Model>
constexpr bool model_has_specular() {
  if constexpr (requires { Model::has_specular; }) return Model::has_specular;
  return true;
}

// Entry point per model: picks the instantiation that skips terms whose
// coefficients are all zero (e.g. --terms ambient, or k_s = 0).
template <class Model>
void shade_batch(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, int count) {
  const bool diffuse = mat.kd != glm::vec3(0.0f);
  const bool specular = model_has_specular<Model>() && mat.ks != glm::vec3(0.0f);
  if (diffuse && specular) return detail::shade_terms_dispatch<Model, true, true>(env, mat, b, count);
  if (diffuse) return detail::shade_terms_dispatch<Model, true, false>(env, mat, b, count);
  if (specular) return detail::shade_terms_dispatch<Model, false, true>(env, mat, b, count);
  return detail::shade_terms_dispatch<Model, false, false>(env, mat, b, count);
}

}  // namespace shadelab
