// The scene flag group of every subcommand that renders a scene (render,
// compare, budget): where the scene comes from (--scene, --shape), camera,
// lights, material, image size, illumination model and its parameters, terms,
// two-sided lighting, MTL mapping, textures, interpolation. Registered and
// parsed in one place, so the commands accept the same text and mean the
// same thing by it; cli/scene_request.h turns them into a scene.
#pragma once
#include <string>
#include <vector>

#include "shadelab/scene_file.h"

namespace CLI {
class App;
}

namespace shadelab::cli {

struct SceneFlags {
  std::string scene_file, shape;
  std::string lighting, size, eye, target, up, ia, ka, kd, ks, background;
  // Numbers arrive as text and are parsed strictly (std::from_chars: no
  // locale, no nan/inf, nothing after the number); CLI11 would take "nan".
  std::string fov, near, far, shininess, crease;
  std::string terms, two_sided, mtl, interpolation;
  std::vector<std::string> lights;
  std::vector<std::string> params;  // --param NAME=VALUE
  bool cull = false, no_textures = false, no_renormalize = false;
};

// The lines of --help that differ between commands (the default size, what
// --shape does there).
struct SceneFlagHelp {
  std::string size = "WxH";
  std::string shape = "an exact analytic surface instead of a model";
};

// Registers --scene --shape --lighting --param --size --eye --target --up
// --fov --near --far --ia --ka --kd --ks --shininess --light --background
// --cull --terms --two-sided --mtl --crease-angle --no-textures
// --interpolation --no-renormalize on `cmd`.
void add_scene_flags(CLI::App& cmd, SceneFlags& flags, const SceneFlagHelp& help);

// Sets the SceneSpec fields the given flags name (the others stay unset, so
// a scene file or the defaults fill them). Throws UsageError naming the flag.
void apply_scene_flags(const SceneFlags& flags, SceneSpec& spec);

// Sets the RenderSettings the flags name (--interpolation, --no-renormalize). Throws UsageError naming the flag.
void apply_setting_flags(const SceneFlags& flags, RenderSettings& settings);

}  // namespace shadelab::cli
