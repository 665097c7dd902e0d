// OBJ output: the mesh as v / vt / vn / f lines, numbers in their shortest
// round-trip form, replaced atomically.
#include "shadelab/obj_writer.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace shadelab {
namespace {

void append_number(std::string& out, float v) {
  char buf[32];
  // Shortest text that reads back to the same float, independent of the locale.
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_vec3(std::string& out, const char* tag, glm::vec3 v) {
  out += tag;
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, v[k]);
  }
  out += '\n';
}

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment, bool write_normals,
               const std::string& mtllib, const std::string& usemtl) {
  const std::size_t nv = mesh.positions.size();
  const bool write_uvs = !mesh.uvs.empty();
  if (write_uvs && mesh.uvs.size() != nv)
    throw OutputError("cannot write " + path + ": the mesh has " + std::to_string(mesh.uvs.size()) +
                      " texture coordinates for " + std::to_string(nv) + " positions");
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
      throw OutputError("cannot write " + path + ": texture coordinate " + std::to_string(i) + " is not finite");
  if (write_normals && mesh.normals.empty()) write_normals = false;
  if (write_normals && mesh.normals.size() != nv)
    throw OutputError("cannot write " + path + ": the mesh has " + std::to_string(mesh.normals.size()) +
                      " normals for " + std::to_string(nv) + " positions");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= nv)
        throw OutputError("cannot write " + path + ": triangle " + std::to_string(t) + " uses vertex " +
                          std::to_string(mesh.triangles[t][k]) + " of " + std::to_string(nv));
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.positions[i][k]) || (write_normals && !std::isfinite(mesh.normals[i][k])))
        throw OutputError("cannot write " + path + ": vertex " + std::to_string(i) + " is not finite");

  std::string out;
  out.reserve(64 + nv * (write_normals ? 80 : 40) + mesh.triangles.size() * 40);
  std::size_t begin = 0;
  while (begin < header_comment.size()) {
    std::size_t end = header_comment.find('\n', begin);
    if (end == std::string::npos) end = header_comment.size();
    out += "# ";
    out.append(header_comment, begin, end - begin);
    out += '\n';
    begin = end + 1;
  }
  out += "# " + std::to_string(nv) + " vertices, " + std::to_string(mesh.triangles.size()) + " triangles\n";
  if (!mtllib.empty()) out += "mtllib " + mtllib + "\n";
  for (const glm::vec3& p : mesh.positions) append_vec3(out, "v", p);
  if (write_uvs)
    for (const glm::vec2& uv : mesh.uvs) {
      out += "vt ";
      append_number(out, uv.x);
      out += ' ';
      append_number(out, uv.y);
      out += '\n';
    }
  if (write_normals)
    for (const glm::vec3& n : mesh.normals) append_vec3(out, "vn", n);
  if (!usemtl.empty()) out += "usemtl " + usemtl + "\n";
  for (const glm::uvec3& t : mesh.triangles) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(std::uint64_t{t[k]} + 1);  // OBJ indices start at 1
      out += ' ';
      out += i;
      if (write_uvs || write_normals) {
        out += '/';
        if (write_uvs) out += i;
      }
      if (write_normals) {
        out += '/';
        out += i;
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out.data(), out.size());
}

}  // namespace shadelab
