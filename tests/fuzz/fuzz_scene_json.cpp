// fuzz_scene_json: scene JSON text through parse_scene_json_text; a scene
// that parses is resolved (with the built-in model: a fuzzed "model" path is
// dropped, nothing is read from disk) and rendered small.
//
// Allowed: InputError from the parser, UsageError from resolve_scene (a
// combination the parser cannot judge alone, e.g. near >= far). Anything
// else escaping is a bug (libFuzzer reports the uncaught exception), and so
// is a NaN/Inf pixel or a depth outside [0,1].
#include <cstdint>
#include <cstring>
#include <string>
#include <variant>

#include "fuzz_check.h"
#include "shadelab/error.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadelab;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SceneSpec spec;
  try {
    spec = parse_scene_json_text(text, "fuzz.json");
  } catch (const InputError& e) {
    if (std::strncmp(e.what(), "fuzz.json", 9) != 0) fuzz::fail("InputError does not start with the path");
    return 0;
  }

  spec.model.reset();
  // Keep each run cheap: the image small and the light count bounded (a
  // scene may ask for 64x64 samples per area light, legitimately slow).
  if (spec.width) *spec.width = std::min(*spec.width, 48);
  if (spec.height) *spec.height = std::min(*spec.height, 48);
  if (spec.lights) {
    long samples = 0;
    for (const Light& l : *spec.lights)
      samples += std::holds_alternative<AreaLight>(l)
                     ? static_cast<long>(std::get<AreaLight>(l).samples_u) * std::get<AreaLight>(l).samples_v
                     : 1;
    if (samples > 256) return 0;
  }
  RenderSettings base;
  base.width = 32;
  base.height = 24;
  base.threads = 1;
  Limits limits;
  ResolvedScene rs;
  try {
    rs = resolve_scene(spec, base, limits);
  } catch (const UsageError&) {
    return 0;
  }
  Renderer renderer(rs.settings);  // resolve_scene's settings must be ones the renderer takes
  const Frame& f = renderer.render(rs.scene);
  // The background is the user's color, not clamped; check it only where in range.
  glm::vec3 bg = rs.scene.background;
  if (bg.x > 1.0f || bg.y > 1.0f || bg.z > 1.0f) {
    for (std::size_t i = 0; i < f.color.size(); ++i)
      if (f.coverage[i]) {
        for (int c = 0; c < 3; ++c)
          if (!std::isfinite(f.color[i][c]) || f.color[i][c] < -1e-3f || f.color[i][c] > 1.001f)
            fuzz::fail("covered pixel color NaN/Inf or outside [0,1]", static_cast<long>(i), f.color[i][c]);
        if (!(f.depth[i] >= 0.0f && f.depth[i] <= 1.0f)) fuzz::fail("depth outside [0,1]", static_cast<long>(i), f.depth[i]);
      }
    return 0;
  }
  fuzz::check_frame(f, rs.settings.width, rs.settings.height, bg);
  return 0;
}
