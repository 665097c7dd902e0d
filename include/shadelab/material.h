// Surface reflectance: the lecture's material constants, per RGB channel.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab {

struct Texture;  // shadelab/texture.h

// A parameter of the illumination model, by name (e.g. "roughness" = 0.3).
// Strict ones (the CLI's --param, a scene's "params") must name a parameter
// of the model in use; the others (mapped from MTL keys) apply where it has one.
struct MaterialParam {
  std::string name;
  float value = 0.0f;
  bool strict = true;
};

// Sets `name` in `params` (replacing an earlier value of that name).
inline void set_material_param(std::vector<MaterialParam>& params, const MaterialParam& p) {
  for (MaterialParam& q : params)
    if (q.name == p.name) {
      q = p;
      return;
    }
  params.push_back(p);
}

struct Material {
  glm::vec3 ka{0.1f};       // k_a: fraction of the ambient light I_a reflected
  glm::vec3 kd{0.7f};       // k_d: diffuse (Lambertian) reflectance
  glm::vec3 ks{0.3f};       // k_s: specular reflectance
  float shininess = 32.0f;  // m: specular exponent (large m = small, sharp highlight)
  std::string name;         // from the MTL file, for messages
  std::vector<MaterialParam> params;  // the illumination model's own parameters
  // Texture maps (MTL map_Kd, map_Ks), null = none. map_kd scales the
  // ambient and diffuse parts (T * (k_a I_a + sum I_j k_d f_d)), map_ks the
  // specular part. (map_d cut-outs are not rendered, so not loaded: the
  // loader warns that the material is opaque.)
  std::shared_ptr<const Texture> map_kd, map_ks;
};

// Optional per-field overrides (from the CLI or a scene file) applied on top of
// whatever the model's MTL says.
struct MaterialOverride {
  bool has_ka = false, has_kd = false, has_ks = false, has_shininess = false;
  glm::vec3 ka{0.0f}, kd{0.0f}, ks{0.0f};
  float shininess = 0.0f;
  std::vector<MaterialParam> params;  // replace the material's of the same name
  void apply(Material& m) const {
    if (has_ka) m.ka = ka;
    if (has_kd) m.kd = kd;
    if (has_ks) m.ks = ks;
    if (has_shininess) m.shininess = shininess;
    for (const MaterialParam& p : params) set_material_param(m.params, p);
  }
  bool any() const { return has_ka || has_kd || has_ks || has_shininess || !params.empty(); }
};

}  // namespace shadelab
