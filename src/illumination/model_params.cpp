// A model's declared parameters against the values a material gives.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/suggest.h"
#include "shadelab/illumination.h"

namespace shadelab {
namespace {

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

}  // namespace

std::string model_param_range(const IlluminationParamInfo& p) {
  return std::string(p.min_open ? "(" : "[") + num(p.min_value) + ", " + num(p.max_value) + (p.max_open ? ")" : "]");
}

std::string model_param_problem(const IlluminationParamInfo& p, float value) {
  const bool below = p.min_open ? !(value > p.min_value) : !(value >= p.min_value);
  const bool above = p.max_open ? !(value < p.max_value) : !(value <= p.max_value);
  if (std::isfinite(value) && !below && !above) return "";
  return p.name + " = " + num(value) + " is out of range " + model_param_range(p);
}

ModelParams model_param_values(const IlluminationModel& model, const std::vector<MaterialParam>& given) {
  ModelParams out;
  const auto& declared = model.info.params;
  for (std::size_t i = 0; i < declared.size(); ++i) out.value[i] = declared[i].default_value;
  for (const MaterialParam& g : given) {
    std::size_t i = 0;
    while (i < declared.size() && declared[i].name != g.name) ++i;
    if (i == declared.size()) {
      if (!g.strict) continue;
      std::vector<std::string> names;
      std::string list;
      for (const IlluminationParamInfo& d : declared) {
        names.push_back(d.name);
        list += (list.empty() ? "" : ", ") + d.name;
      }
      const std::string hint = closest_match(g.name, names);
      throw std::invalid_argument("illumination model '" + model.info.name + "' has no parameter '" + g.name + "'" +
                                  (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                                  (list.empty() ? " (it has none)" : " (its parameters: " + list + ")"));
    }
    if (const std::string problem = model_param_problem(declared[i], g.value); !problem.empty())
      throw std::invalid_argument(model.info.name + ": " + problem);
    out.value[i] = g.value;
  }
  return out;
}

}  // namespace shadelab
