// Procedural meshes with exact normals: the test and benchmark models, and
// the tessellations that match the analytic shapes. Every generator fills
// positions, normals (the shape's exact unit normals) and triangles, wound
// counter-clockwise seen from outside (OpenGL front faces face outward), and
// leaves vertex_material and materials empty.
#pragma once
#include <string>

#include <glm/vec3.hpp>

#include "shadelab/mesh.h"

namespace shadelab {

// UV sphere: `segments` around the axis (longitude) x `rings` from pole to
// pole (latitude); each pole is one vertex. Triangles: 2 * segments * (rings - 1),
// vertices: segments * (rings - 1) + 2.
Mesh make_uv_sphere(glm::vec3 center, float radius, int segments, int rings);
// Icosphere: the icosahedron subdivided `level` times, with shared vertices
// projected onto the sphere (20 * 4^level triangles, 10 * 4^level + 2 vertices).
Mesh make_icosphere(glm::vec3 center, float radius, int level);
// Torus around the +Y axis: major radius R, minor radius r < R
// (2 * major_segments * minor_segments triangles).
Mesh make_torus(glm::vec3 center, float major_radius, float minor_radius, int major_segments, int minor_segments);
// Axis-aligned cube of edge `size` with flat faces: each face has its own
// (subdiv+1)^2 vertices and 2 * subdiv^2 triangles (24 and 12 at subdiv 1).
Mesh make_cube(glm::vec3 center, float size, int subdiv);
// Which diagonal splits each quad of a plane into two triangles. Corners are
// named by their (x, z): `forward` joins (x0,z0)-(x1,z1), `backward` joins
// (x1,z0)-(x0,z1). The two give different Gouraud images of the same surface.
enum class Diagonal { forward, backward };
// Square of edge `size` in the XZ plane facing +Y, `subdiv` x `subdiv` quads.
Mesh make_plane(glm::vec3 center, float size, int subdiv, Diagonal diagonal = Diagonal::forward);

// Every generator validates its parameters (counts >= their minimum, sizes
// > 0 and finite, at most kMaxGeneratedTriangles) and throws UsageError
// with the reason.
inline constexpr long long kMaxGeneratedTriangles = 50'000'000;

}  // namespace shadelab
