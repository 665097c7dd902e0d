// Oren–Nayar rough diffuse (the qualitative model, 1994): for one light j,
//   diffuse  = k_d max(n.l, 0) (A + B max(0, cos(phi_i - phi_r)) sin(alpha) tan(beta))
//   A = 1 - 0.5 s^2 / (s^2 + 0.33),  B = 0.45 s^2 / (s^2 + 0.09),  s = sigma
//   theta_i = angle(n, l), theta_r = angle(n, e),
//   alpha = max(theta_i, theta_r), beta = min(theta_i, theta_r),
//   cos(phi_i - phi_r) from l and e projected onto the tangent plane (0 when
//   either projection is zero);
//   specular = Blinn–Phong's, k_s max(h.n, 0)^m where n.l > 0.
// sigma = 0 is Lambert. The angles enter only through their cosines:
// sin(alpha) = sqrt(1 - cos^2) of the larger angle, tan(beta) = sin/cos of
// the smaller (cos(beta) >= n.l > 0 wherever the diffuse part is not 0).
#include "shadelab/illumination_model.h"

namespace shadelab {

struct OrenNayar {
  static constexpr const char* name = "oren-nayar";
  static constexpr const char* summary = "rough diffuse: k_d max(n.l,0) (A + B max(0,cos dphi) sin a tan b) + Blinn-Phong specular";
  static constexpr ModelParam params[] = {
      {"sigma", 0.3f, 0.0f, 1.57079633f, "surface roughness: std. deviation of the facet slope angle, radians"}};

  static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams& p) {
    const float s2 = p[0] * p[0];  // sigma^2
    const float A = 1.0f - 0.5f * s2 / (s2 + 0.33f);
    const float B = 0.45f * s2 / (s2 + 0.09f);
    const float n_dot_l = glm::dot(n, l);  // cos theta_i
    const float n_dot_e = glm::dot(n, e);  // cos theta_r
    const float cos_alpha = n_dot_l < n_dot_e ? n_dot_l : n_dot_e;  // the larger angle
    const float cos_beta = n_dot_l < n_dot_e ? n_dot_e : n_dot_l;   // the smaller angle
    const float sin2_alpha = 1.0f - cos_alpha * cos_alpha;
    const float sin2_beta = 1.0f - cos_beta * cos_beta;
    const float sin_alpha = std::sqrt(sin2_alpha > 0.0f ? sin2_alpha : 0.0f);
    const float sin_beta = std::sqrt(sin2_beta > 0.0f ? sin2_beta : 0.0f);
    const float tan_beta = cos_beta > 0.0f ? sin_beta / (cos_beta > 0.0f ? cos_beta : 1.0f) : 0.0f;
    const vec3 lt = safe_normalize(l - n_dot_l * n);  // l and e in the tangent plane
    const vec3 et = safe_normalize(e - n_dot_e * n);
    const float cos_dphi = glm::dot(lt, et);
    const float weight = A + B * (cos_dphi > 0.0f ? cos_dphi : 0.0f) * sin_alpha * tan_beta;
    const float fd = n_dot_l > 0.0f ? n_dot_l * weight : 0.0f;

    const vec3 h = safe_normalize(l + e);  // Blinn–Phong specular
    const float h_dot_n = glm::dot(h, n);
    const float s = pow01(h_dot_n > 0.0f ? h_dot_n : 0.0f, mat.m);
    const float fs = n_dot_l > 0.0f ? s : 0.0f;
    return {mat.kd * fd, mat.ks * fs};
  }
};

}  // namespace shadelab

SHADELAB_REGISTER_ILLUMINATION_MODEL(shadelab::OrenNayar);
