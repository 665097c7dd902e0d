#include "cli/scene_request.h"

#include "cli/cli_common.h"
#include "shadelab/error.h"

namespace shadelab::cli {

SceneRequest build_scene_request(const SceneFlags& flags, const LimitFlags& limits, const ThreadsFlag& threads,
                                 const std::string& model, std::optional<glm::ivec2> default_size) {
  SceneRequest r;
  // Every flag is parsed before any file is read: a bad value fails the
  // same way whatever the inputs.
  r.base.threads = threads.parse();
  r.base.max_fragments = fragment_limit(limits);
  apply_limit_flags(limits, r.limits);
  apply_setting_flags(flags, r.base);
  SceneSpec from_flags;
  apply_scene_flags(flags, from_flags);
  if (!model.empty()) from_flags.model = model;
  if (!flags.shape.empty()) r.shape = parse_shape(flags.shape);

  if (!flags.scene_file.empty()) r.spec = parse_scene_json(flags.scene_file);
  merge_spec(r.spec, from_flags);
  if (!r.spec.width && default_size) r.spec.width = default_size->x, r.spec.height = default_size->y;
  if (r.shape) {
    if (r.spec.model) throw UsageError("--shape renders an analytic surface; give either a model or --shape, not both");
    frame_spec_for_shape(*r.shape, r.spec);
  }
  return r;
}

ResolvedScene resolve_request(const SceneRequest& request, const std::string& model) {
  ResolvedScene rs;
  if (model.empty()) {
    rs = resolve_scene(request.spec, request.base, request.limits);
  } else {
    SceneSpec spec = request.spec;
    spec.model = model;
    rs = resolve_scene(spec, request.base, request.limits);
  }
  for (const std::string& w : rs.warnings) warn(w);
  return rs;
}

void refuse_overwriting_inputs(const std::string& output, const SceneFlags& scene, const SceneRequest& request) {
  refuse_overwriting_input(output, scene.scene_file);
  if (request.spec.model) refuse_overwriting_input(output, *request.spec.model);
}

}  // namespace shadelab::cli
