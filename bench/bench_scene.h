// The scene of issue 5, shared by the benchmark binaries: a unit UV sphere at
// the origin seen from (0,0,3), one white point light and a blue-ish
// directional light, the lecture's material.
#pragma once
#include <cstdint>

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

// Issue 17's depth-complexity scenes, seen from (0,0,3) down -Z with a 45
// degree vertical field of view (so every quad and triangle below faces the
// camera: constant window depth over each).

// `count` screen-filling quads (two triangles each) at view distances from
// 3.5 to 9.5 in equal steps, drawn back to front or front to back: every
// pixel is covered `count` times.
inline Scene quad_stack_scene(int count, bool front_to_back, float aspect) {
  Scene s = issue5_scene(8, 8);
  s.mesh = Mesh{};
  s.mesh.materials = issue5_scene(8, 8).mesh.materials;
  const float tan_half = 0.41421356f;  // tan(22.5 deg)
  for (int i = 0; i < count; ++i) {
    const int k = front_to_back ? i : count - 1 - i;
    const float dist = 3.5f + 6.0f * static_cast<float>(k) / static_cast<float>(count > 1 ? count - 1 : 1);
    const float hh = 1.05f * dist * tan_half, hw = hh * aspect, z = 3.0f - dist;
    const auto base = static_cast<std::uint32_t>(s.mesh.positions.size());
    for (glm::vec3 p : {glm::vec3(-hw, -hh, z), glm::vec3(hw, -hh, z), glm::vec3(hw, hh, z), glm::vec3(-hw, hh, z)}) {
      s.mesh.positions.push_back(p);
      s.mesh.normals.push_back(glm::vec3(0, 0, 1));
    }
    s.mesh.triangles.push_back({base, base + 1, base + 2});
    s.mesh.triangles.push_back({base, base + 2, base + 3});
  }
  return s;
}

// `count` copies of one triangle (an OBJ's `f 1 2 3` repeated) covering
// about 40 % of the frame at the origin's depth.
inline Scene coincident_scene(int count, float aspect) {
  Scene s = issue5_scene(8, 8);
  s.mesh = Mesh{};
  s.mesh.materials = issue5_scene(8, 8).mesh.materials;
  const float hh = 0.9f * 3.0f * 0.41421356f, hw = hh * aspect;
  s.mesh.positions = {glm::vec3(-hw, -hh, 0), glm::vec3(hw, -hh, 0), glm::vec3(-hw, hh, 0)};
  s.mesh.normals.assign(3, glm::vec3(0, 0, 1));
  s.mesh.triangles.assign(static_cast<std::size_t>(count), glm::uvec3(0, 1, 2));
  return s;
}

}  // namespace shadelab::bench
