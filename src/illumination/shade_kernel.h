// The illumination equation, evaluated for a batch of surface points:
//
//   I = k_a I_a + sum_j I_j ( k_d Model::diffuse(n, l_j) + k_s Model::specular(n, l_j, e, m) )
//
// clamped to [0,1] per channel. Points come in structure-of-arrays batches so
// that each loop below runs over consecutive floats and the compiler emits
// SIMD code; the model's two functions are inlined into those loops. One
// batch call replaces what would otherwise be a per-pixel virtual call.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "illumination/lights.h"
#include "illumination/model_math.h"

namespace shadelab {

inline constexpr int kShadeBatch = 64;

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

namespace detail {

inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0

// Adds light `L`'s contribution for every point. LightVector computes, for
// point i, the unnormalized vector toward the light and the intensity factor
// (attenuation, spot cone) that multiplies I_j.
template <class Model, bool Diffuse, bool Specular, class LightVector>
inline void add_light(const ShadeMaterial& mat, const PreparedLight& L, ShadeBatch& b, const float* ex,
                      const float* ey, const float* ez, int count, LightVector light_vector) {
  for (int i = 0; i < count; ++i) {
    const vec3 n(b.nx[i], b.ny[i], b.nz[i]);
    const vec3 e(ex[i], ey[i], ez[i]);
    float factor;
    const vec3 l = light_vector(vec3(b.px[i], b.py[i], b.pz[i]), factor);
    const float fd = Diffuse ? Model::diffuse(n, l) : 0.0f;
    const float fs = Specular ? Model::specular(n, l, e, mat.m) : 0.0f;
    b.r[i] += factor * L.color.r * (mat.kd.r * fd + mat.ks.r * fs);
    b.g[i] += factor * L.color.g * (mat.kd.g * fd + mat.ks.g * fs);
    b.b[i] += factor * L.color.b * (mat.kd.b * fd + mat.ks.b * fs);
  }
}

template <class Model, bool Diffuse, bool Specular>
void shade_terms(const ShadeEnv& env, const ShadeMaterial& mat, ShadeBatch& b, int count) {
  alignas(64) float ex[kShadeBatch], ey[kShadeBatch], ez[kShadeBatch];
  for (int i = 0; i < count; ++i) {  // e: unit vector toward the eye
    const vec3 e = safe_normalize(env.eye - vec3(b.px[i], b.py[i], b.pz[i]));
    ex[i] = e.x;
    ey[i] = e.y;
    ez[i] = e.z;
    b.r[i] = mat.ambient.r;  // k_a I_a
    b.g[i] = mat.ambient.g;
    b.b[i] = mat.ambient.b;
  }
  if constexpr (Diffuse || Specular) {
    for (const PreparedLight& L : env.lights) {
      switch (L.kind) {
        case PreparedLight::directional:
          add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [&](vec3, float& f) {
            f = 1.0f;
            return L.direction;
          });
          break;
        case PreparedLight::point:
          if (!L.attenuated) {
            add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [&](vec3 p, float& f) {
              f = 1.0f;
              return safe_normalize(L.position - p);
            });
          } else {
            add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [&](vec3 p, float& f) {
              const vec3 d = L.position - p;
              const float dist = std::sqrt(glm::dot(d, d));
              f = 1.0f / (L.attenuation.x + dist * (L.attenuation.y + dist * L.attenuation.z));
              return safe_normalize(d);
            });
          }
          break;
        case PreparedLight::spot:
          add_light<Model, Diffuse, Specular>(mat, L, b, ex, ey, ez, count, [&](vec3 p, float& f) {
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
  if (diffuse && specular) return detail::shade_terms<Model, true, true>(env, mat, b, count);
  if (diffuse) return detail::shade_terms<Model, true, false>(env, mat, b, count);
  if (specular) return detail::shade_terms<Model, false, true>(env, mat, b, count);
  return detail::shade_terms<Model, false, false>(env, mat, b, count);
}

}  // namespace shadelab
