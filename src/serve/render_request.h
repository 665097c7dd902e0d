// A POST /api/render body: a scene in the scene-file format
// (docs/scene-format.md, read by the same parser with the same strictness)
// plus the top-level keys the scene format has no words for:
//   "shape":  "sphere:CX,CY,CZ,R" | "torus:..." | "plane:..."   an analytic shape instead of a model
//   "level":  integer                                           its tessellation (default 16, as compare)
//   "output": "mesh" | "exact" | "heatmap"                      what image comes back (default "mesh")
//   "heatmap_scale": number > 0                                 the error shown white (default: the largest)
// A POST /api/panels body is the same scene (without "output") plus
//   "panels": [{"mode": "flat", "output": "mesh"}, ...]          1 to max_panels panels, each as
//             /api/render of the scene with that shading.mode and output (both optional)
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "serve/model_dir.h"
#include "shadelab/analytic.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::serve {

enum class Output { mesh, exact, heatmap };

struct RenderRequest {
  SceneSpec spec;  // `model` already mapped to its file in --models DIR
  std::optional<AnalyticShape> shape;
  int level = 16;
  Output output = Output::mesh;
  std::optional<double> heatmap_scale;
};

inline constexpr int kDefaultLevel = 16;
// The keys a request may have beyond the scene format's.
const std::vector<std::string>& extra_keys();

// Throws HttpError(400) naming the key that is wrong.
RenderRequest parse_render_request(const std::string& body, const ModelDir& models, int max_level);

struct PanelSpec {
  std::optional<Shading> mode;  // none: the scene's
  Output output = Output::mesh;
};
struct PanelsRequest {
  RenderRequest scene;  // the body without "panels", read as a /api/render body
  std::vector<PanelSpec> panels;
};

// Throws HttpError(400) naming the key (and the panel) that is wrong.
PanelsRequest parse_panels_request(const std::string& body, const ModelDir& models, int max_level, int max_panels);

}  // namespace shadelab::serve
