// Writing a mesh as an OBJ file (the reader is obj_loader.h).
#pragma once
#include <string>

#include "shadelab/mesh.h"

namespace shadelab {

// Writes a mesh as OBJ (v, vn, f v//vn; or v and f v when `write_normals` is
// false or the mesh has none), numbers in the shortest form that reads back
// to the same float. Each line of `header_comment` becomes a "# " line. The
// file is replaced atomically. Throws OutputError.
void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment,
               bool write_normals = true);

}  // namespace shadelab
