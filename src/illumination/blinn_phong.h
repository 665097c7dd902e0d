// The lecture's model (Blinn–Phong half vector): for one light j,
//   diffuse  = max(n . l, 0)                 multiplies k_d I_j
//   specular = max(h . n, 0)^m, h = normalize(l + e)   multiplies k_s I_j
// with no specular where n . l <= 0 (the light is behind the surface).
//
// This file is the whole model. To add your own, copy it, change the two
// functions and the name, and add one line to registry.cpp. n, l and e are
// unit vectors (surface normal, toward the light, toward the eye); m is the
// shininess. Keep the code branch-free (use ?:) so the renderer's loops stay
// vectorized.
#pragma once
#include "illumination/model_math.h"

namespace shadelab {

struct BlinnPhong {
  static constexpr const char* name = "blinn-phong";
  static constexpr const char* summary = "lecture model: k_d max(n.l,0) + k_s max(h.n,0)^m, h = normalize(l+e)";

  static float diffuse(vec3 n, vec3 l) {
    const float n_dot_l = glm::dot(n, l);
    return n_dot_l > 0.0f ? n_dot_l : 0.0f;
  }
  static float specular(vec3 n, vec3 l, vec3 e, float m) {
    const vec3 h = safe_normalize(l + e);  // bisector of l and e
    const float h_dot_n = glm::dot(h, n);
    const float s = pow01(h_dot_n > 0.0f ? h_dot_n : 0.0f, m);
    return glm::dot(n, l) > 0.0f ? s : 0.0f;
  }
};

}  // namespace shadelab
