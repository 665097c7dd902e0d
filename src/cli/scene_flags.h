// The scene flags `render` and `compare` share: camera, lights, material,
// image size, illumination model. Registered and parsed in one place, so the
// two commands accept the same text and mean the same thing by it.
#pragma once
#include <string>
#include <vector>

#include "shadelab/analytic.h"
#include "shadelab/scene_file.h"

namespace CLI {
class App;
}

namespace shadelab::cli {

struct SceneFlags {
  std::string lighting, size, eye, target, up, ia, ka, kd, ks, background;
  // Numbers arrive as text and are parsed strictly (std::from_chars: no
  // locale, no nan/inf, nothing after the number); CLI11 would take "nan".
  std::string fov, near, far, shininess;
  std::vector<std::string> lights;
  std::vector<std::string> params;  // --param NAME=VALUE
  bool cull = false;
  bool no_textures = false;  // --no-textures
};

// Registers --lighting --size --eye --target --up --fov --near --far --ia
// --ka --kd --ks --shininess --param --light --background --cull
// --no-textures on `cmd`.
void add_scene_flags(CLI::App& cmd, SceneFlags& flags, const std::string& size_help);

// Sets the SceneSpec fields the given flags name (the others stay unset, so
// a scene file or the defaults fill them). Throws UsageError naming the flag.
void apply_scene_flags(const SceneFlags& flags, SceneSpec& spec);

// A --modes list, "flat,gouraud,phong" (any subset, in order; mask is not a
// shading mode to compare). Throws UsageError naming `flag`.
std::vector<Shading> parse_modes(const std::string& text, const std::string& flag);
// One --param NAME=VALUE (the value parsed strictly). Whether the model has
// the parameter is checked once the model is known (resolve_scene).
MaterialParam parse_param_flag(const std::string& text);
extern const char* const kParamFlagHelp;


}  // namespace shadelab::cli
