// Generated textured models: an OBJ with texture coordinates, its MTL and a
// checker PNG beside it, so a texture map can be seen and tested without any
// file from outside the project.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/image_io.h"

namespace shadelab {

namespace {

// Light and dark squares: mid-range texels, so the textured surface is
// neither blown out where lit nor black in shade (the issue 14 measures).
const glm::vec3 kLight(0.92f, 0.90f, 0.84f);
const glm::vec3 kDark(0.16f, 0.34f, 0.62f);

}  // namespace

std::vector<glm::vec3> checker_texels(int squares) {
  if (squares < 1 || squares > 256) throw UsageError("--checker must be in [1, 256] squares, got " + std::to_string(squares));
  const int side = squares * kCheckerTexels;
  std::vector<glm::vec3> texels(static_cast<std::size_t>(side) * side);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      texels[static_cast<std::size_t>(j) * side + i] = (i / kCheckerTexels + j / kCheckerTexels) % 2 == 0 ? kLight : kDark;
  return texels;
}

std::vector<std::string> write_checker_obj(const std::string& obj_path, const Mesh& mesh,
                                           const std::string& header_comment, bool write_normals, int squares) {
  namespace fs = std::filesystem;
  if (mesh.uvs.size() != mesh.positions.size())
    throw OutputError("cannot write " + obj_path + ": a textured model needs one texture coordinate per vertex");
  const std::vector<glm::vec3> bottom_up = checker_texels(squares);
  const int side = squares * kCheckerTexels;
  // PNG rows run top to bottom.
  std::vector<glm::vec3> rows(bottom_up.size());
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      rows[static_cast<std::size_t>(side - 1 - j) * side + i] = bottom_up[static_cast<std::size_t>(j) * side + i];

  const fs::path obj(obj_path);
  const std::string stem = obj.stem().string();
  const fs::path mtl = obj.parent_path() / (stem + ".mtl");
  const fs::path png = obj.parent_path() / (stem + "_checker.png");
  const std::vector<std::uint8_t> png_bytes = encode_png(side, side, rows);
  write_file_atomic(png.string(), png_bytes.data(), png_bytes.size());

  std::string text;
  for (std::size_t begin = 0; begin < header_comment.size();) {
    std::size_t end = header_comment.find('\n', begin);
    if (end == std::string::npos) end = header_comment.size();
    text += "# " + header_comment.substr(begin, end - begin) + "\n";
    begin = end + 1;
  }
  // Kd 1: the texture is the surface's color (T scales k_a I_a + k_d terms),
  // with a white highlight; the material policy shares Kd between the
  // ambient and diffuse terms as it does for any MTL.
  text += "newmtl checker\nKd 1 1 1\nKs 0.3 0.3 0.3\nNs 32\nillum 2\nmap_Kd " + png.filename().string() + "\n";
  write_file_atomic(mtl.string(), text.data(), text.size());

  write_obj(obj_path, mesh, header_comment, write_normals, mtl.filename().string(), "checker");
  return {obj_path, mtl.string(), png.string()};
}

}  // namespace shadelab
