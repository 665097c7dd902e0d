// The lecture's model (Blinn–Phong half vector): for one light j,
//   diffuse  = k_d max(n . l, 0)
//   specular = k_s max(h . n, 0)^m, h = normalize(l + e)
// with no specular where n . l <= 0 (the light is behind the surface).
// This file is the whole model; see include/shadelab/illumination_model.h.
#include "shadelab/illumination_model.h"

namespace shadelab {

struct BlinnPhong {
  static constexpr const char* name = "blinn-phong";
  static constexpr const char* summary = "lecture model: k_d max(n.l,0) + k_s max(h.n,0)^m, h = normalize(l+e)";

  static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams&) {
    const float n_dot_l = glm::dot(n, l);
    const float fd = n_dot_l > 0.0f ? n_dot_l : 0.0f;
    const vec3 h = safe_normalize(l + e);  // bisector of l and e
    const float h_dot_n = glm::dot(h, n);
    const float s = pow01(h_dot_n > 0.0f ? h_dot_n : 0.0f, mat.m);
    const float fs = n_dot_l > 0.0f ? s : 0.0f;
    return {mat.kd * fd, mat.ks * fs};
  }
};

}  // namespace shadelab

SHADELAB_REGISTER_ILLUMINATION_MODEL(shadelab::BlinnPhong);
