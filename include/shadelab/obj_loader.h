// Wavefront OBJ/MTL input, through tinyobjloader, with every index and number
// validated (the loader itself keeps out-of-range indices and NaN).
#pragma once
#include <string>
#include <vector>

#include "shadelab/limits.h"
#include "shadelab/mesh.h"

namespace shadelab {

// How MTL values become the lecture's constants (docs/scene-format.md,
// "Material policy"): `policy` maps them the way OpenGL viewers, Blender and
// three.js show such files; `raw` uses Ka, Kd, Ks and Ns literally.
enum class MtlMapping { policy, raw };

struct ObjLoadOptions {
  Limits limits;
  MtlMapping mtl = MtlMapping::policy;
  // Split smooth normals where adjacent faces meet at more than this angle
  // (degrees); <= 0 or >= 180 disables creases. Only used when the file has
  // no normals.
  float crease_angle_deg = 0.0f;
  // Load MTL texture maps (map_Kd, map_Ks) into the materials; false
  // (--no-textures) does not read them at all.
  bool textures = true;
};

struct ObjLoadResult {
  Mesh mesh;
  std::vector<std::string> warnings;  // "path:line: ..." where a line applies
  bool normals_from_file = false;
  std::size_t faces_skipped = 0;      // faces with fewer than 3 corners or degenerate indices
};

// Throws InputError (path, line, what) for anything that makes the file
// unusable. A missing or broken MTL only warns and falls back to the default
// material.
ObjLoadResult load_obj(const std::string& path, const ObjLoadOptions& options = {});

}  // namespace shadelab
