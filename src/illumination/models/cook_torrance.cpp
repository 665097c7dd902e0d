// Cook–Torrance microfacet specular with the GGX distribution, Schlick's
// Fresnel and a Schlick–Smith shadowing term. For one light j:
//   diffuse  = k_d max(n.l, 0)                       (the lecture's)
//   specular = F D G / (4 n.e) where n.l > 0 and n.e > 0, else 0
//   alpha = r^2,  D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)
//   G = G1(n.l) G1(n.e),  G1(x) = x / (x (1 - k) + k),  k = alpha / 2
//   F = k_s + (1 - k_s) (1 - h.e)^5 per channel  (k_s is F0: not multiplied in again)
// with h = normalize(l + e) and r the roughness. Evaluated in float as:
//   (n.h)^2 (alpha^2 - 1) + 1 = |n x h|^2 + (n.h)^2 alpha^2 (no cancellation
//   near the peak), and G1(n.e) / n.e = 1 / (n.e (1 - k) + k);
//   alpha is floored at 1e-4 (r = 0.01), so that the peak D = 1 / (pi alpha^2)
//   stays finite in float.
#include "shadelab/illumination_model.h"

namespace shadelab {

struct CookTorrance {
  static constexpr const char* name = "cook-torrance";
  static constexpr const char* summary = "microfacet: k_d max(n.l,0) + F D G / (4 n.e), GGX D, Schlick F (k_s = F0)";
  static constexpr ModelParam params[] = {
      {"roughness", 0.5f, 0.0f, 1.0f, "microfacet roughness r (alpha = r^2); small = sharp highlight", true}};

  static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams& p) {
    const float r = p[0];
    const float alpha_raw = r * r;
    const float alpha = alpha_raw > 1e-4f ? alpha_raw : 1e-4f;
    const float a2 = alpha * alpha;
    const float k = 0.5f * alpha;
    const float n_dot_l = glm::dot(n, l);
    const float n_dot_e = glm::dot(n, e);
    const vec3 h = safe_normalize(l + e);
    const float n_dot_h = glm::dot(n, h);
    const vec3 nxh = glm::cross(n, h);
    const float d = glm::dot(nxh, nxh) + n_dot_h * n_dot_h * a2;  // (n.h)^2 (alpha^2 - 1) + 1
    const float D = a2 / (3.14159265f * d * d);
    const float g1_l = n_dot_l / (n_dot_l * (1.0f - k) + k);
    const float g1_e_over_n_dot_e = 1.0f / (n_dot_e * (1.0f - k) + k);
    const float h_dot_e = glm::dot(h, e);
    const float c = 1.0f - (h_dot_e > 0.0f ? (h_dot_e < 1.0f ? h_dot_e : 1.0f) : 0.0f);
    const float c5 = (c * c) * (c * c) * c;  // (1 - h.e)^5
    const vec3 F = mat.ks + (vec3(1.0f) - mat.ks) * c5;
    const float dg = D * g1_l * g1_e_over_n_dot_e * 0.25f;  // D G / (4 n.e)
    const bool lit = n_dot_l > 0.0f && n_dot_e > 0.0f;
    const float fs = lit ? dg : 0.0f;
    const float fd = n_dot_l > 0.0f ? n_dot_l : 0.0f;
    return {mat.kd * fd, F * fs};
  }
};

}  // namespace shadelab

SHADELAB_REGISTER_ILLUMINATION_MODEL(shadelab::CookTorrance);
