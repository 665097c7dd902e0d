// Lights prepared for shading: every light type reduced to one flat record,
// area lights expanded into their grid of point samples, dark lights dropped.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "shadelab/light.h"

namespace shadelab {

struct PreparedLight {
  enum Kind { directional, point, spot };
  Kind kind = point;
  glm::vec3 position{0.0f};   // point, spot (world space)
  glm::vec3 direction{0.0f};  // directional: unit vector toward the light
  glm::vec3 axis{0.0f};       // spot: unit cone axis
  glm::vec3 color{1.0f};      // I_j
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
  bool attenuated = false;    // attenuation != (1,0,0)
  float cos_cutoff = -1.0f;   // spot: cos(cutoff)
  float exponent = 0.0f;      // spot exponent
};

// Appends the prepared form of `lights` to `out` (cleared first).
void prepare_lights(const std::vector<Light>& lights, std::vector<PreparedLight>& out);

}  // namespace shadelab
