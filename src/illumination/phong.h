// Phong's original specular term: the mirror direction r = 2 (n.l) n - l of
// the light compared with the eye direction, max(r . e, 0)^m. Same diffuse
// term as the lecture's model. For equal m its highlight is wider than
// Blinn–Phong's (r.e = cos 2a where h.n = cos a).
#pragma once
#include "illumination/model_math.h"

namespace shadelab {

struct PhongReflection {
  static constexpr const char* name = "phong";
  static constexpr const char* summary = "classic Phong: k_d max(n.l,0) + k_s max(r.e,0)^m, r = 2(n.l)n - l";

  static float diffuse(vec3 n, vec3 l) {
    const float n_dot_l = glm::dot(n, l);
    return n_dot_l > 0.0f ? n_dot_l : 0.0f;
  }
  static float specular(vec3 n, vec3 l, vec3 e, float m) {
    const float n_dot_l = glm::dot(n, l);
    const vec3 r = 2.0f * n_dot_l * n - l;  // l mirrored about n
    const float r_dot_e = glm::dot(r, e);
    const float s = pow01(r_dot_e > 0.0f ? (r_dot_e < 1.0f ? r_dot_e : 1.0f) : 0.0f, m);
    return n_dot_l > 0.0f ? s : 0.0f;
  }
};

}  // namespace shadelab
