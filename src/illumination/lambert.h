// Ambient + diffuse only: a perfectly matte (Lambertian) surface.
#pragma once
#include "illumination/model_math.h"

namespace shadelab {

struct Lambert {
  static constexpr const char* name = "lambert";
  static constexpr const char* summary = "matte: k_a I_a + k_d max(n.l,0), no specular";
  static constexpr bool has_specular = false;  // lets the renderer skip the specular loop

  static float diffuse(vec3 n, vec3 l) {
    const float n_dot_l = glm::dot(n, l);
    return n_dot_l > 0.0f ? n_dot_l : 0.0f;
  }
  static float specular(vec3, vec3, vec3, float) { return 0.0f; }
};

}  // namespace shadelab
