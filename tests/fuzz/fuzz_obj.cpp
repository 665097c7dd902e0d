// fuzz_obj: OBJ (+ MTL) text through load_obj with small limits; whatever
// loads is rendered at 32x32 in every mode.
//
// Input: the OBJ text, optionally followed by a line "%%MTL%%" and the text
// of an MTL file, optionally followed by a line "%%PNG%%" and the bytes of a
// texture file. They are written into a private temporary folder as m.obj,
// m.mtl and t.png, so an OBJ line `mtllib m.mtl` loads the MTL part and its
// `map_Kd t.png` the texture (any other name is missing, or refused when it
// leaves the folder).
//
// Allowed outcomes: shadelab::InputError from load_obj; UsageError from
// framing a model that cannot be framed. Anything else escaping is a bug,
// and so is a loaded mesh that breaks its invariants or a frame with a
// NaN/Inf color or a depth outside [0,1] (abort()).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "shadelab/error.h"
#include "shadelab/obj_loader.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace {

std::string g_dir;

void write_file(const std::string& path, std::string_view text) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) shadelab::fuzz::fail("cannot write the fuzz input file");
  if (!text.empty() && std::fwrite(text.data(), 1, text.size(), f) != text.size()) shadelab::fuzz::fail("short write");
  std::fclose(f);
}

void remove_temp_dir() {
  if (g_dir.empty()) return;
  ::unlink((g_dir + "/m.obj").c_str());
  ::unlink((g_dir + "/m.mtl").c_str());
  ::unlink((g_dir + "/t.png").c_str());
  ::rmdir(g_dir.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/shadelab-fuzz-obj-XXXXXX";
  if (!::mkdtemp(tmpl.data())) shadelab::fuzz::fail("mkdtemp failed");
  g_dir = tmpl;
  std::atexit(remove_temp_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadelab;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSep = "\n%%MTL%%\n", kPngSep = "\n%%PNG%%\n";
  const std::size_t sep = in.find(kSep);
  const std::size_t png_sep = sep == std::string_view::npos ? sep : in.find(kPngSep, sep + kSep.size());
  const std::string obj = g_dir + "/m.obj", mtl = g_dir + "/m.mtl", png = g_dir + "/t.png";
  write_file(obj, in.substr(0, sep));
  if (sep != std::string_view::npos) {
    const std::size_t mtl_begin = sep + kSep.size();
    write_file(mtl, in.substr(mtl_begin, png_sep == std::string_view::npos ? png_sep : png_sep - mtl_begin));
  } else {
    ::unlink(mtl.c_str());
  }
  if (png_sep != std::string_view::npos) {
    write_file(png, in.substr(png_sep + kPngSep.size()));
  } else {
    ::unlink(png.c_str());
  }

  ObjLoadOptions options;
  options.limits.max_file_bytes = 1 << 20;
  options.limits.max_line_bytes = 4096;
  options.limits.max_polygon_corners = 300;  // above 255: tinyobj's corner count wraps there
  options.limits.max_triangles = 20000;
  options.limits.max_memory_bytes = 64ull << 20;

  ObjLoadResult loaded;
  try {
    loaded = load_obj(obj, options);
  } catch (const InputError& e) {
    // Every error names the file.
    if (std::strstr(e.what(), obj.c_str()) != e.what()) fuzz::fail("InputError does not start with the path");
    return 0;
  }
  fuzz::check_mesh(loaded.mesh);
  for (const std::string& w : loaded.warnings)
    if (w.find(g_dir) == std::string::npos) fuzz::fail("warning names no file");

  // The crease-angle path builds normals differently; it must agree on the
  // triangles and keep the invariants.
  {
    ObjLoadOptions crease = options;
    crease.crease_angle_deg = 40.0f;
    const ObjLoadResult c = load_obj(obj, crease);
    fuzz::check_mesh(c.mesh);
    if (c.mesh.triangle_count() != loaded.mesh.triangle_count()) fuzz::fail("crease load changed the triangle count");
  }

  Scene scene;
  scene.mesh = std::move(loaded.mesh);
  const Bounds bounds = mesh_bounds(scene.mesh);
  try {
    scene.camera = frame_bounds(bounds, 45.0f, 1.0f);
  } catch (const UsageError&) {
    return 0;
  }
  scene.lights = default_lights(scene.camera, bounds);
  Renderer renderer;  // reused across the modes, as --frames reuses it
  for (Shading mode : fuzz::kAllModes) {
    RenderSettings s;
    s.width = s.height = 32;
    s.shading = mode;
    s.threads = 1;
    s.tile_size = 16;
    renderer.set_settings(s);
    fuzz::check_frame(renderer.render(scene), 32, 32, scene.background);
  }
  return 0;
}
