// Ambient + diffuse only, a perfectly matte (Lambertian) surface:
//   diffuse = k_d max(n . l, 0), no specular.
#include "shadelab/illumination_model.h"

namespace shadelab {

struct Lambert {
  static constexpr const char* name = "lambert";
  static constexpr const char* summary = "matte: k_a I_a + k_d max(n.l,0), no specular";
  static constexpr bool has_specular = false;  // lets the renderer skip the specular part

  static Reflectance reflect(vec3 n, vec3 l, vec3, const ModelMaterial& mat, const ModelParams&) {
    const float n_dot_l = glm::dot(n, l);
    return {mat.kd * (n_dot_l > 0.0f ? n_dot_l : 0.0f), vec3(0.0f)};
  }
};

}  // namespace shadelab

SHADELAB_REGISTER_ILLUMINATION_MODEL(shadelab::Lambert);
