// Pinhole camera, OpenGL conventions: right-handed world, the camera looks
// down -Z in view space, gluPerspective projection.
#pragma once
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace shadelab {

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 3.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_deg = 45.0f;  // vertical field of view, degrees, in (0, 180)
  float near = 0.1f;        // > 0
  float far = 100.0f;       // > near

  glm::mat4 view() const;                    // lookAt(eye, target, up)
  glm::mat4 projection(float aspect) const;  // perspective(fov_y, aspect, near, far)
};

}  // namespace shadelab
