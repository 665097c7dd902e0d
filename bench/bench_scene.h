// The scene of issue 5, shared by the benchmark binaries: a unit UV sphere at
// the origin seen from (0,0,3), one white point light and a blue-ish
// directional light, the lecture's material.
#pragma once
#include "shadelab/generators.h"
#include "shadelab/scene.h"

namespace shadelab::bench {

inline Scene issue5_scene(int segments, int rings) {
  Scene s;
  s.mesh = make_uv_sphere(glm::vec3(0.0f), 1.0f, segments, rings);
  Material m;
  m.ka = glm::vec3(0.1f);
  m.kd = glm::vec3(0.8f, 0.3f, 0.2f);
  m.ks = glm::vec3(0.6f);
  m.shininess = 40.0f;
  s.mesh.materials = {m};
  s.camera.eye = glm::vec3(0, 0, 3);
  s.camera.target = glm::vec3(0);
  s.camera.up = glm::vec3(0, 1, 0);
  s.camera.fov_y_deg = 45.0f;
  s.camera.near = 0.1f;
  s.camera.far = 100.0f;
  s.lights = {PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)},
              DirectionalLight{glm::vec3(-1, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.4f)}};
  s.ambient = glm::vec3(1.0f);
  return s;
}

}  // namespace shadelab::bench
