// Writing a mesh as an OBJ file (the reader is obj_loader.h).
#pragma once
#include <string>
#include <vector>

#include "shadelab/mesh.h"

namespace shadelab {

// Writes a mesh as OBJ (v, vt when the mesh has uvs, vn; faces v/vt/vn,
// v//vn, v/vt or v), numbers in the shortest form that reads back to the same
// float. Each line of `header_comment` becomes a "# " line. With `mtllib`,
// the file names that MTL and its faces use its material `usemtl`. The file
// is replaced atomically. Throws OutputError.
void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment,
               bool write_normals = true, const std::string& mtllib = "", const std::string& usemtl = "");

// Writes `obj_path` with its material beside it: STEM.mtl naming map_Kd
// STEM_checker.png, and that PNG (checker_texels(squares), generators.h). The
// PNG and MTL are written first, each atomically, so the OBJ never names a
// file that is not there. The mesh must have uvs. Returns the three paths
// written.
std::vector<std::string> write_checker_obj(const std::string& obj_path, const Mesh& mesh,
                                           const std::string& header_comment, bool write_normals, int squares);

}  // namespace shadelab
