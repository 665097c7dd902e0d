#include "serve/render_request.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/suggest.h"
#include "serve/http_error.h"
#include "serve/json_members.h"
#include "shadelab/error.h"

namespace shadelab::serve {
namespace {

using nlohmann::json;

// Error messages name the body as the scene parser's do: "request:LINE: ...".
constexpr const char* kBodyName = "request";

[[noreturn]] void bad(const std::string& what) { throw HttpError(400, what); }

// The whole body as JSON, once the scene parser has read it without the
// extra members: a value only the scanner of json_members accepted (a bare
// word like `tru`) is still a 400, not an escaping parse error.
json parse_body(const std::string& body) {
  try {
    return json::parse(body);
  } catch (const json::parse_error& e) {
    bad(std::string(kBodyName) + ": not valid JSON: " + e.what());
  }
}

Output read_output(const json& v) {
  const std::string name = v.is_string() ? v.get<std::string>() : v.dump();
  if (name == "mesh") return Output::mesh;
  if (name == "exact") return Output::exact;
  if (name == "heatmap") return Output::heatmap;
  const std::string hint = closest_match(name, {"mesh", "exact", "heatmap"});
  bad("output must be \"mesh\", \"exact\" or \"heatmap\", got " + v.dump() + (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
}

void read_extras(const json& root, RenderRequest& r, int max_level) {
  if (auto it = root.find("shape"); it != root.end()) {
    if (!it->is_string()) bad("shape must be a string like \"sphere:0,0,0,1\", got " + std::string(it->type_name()));
    try {
      r.shape = parse_shape(it->get<std::string>());
    } catch (const UsageError& e) {
      bad(std::string("shape: ") + e.what());
    }
  }
  if (auto it = root.find("level"); it != root.end()) {
    if (!r.shape) bad("level tessellates the analytic shape; it needs \"shape\"");
    const double v = it->is_number() ? it->get<double>() : -1.0;
    if (!(v >= 3 && v <= max_level && v == std::floor(v)))
      bad("level must be an integer in [3, " + std::to_string(max_level) + "], got " + it->dump());
    r.level = static_cast<int>(v);
  }
  if (auto it = root.find("output"); it != root.end()) {
    r.output = read_output(*it);
    if (r.output != Output::mesh && !r.shape) bad("output " + it->dump() + " compares with the analytic shape; it needs \"shape\"");
  }
  if (auto it = root.find("heatmap_scale"); it != root.end()) {
    const double v = it->is_number() ? it->get<double>() : -1.0;
    if (!(v > 0 && std::isfinite(v))) bad("heatmap_scale must be a number > 0, got " + it->dump());
    r.heatmap_scale = v;
  }
}

}  // namespace

const std::vector<std::string>& extra_keys() {
  static const std::vector<std::string> keys = {"shape", "level", "output", "heatmap_scale"};
  return keys;
}

RenderRequest parse_render_request(const std::string& body, const ModelDir& models, int max_level) {
  RenderRequest r;
  const std::optional<StrippedJson> stripped = strip_members(body, extra_keys());
  try {
    if (!stripped) {
      parse_scene_json_text(body, kBodyName);  // names the syntax error with its line
      bad("the request body must be one JSON object");
    }
    for (std::size_t i = 0; i < stripped->found.size(); ++i)
      if (std::count(stripped->found.begin(), stripped->found.end(), stripped->found[i]) > 1)
        bad("key '" + stripped->found[i] + "' given twice");
    r.spec = parse_scene_json_text(stripped->text, kBodyName);
  } catch (const InputError& e) {
    bad(e.what());
  } catch (const UsageError& e) {
    bad(e.what());
  }
  read_extras(parse_body(body), r, max_level);

  if (r.spec.model) {
    if (r.shape) bad("give either \"model\" or \"shape\", not both");
    const std::string name = *r.spec.model;
    const std::optional<std::string> path = models.path_of(name);
    if (!path) {
      if (models.root().empty()) bad("model '" + name + "': the server was started without --models DIR");
      const std::string hint = closest_match(name, models.names());
      bad("model '" + name + "' is not one of the models of --models (GET /api/models lists them)" +
          (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    r.spec.model = *path;
  }
  return r;
}

PanelsRequest parse_panels_request(const std::string& body, const ModelDir& models, int max_level, int max_panels) {
  const std::optional<StrippedJson> stripped = strip_members(body, {"panels"});
  if (!stripped) {
    parse_render_request(body, models, max_level);  // names the syntax error with its line
    bad("the request body must be one JSON object");
  }
  if (stripped->found.empty()) bad("panels is missing: give \"panels\": [{\"mode\": \"flat\", \"output\": \"mesh\"}, ...]");
  if (stripped->found.size() > 1) bad("key 'panels' given twice");
  PanelsRequest out;
  out.scene = parse_render_request(stripped->text, models, max_level);
  const json root = parse_body(body);
  if (root.contains("output")) bad("output is given per panel in /api/panels, not for the whole scene");
  const json& list = root["panels"];
  if (!list.is_array() || list.empty() || list.size() > static_cast<std::size_t>(max_panels))
    bad("panels must be an array of 1 to " + std::to_string(max_panels) + " panels, got " +
        (list.is_array() ? std::to_string(list.size()) + " panels" : std::string(list.type_name())));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string which = "panels[" + std::to_string(i) + "]";
    const json& p = list[i];
    if (!p.is_object()) bad(which + " must be an object like {\"mode\": \"flat\", \"output\": \"mesh\"}, got " + p.type_name());
    PanelSpec spec;
    for (const auto& [key, value] : p.items()) {
      if (key == "mode") {
        Shading mode;
        if (!value.is_string() || !parse_shading(value.get<std::string>(), mode)) {
          const std::string hint = value.is_string() ? closest_match(value.get<std::string>(), {"mask", "flat", "gouraud", "phong"}) : "";
          bad(which + ".mode must be \"mask\", \"flat\", \"gouraud\" or \"phong\", got " + value.dump() +
              (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
        }
        spec.mode = mode;
      } else if (key == "output") {
        try {
          spec.output = read_output(value);
        } catch (const HttpError& e) {
          bad(which + "." + e.what());
        }
        if (spec.output != Output::mesh && !out.scene.shape)
          bad(which + ".output " + value.dump() + " compares with the analytic shape; it needs \"shape\"");
      } else {
        const std::string hint = closest_match(key, {"mode", "output"});
        bad("unknown key '" + key + "' in " + which + " (a panel has \"mode\" and \"output\")" +
            (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
      }
    }
    out.panels.push_back(spec);
  }
  return out;
}

}  // namespace shadelab::serve
