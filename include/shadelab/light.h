// Light sources. Each type carries only the fields it uses.
#pragma once
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab {

// Infinitely far light. `direction` points from the surface TOWARD the light
// (the lecture's l), so l = normalize(direction) everywhere.
struct DirectionalLight {
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  glm::vec3 color{1.0f};  // I_j
};

// Point light at `position`; l = normalize(position - p). Intensity is
// I_j / (kc + kl d + kq d^2); the default (1,0,0) means no attenuation.
struct PointLight {
  glm::vec3 position{0.0f};
  glm::vec3 color{1.0f};
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // kc, kl, kq
};

// OpenGL 1.x spot light: a point light whose intensity is multiplied by
// max(-l . axis, 0)^exponent inside the cone of half-angle `cutoff_deg`, and
// is zero outside it.
struct SpotLight {
  glm::vec3 position{0.0f};
  glm::vec3 axis{0.0f, 0.0f, -1.0f};  // direction the cone points to
  glm::vec3 color{1.0f};
  float cutoff_deg = 30.0f;  // (0, 90]
  float exponent = 0.0f;     // >= 0
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
};

// Rectangular area light centered at `center`, spanned by edge vectors u and
// v, approximated by samples_u x samples_v point lights at the centers of a
// regular grid, each with color / (samples_u * samples_v).
struct AreaLight {
  glm::vec3 center{0.0f};
  glm::vec3 u{1.0f, 0.0f, 0.0f};
  glm::vec3 v{0.0f, 0.0f, 1.0f};
  glm::vec3 color{1.0f};
  int samples_u = 4;
  int samples_v = 4;
};

using Light = std::variant<DirectionalLight, PointLight, SpotLight, AreaLight>;

}  // namespace shadelab
