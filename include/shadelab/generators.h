// Procedural meshes with exact normals: the test and benchmark models, and
// the tessellations that match the analytic shapes.
#pragma once
#include <string>

#include <glm/vec3.hpp>

#include "shadelab/mesh.h"

namespace shadelab {

// UV sphere: `segments` around the axis (longitude) x `rings` from pole to
// pole (latitude). Triangles: 2 * segments * (rings - 1).
Mesh make_uv_sphere(glm::vec3 center, float radius, int segments, int rings);
// Icosphere: the icosahedron subdivided `level` times (20 * 4^level triangles).
Mesh make_icosphere(glm::vec3 center, float radius, int level);
// Torus around the +Y axis: major radius R, minor radius r.
Mesh make_torus(glm::vec3 center, float major_radius, float minor_radius, int major_segments, int minor_segments);
// Axis-aligned cube with flat faces (24 vertices, 12 triangles per `subdiv`^2).
Mesh make_cube(glm::vec3 center, float size, int subdiv);
// Square in the XZ plane facing +Y, `subdiv` x `subdiv` quads.
Mesh make_plane(glm::vec3 center, float size, int subdiv);

// Writes a mesh as OBJ (v, vn, f v//vn), with a header comment. Throws OutputError.
void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment);

}  // namespace shadelab
