// Everything a render needs besides the image settings.
#pragma once
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "shadelab/camera.h"
#include "shadelab/light.h"
#include "shadelab/mesh.h"

namespace shadelab {

struct Scene {
  Mesh mesh;
  glm::mat4 model{1.0f};        // object -> world
  Camera camera;
  std::vector<Light> lights;
  glm::vec3 ambient{1.0f};      // I_a, the global ambient intensity
  glm::vec3 background{0.0f};   // color of uncovered pixels
};

}  // namespace shadelab
