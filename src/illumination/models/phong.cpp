// Phong's original specular term: the mirror direction r = 2 (n.l) n - l of
// the light compared with the eye direction, k_s max(r . e, 0)^m. Same
// diffuse term as the lecture's model, k_d max(n . l, 0). For equal m its
// highlight is wider than Blinn–Phong's (r.e = cos 2a where h.n = cos a).
#include "shadelab/illumination_model.h"

namespace shadelab {

struct PhongReflection {
  static constexpr const char* name = "phong";
  static constexpr const char* summary = "classic Phong: k_d max(n.l,0) + k_s max(r.e,0)^m, r = 2(n.l)n - l";

  static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams&) {
    const float n_dot_l = glm::dot(n, l);
    const float fd = n_dot_l > 0.0f ? n_dot_l : 0.0f;
    const vec3 r = 2.0f * n_dot_l * n - l;  // l mirrored about n
    const float r_dot_e = glm::dot(r, e);
    const float s = pow01(r_dot_e > 0.0f ? (r_dot_e < 1.0f ? r_dot_e : 1.0f) : 0.0f, mat.m);
    const float fs = n_dot_l > 0.0f ? s : 0.0f;
    return {mat.kd * fd, mat.ks * fs};
  }
};

}  // namespace shadelab

SHADELAB_REGISTER_ILLUMINATION_MODEL(shadelab::PhongReflection);
