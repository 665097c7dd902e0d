// The one path from a command line to a scene, shared by render, compare and
// budget: the --scene file, the scene flags over it, the positional model or
// --shape, the limit flags and --threads become a SceneSpec, the base
// RenderSettings and the Limits that resolve_scene() takes, so the three
// commands load, limit and frame a scene exactly alike.
#pragma once
#include <optional>
#include <string>

#include <glm/vec2.hpp>

#include "cli/flag_groups.h"
#include "cli/limit_flags.h"
#include "cli/scene_flags.h"
#include "shadelab/analytic.h"
#include "shadelab/limits.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {

struct SceneRequest {
  SceneSpec spec;                      // scene file, then flags and the model over it
  std::optional<AnalyticShape> shape;  // --shape: the camera and lights frame it
  RenderSettings base;                 // threads, fragment budget, textures, interpolation
  Limits limits;                       // --max-*
};

// `model` is the positional model ("" for none). `default_size` applies when
// neither the scene file nor --size gives one (render: the library's 800x600).
// Throws UsageError for a bad flag or a model together with --shape, and
// InputError for an unreadable scene file.
SceneRequest build_scene_request(const SceneFlags& scene, const LimitFlags& limits, const ThreadsFlag& threads,
                                 const std::string& model, std::optional<glm::ivec2> default_size = std::nullopt);

// Loads and checks the scene (resolve_scene under the request's limits),
// with `model` in place of the request's when given; prints its warnings.
ResolvedScene resolve_request(const SceneRequest& request, const std::string& model = "");

// The positional model, the scene file and the model a scene file names: the
// inputs an output must not overwrite.
void refuse_overwriting_inputs(const std::string& output, const SceneFlags& scene, const SceneRequest& request);

}  // namespace shadelab::cli
