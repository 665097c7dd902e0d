#include "shadelab/camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace shadelab {

// glm's defaults are OpenGL's: right-handed, clip-space z in [-w, w].
glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y_deg), aspect, near, far);
}

}  // namespace shadelab
