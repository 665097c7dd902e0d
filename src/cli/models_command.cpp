// `shadelab models`: every registered illumination model (built-in, and any
// loaded with --plugin) with its parameters, defaults and valid ranges.
#include <cstdio>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "shadelab/illumination.h"

namespace shadelab::cli {
namespace {

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

int run(bool as_json) {
  const std::vector<IlluminationInfo> models = illumination_models();
  if (as_json) {
    nlohmann::json out = nlohmann::json::array();
    for (const IlluminationInfo& m : models) {
      nlohmann::json params = nlohmann::json::array();
      for (const IlluminationParamInfo& p : m.params)
        params.push_back({{"name", p.name}, {"default", p.default_value}, {"min", p.min_value}, {"max", p.max_value},
                          {"min_open", p.min_open}, {"max_open", p.max_open}, {"range", model_param_range(p)},
                          {"summary", p.summary}});
      out.push_back({{"name", m.name}, {"summary", m.summary}, {"origin", m.origin}, {"params", params}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  for (const IlluminationInfo& m : models) {
    std::cout << m.name << (m.origin == "built-in" ? "" : "  [" + m.origin + "]") << "\n  " << m.summary << "\n";
    for (const IlluminationParamInfo& p : m.params)
      std::cout << "  --param " << p.name << "=" << num(p.default_value) << "  range " << model_param_range(p) << "  "
                << p.summary << "\n";
  }
  return 0;
}

}  // namespace

void add_models_command(CLI::App& app, int& exit_code) {
  auto as_json = std::make_shared<bool>(false);
  CLI::App* cmd = add_command(app, "models", "List the illumination models (--lighting) with their parameters (--param)");
  cmd->add_flag("--json", *as_json, "print JSON instead of text");
  on_run(*cmd, exit_code, [as_json] { return run(*as_json); });
}

}  // namespace shadelab::cli
