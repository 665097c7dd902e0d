// Procedural meshes with exact normals: the test and benchmark models, and
// the tessellations that match the analytic shapes. Every generator fills
// positions, normals (the shape's exact unit normals) and triangles, wound
// counter-clockwise seen from outside (OpenGL front faces face outward), and
// leaves vertex_material and materials empty. The torus and the plane also
// fill texture coordinates (uvs) on request: the parametrization's (u, v) in
// [0, 1], with the seams' vertices doubled so each side has its own.
#pragma once
#include <string>
#include <vector>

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
// (2 * major_segments * minor_segments triangles; major_segments *
// minor_segments vertices, or (major_segments + 1) * (minor_segments + 1) with
// uvs: u = phi / 2 pi around +Y, v = theta / 2 pi around the tube).
Mesh make_torus(glm::vec3 center, float major_radius, float minor_radius, int major_segments, int minor_segments,
                bool uvs = false);
// Axis-aligned cube of edge `size` with flat faces: each face has its own
// (subdiv+1)^2 vertices and 2 * subdiv^2 triangles (24 and 12 at subdiv 1).
Mesh make_cube(glm::vec3 center, float size, int subdiv);
// Which diagonal splits each quad of a plane into two triangles. Corners are
// named by their (x, z): `forward` joins (x0,z0)-(x1,z1), `backward` joins
// (x1,z0)-(x0,z1). The two give different Gouraud images of the same surface.
enum class Diagonal { forward, backward };
// Square of edge `size` in the XZ plane facing +Y, `subdiv` x `subdiv` quads.
// uvs: u runs along +X, v along -Z (seen from +Y with +Z down, the image
// stands upright), both 0 to 1.
Mesh make_plane(glm::vec3 center, float size, int subdiv, Diagonal diagonal = Diagonal::forward, bool uvs = false);

// Every generator validates its parameters (counts >= their minimum, sizes
// > 0 and finite, at most kMaxGeneratedTriangles) and throws UsageError
// with the reason.
inline constexpr long long kMaxGeneratedTriangles = 50'000'000;

// Writes a mesh as OBJ (v, vt when the mesh has uvs, vn; faces v/vt/vn,
// v//vn, v/vt or v), numbers in the shortest form that reads back to the same
// float. Each line of `header_comment` becomes a "# " line. With `mtllib`,
// the file names that MTL and its faces use its material `usemtl`. The file
// is replaced atomically. Throws OutputError.
void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment,
               bool write_normals = true, const std::string& mtllib = "", const std::string& usemtl = "");

// A checker texture for generated models: `squares` x `squares` squares of
// kCheckerTexels texels each, alternating light and dark, starting light at
// the bottom-left (u = v = 0). Bottom-up RGB texels, as make_texture takes them.
inline constexpr int kCheckerTexels = 16;
std::vector<glm::vec3> checker_texels(int squares);

// Writes `obj_path` with its material beside it: STEM.mtl naming map_Kd
// STEM_checker.png, and that PNG (checker_texels(squares)). The PNG and MTL
// are written first, each atomically, so the OBJ never names a file that is
// not there. The mesh must have uvs. Returns the three paths written.
std::vector<std::string> write_checker_obj(const std::string& obj_path, const Mesh& mesh,
                                           const std::string& header_comment, bool write_normals, int squares);

}  // namespace shadelab
