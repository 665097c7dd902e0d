// The illumination equation, evaluated for a batch of surface points:
//
//   I = k_a I_a + sum_j f_j I_j ( diffuse_j + specular_j ),  (diffuse_j, specular_j) = Model::reflect(n, l_j, e, ...)
//
// clamped to [0,1] per channel (f_j: light j's attenuation and cone). Points
// come in structure-of-arrays batches so that each loop below runs over
// consecutive floats and the compiler emits SIMD code; the model's reflect()
// is inlined into those loops. One batch call replaces what would otherwise
// be a per-pixel virtual call. shade_batch<Model> carries a copy of the loops
// per instruction set (see cpu_dispatch.h); all give bit-identical colors.
//
// This is the renderer's side of illumination_model.h: a model author does
// not need to read it.
#pragma once
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "shadelab/cpu_dispatch.h"
#include "shadelab/illumination_model.h"
#include "shadelab/model_math.h"

namespace shadelab {

// Points per batch: long enough that the per-call work (light records,
// loop setup) is small against the per-point work, short enough that a
// batch and the kernel's temporaries (~12 KB) stay in L1 (the measurement
// behind 256 is in docs/performance.md).
inline constexpr int kShadeBatch = 256;

// Input positions and unit normals (world space), output colors.
struct ShadeBatch {
  alignas(64) float px[kShadeBatch], py[kShadeBatch], pz[kShadeBatch];
  alignas(64) float nx[kShadeBatch], ny[kShadeBatch], nz[kShadeBatch];
  alignas(64) float r[kShadeBatch], g[kShadeBatch], b[kShadeBatch];
};

// The specular sums, when a caller wants them apart (shade_batch_split).
struct ShadeSpecular {
  alignas(64) float r[kShadeBatch], g[kShadeBatch], b[kShadeBatch];
};

// A material with the enabled terms folded in: a disabled term has its
// coefficient zeroed (which also masks the model's part, see shade_batch),
// and the ambient term is premultiplied by I_a.
struct ShadeMaterial {
  glm::vec3 ambient{0.0f};  // k_a * I_a
  glm::vec3 kd{0.0f};       // k_d
  glm::vec3 ks{0.0f};       // k_s
  float m = 1.0f;           // shininess
  ModelParams params;       // the model's own parameters, in its declared order
};

// A light reduced to one flat record (see src/illumination/lights.h).
struct PreparedLight {
  enum Kind { directional, point, spot };
  Kind kind = point;
  glm::vec3 position{0.0f};   // point, spot (world space)
  glm::vec3 direction{0.0f};  // directional: unit vector toward the light
  glm::vec3 axis{0.0f};       // spot: unit cone axis
  glm::vec3 color{1.0f};      // I_j
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
  bool attenuated = false;    // attenuation != (1,0,0)
  float cos_cutoff = -1.0f;   // spot: cos(cutoff)
  float exponent = 0.0f;      // spot exponent
};

struct ShadeEnv {
  glm::vec3 eye{0.0f};  // world-space eye position: e = normalize(eye - p), a local viewer
  std::vector<PreparedLight> lights;
};

namespace detail {

inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0

// Adds light `L`'s contribution for every point. LightVector computes, for
// point i, the unit vector l toward the light and the intensity factor f_j
// (attenuation, spot cone) that multiplies I_j. A part switched off
// (Diffuse/Specular false) is masked, so it contributes nothing whatever the
// model returns. Split keeps the specular sum apart in `spec`. Every
// coefficient is copied into a local first (and the light vector closures
// capture the light by value): the loop stores floats into `b`, so values
// read through references inside it would have to be reloaded on every
// iteration, which keeps the compiler from vectorizing it.
template <class Model, bool Diffuse, bool Specular, bool Split, class LightVector>
inline void add_light(const ShadeMaterial& mat, const PreparedLight& L, ShadeBatch& b, ShadeSpecular* spec,
                      const float* ex, const float* ey, const float* ez, int count, LightVector light_vector) {
  const float cr = L.color.r, cg = L.color.g, cb = L.color.b;
  const ModelMaterial coeffs{mat.kd, mat.ks, mat.m};  // k_d, k_s, m
  const ModelParams params = mat.params;
  float* __restrict sr = Split ? spec->r : nullptr;
  float* __restrict sg = Split ? spec->g : nullptr;
  float* __restrict sb = Split ? spec->b : nullptr;
  for (int i = 0; i < count; ++i) {
    const vec3 n(b.nx[i], b.ny[i], b.nz[i]);
    const vec3 e(ex[i], ey[i], ez[i]);
    float factor;
    const vec3 l = light_vector(vec3(b.px[i], b.py[i], b.pz[i]), factor);
    const Reflectance f = Model::reflect(n, l, e, coeffs, params);
    if constexpr (Split) {
      if constexpr (Diffuse) {
        b.r[i] += factor * cr * f.diffuse.r;
        b.g[i] += factor * cg * f.diffuse.g;
        b.b[i] += factor * cb * f.diffuse.b;
      }
      if constexpr (Specular) {
        sr[i] += factor * cr * f.specular.r;
        sg[i] += factor * cg * f.specular.g;
        sb[i] += factor * cb * f.specular.b;
      }
    } else if constexpr (Diffuse && Specular) {
      b.r[i] += factor * cr * (f.diffuse.r + f.specular.r);  // f_j I_j (diffuse + specular)
      b.g[i] += factor * cg * (f.diffuse.g + f.specular.g);
      b.b[i] += factor * cb * (f.diffuse.b + f.specular.b);
    } else if constexpr (Diffuse) {
      b.r[i] += factor * cr * f.diffuse.r;
      b.g[i] += factor * cg * f.diffuse.g;
      b.b[i] += factor * cb * f.diffuse.b;
    } else {
      b.r[i] += factor * cr * f.specular.r;
      b.g[i] += factor * cg * f.specular.g;
      b.b[i] += factor * cb * f.specular.b;
    }
  }
}

// b.rgb = k_a I_a + the sum over lights; clamped unless Split (then the
// specular sum goes to `spec` and the caller combines and clamps).
template <class Model, bool Diffuse, bool Specular, bool Split>
void shade_terms(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, ShadeSpecular* spec, int count) {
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
  if constexpr (Split) {
    for (int i = 0; i < count; ++i) spec->r[i] = spec->g[i] = spec->b[i] = 0.0f;
  }
  if constexpr (Diffuse || Specular) {
    for (const PreparedLight& light : env.lights) {
      const PreparedLight L = light;
      switch (L.kind) {
        case PreparedLight::directional:
          add_light<Model, Diffuse, Specular, Split>(mat, L, b, spec, ex, ey, ez, count, [dx = L.direction.x, dy = L.direction.y, dz = L.direction.z](vec3, float& f) {
            f = 1.0f;
            return vec3(dx, dy, dz);
          });
          break;
        case PreparedLight::point:
          if (!L.attenuated) {
            add_light<Model, Diffuse, Specular, Split>(mat, L, b, spec, ex, ey, ez, count, [pos = L.position](vec3 p, float& f) {
              f = 1.0f;
              return safe_normalize(pos - p);
            });
          } else {
            add_light<Model, Diffuse, Specular, Split>(mat, L, b, spec, ex, ey, ez, count, [L](vec3 p, float& f) {
              const vec3 d = L.position - p;
              const float dist = std::sqrt(glm::dot(d, d));
              f = 1.0f / (L.attenuation.x + dist * (L.attenuation.y + dist * L.attenuation.z));
              return safe_normalize(d);
            });
          }
          break;
        case PreparedLight::spot:
          add_light<Model, Diffuse, Specular, Split>(mat, L, b, spec, ex, ey, ez, count, [L](vec3 p, float& f) {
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
  if constexpr (!Split) {
    for (int i = 0; i < count; ++i) {  // display range: clamp to [0,1]
      b.r[i] = clamp01(b.r[i]);
      b.g[i] = clamp01(b.g[i]);
      b.b[i] = clamp01(b.b[i]);
    }
  }
}

// The same loops compiled for the wider instruction sets (`flatten` inlines
// the model, glm and pow01 into each variant).
#if SHADELAB_ISA_DISPATCH
template <class Model, bool Diffuse, bool Specular, bool Split>
[[SHADELAB_TARGET_AVX2]] void shade_terms_avx2(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b,
                                               ShadeSpecular* spec, int count) {
  shade_terms<Model, Diffuse, Specular, Split>(env, mat, b, spec, count);
}
template <class Model, bool Diffuse, bool Specular, bool Split>
[[SHADELAB_TARGET_AVX512]] void shade_terms_avx512(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b,
                                                   ShadeSpecular* spec, int count) {
  shade_terms<Model, Diffuse, Specular, Split>(env, mat, b, spec, count);
}
#endif

template <class Model, bool Diffuse, bool Specular, bool Split>
void shade_terms_dispatch(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, ShadeSpecular* spec,
                          int count) {
#if SHADELAB_ISA_DISPATCH
  switch (kernel_isa()) {
    case KernelIsa::avx512: return shade_terms_avx512<Model, Diffuse, Specular, Split>(env, mat, b, spec, count);
    case KernelIsa::avx2: return shade_terms_avx2<Model, Diffuse, Specular, Split>(env, mat, b, spec, count);
    case KernelIsa::baseline: break;
  }
#endif
  shade_terms<Model, Diffuse, Specular, Split>(env, mat, b, spec, count);
}

// Picks the instantiation that skips (masks) the parts whose coefficients
// are all zero (e.g. --terms ambient, or k_s = 0).
template <class Model, bool Split>
void shade_masked(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, ShadeSpecular* spec, int count) {
  const bool diffuse = mat.kd != glm::vec3(0.0f);
  const bool specular = model_has_specular<Model>() && mat.ks != glm::vec3(0.0f);
  if (diffuse && specular) return shade_terms_dispatch<Model, true, true, Split>(env, mat, b, spec, count);
  if (diffuse) return shade_terms_dispatch<Model, true, false, Split>(env, mat, b, spec, count);
  if (specular) return shade_terms_dispatch<Model, false, true, Split>(env, mat, b, spec, count);
  return shade_terms_dispatch<Model, false, false, Split>(env, mat, b, spec, count);
}

}  // namespace detail

// The colors of `count` points: b.rgb = clamp(k_a I_a + sum_j f_j I_j (diffuse + specular)).
template <class Model>
void shade_batch(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, int count) {
  detail::shade_masked<Model, false>(env, mat, b, nullptr, count);
}

// The two sums apart, unclamped: b.rgb = k_a I_a + sum_j f_j I_j diffuse,
// spec.rgb = sum_j f_j I_j specular (e.g. for a texture that scales only the
// first: clamp(T b + spec)).
template <class Model>
void shade_batch_split(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, ShadeSpecular& spec, int count) {
  detail::shade_masked<Model, true>(env, mat, b, &spec, count);
}

}  // namespace shadelab
