// The lecture's equation, written once for the tests in double precision and
// independently of the renderer's code path:
//   I = k_a I_a + sum_j I_j (k_d max(n.l_j,0) + k_s max(n.h_j,0)^m [n.l_j > 0]),  clamped to [0,1].
// Point and directional lights only; the scene's first material.
#pragma once
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "shadelab/scene.h"

namespace shadelab {

inline glm::dvec3 lecture_equation(const Scene& s, glm::dvec3 p, glm::dvec3 n) {
  using glm::dvec3;
  const Material& m = s.mesh.materials[0];
  const dvec3 e = glm::normalize(dvec3(s.camera.eye) - p);
  dvec3 I = dvec3(m.ka) * dvec3(s.ambient);
  for (const Light& light : s.lights) {
    dvec3 l(0.0), Ij(0.0);
    if (auto* pl = std::get_if<PointLight>(&light)) l = glm::normalize(dvec3(pl->position) - p), Ij = pl->color;
    if (auto* dl = std::get_if<DirectionalLight>(&light)) l = glm::normalize(dvec3(dl->direction)), Ij = dl->color;
    const double ndl = glm::dot(n, l);
    const double spec = ndl > 0 ? std::pow(std::max(glm::dot(n, glm::normalize(l + e)), 0.0), double(m.shininess)) : 0.0;
    I += Ij * (dvec3(m.kd) * std::max(ndl, 0.0) + dvec3(m.ks) * spec);
  }
  return glm::clamp(I, 0.0, 1.0);
}

}  // namespace shadelab
