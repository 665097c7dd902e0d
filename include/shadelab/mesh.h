// Triangle mesh, ready to render: every vertex has a position, a normal and a
// material, so a triangle's three corners can be interpolated directly.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "shadelab/material.h"

namespace shadelab {

struct Mesh {
  std::vector<glm::vec3> positions;     // object space
  std::vector<glm::vec3> normals;       // object space, unit length, one per position
  std::vector<glm::vec2> uvs;           // texture coordinates (OBJ vt; v = 0 at the image's bottom row), one per position, or empty
  std::vector<std::uint32_t> vertex_material;  // index into `materials`, one per position (empty = all 0)
  std::vector<glm::uvec3> triangles;    // indices into positions/normals, any winding
  std::vector<Material> materials;      // at least one when rendered; empty = the default material

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

// The lecture's convention for missing normals: for each position, the
// normalized sum of the face normals of the triangles that use it, each
// weighted by the triangle's area (the un-normalized cross product does both).
// A vertex whose faces cancel (or that no face uses) gets the normal of the
// first face that uses it, or +Z.
void compute_smooth_normals(Mesh& mesh);

struct Bounds {
  glm::vec3 min{0.0f}, max{0.0f};
  bool empty = true;
  // Distance from the box center to the farthest point, when known (0 =
  // unknown: half the diagonal is used). Framing a sphere by its box alone
  // would leave it sqrt(3) times too small in the image.
  float radius = 0.0f;
};
Bounds mesh_bounds(const Mesh& mesh);

}  // namespace shadelab
