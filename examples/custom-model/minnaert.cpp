// Minnaert's limb darkening (Minnaert 1941, for the Moon): for one light j,
//   diffuse  = k_d max(n.l, 0)^k max(n.e, 0)^(k-1)
//   specular = Blinn–Phong's, k_s max(h.n, 0)^m where n.l > 0
// with k = 1 being Lambert. This file is the whole model: compiled into a
// program, it registers itself when the program starts; compiled into a
// shared object, `shadelab --plugin libshadelab-model-minnaert.so` loads it.
#include <shadelab/illumination_model.h>

namespace {

using namespace shadelab;

struct Minnaert {
  static constexpr const char* name = "minnaert";
  static constexpr const char* summary = "limb darkening: k_d max(n.l,0)^k max(n.e,0)^(k-1) + Blinn-Phong specular";
  static constexpr ModelParam params[] = {{"k", 1.5f, 1.0f, 4.0f, "darkening exponent; 1 = Lambert, larger = darker rim"}};

  static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams& p) {
    const float k = p[0];
    const float n_dot_l = glm::dot(n, l);
    const float n_dot_e = glm::dot(n, e);
    const float cl = n_dot_l > 0.0f ? n_dot_l : 0.0f;
    const float ce = n_dot_e > 0.0f ? n_dot_e : 0.0f;
    const float fd = pow01(cl, k) * pow01(ce, k - 1.0f);

    const vec3 h = safe_normalize(l + e);
    const float h_dot_n = glm::dot(h, n);
    const float s = pow01(h_dot_n > 0.0f ? h_dot_n : 0.0f, mat.m);
    const float fs = n_dot_l > 0.0f ? s : 0.0f;
    return {mat.kd * fd, mat.ks * fs};
  }
};

}  // namespace

SHADELAB_REGISTER_ILLUMINATION_MODEL(Minnaert);
