// MTL values -> the lecture's material constants (k_a, k_d, k_s, m).
// The rules and why: docs/scene-format.md, "Material policy".
#pragma once
#include <glm/vec3.hpp>

#include "shadelab/material.h"
#include "shadelab/obj_loader.h"

namespace shadelab {

// One MTL material as the file states it, after validation. Colors a file
// does not set are 0 (tinyobjloader's default), except where noted.
struct MtlValues {
  glm::vec3 ka{0.0f}, kd{0.0f}, ks{0.0f}, ke{0.0f};
  float ns = 32.0f;    // Ns; shadelab's default shininess when absent
  bool has_ns = false;
  int illum = 2;       // illum; 2 (highlights on) when absent
};

// The share of a material's diffuse color that the policy gives the ambient
// term: OpenGL's default global ambient (GL_LIGHT_MODEL_AMBIENT 0.2).
inline constexpr float kPolicyAmbientShare = 0.2f;

Material map_mtl(const MtlValues& v, MtlMapping mapping);

}  // namespace shadelab
