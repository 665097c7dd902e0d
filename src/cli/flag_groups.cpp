#include "cli/flag_groups.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/limit_flags.h"
#include "cli/scene_flags.h"
#include "core/strict_parse.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"

namespace shadelab::cli {
namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string list;
  for (const std::string& s : items) list += (list.empty() ? "" : ", ") + s;
  return list;
}

// "unknown FLAG 'WORD'; did you mean 'X'? (A, B, C)"
UsageError unknown_word(const std::string& flag, const std::string& word, const std::vector<std::string>& names) {
  const std::string hint = closest(word, names);
  return UsageError("unknown " + flag + " '" + word + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") + " (" +
                    joined(names) + ")");
}

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const auto& m : illumination_models()) names.push_back(m.name);
  return names;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

int ThreadsFlag::parse() const {
  if (text.empty()) return 0;
  return static_cast<int>(count_flag(text, "--threads", 0, static_cast<std::uint64_t>(kMaxThreads)));
}

void add_threads_flag(CLI::App& cmd, ThreadsFlag& flag) {
  cmd.add_option("--threads", flag.text,
                 "worker threads, at most " + std::to_string(kMaxThreads) + " (default 0: all cores)");
}

Shading parse_mode(const std::string& text, const std::string& flag) {
  Shading s;
  if (!parse_shading(text, s)) throw unknown_word(flag, text, {"mask", "flat", "gouraud", "phong"});
  return s;
}

std::vector<Shading> parse_modes(const std::string& text, const std::string& flag) {
  std::vector<Shading> modes;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != ',') continue;
    const std::string word = text.substr(start, i - start);
    start = i + 1;
    Shading s;
    if (!parse_shading(word, s) || s == Shading::mask) {
      const std::string hint = closest(word, {"flat", "gouraud", "phong"});
      throw UsageError(flag + ": unknown mode '" + word + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                       " (flat, gouraud, phong)");
    }
    modes.push_back(s);
  }
  return modes;
}

void add_mode_flag(CLI::App& cmd, std::string& text) {
  cmd.add_option("--mode", text, "mask | flat | gouraud | phong (default phong)");
}

void add_modes_flag(CLI::App& cmd, std::string& text) {
  auto* o = cmd.add_option("--modes", text, "shading modes to compare, comma-separated: any of flat,gouraud,phong");
  if (!text.empty()) o->capture_default_str();
}

std::vector<int> parse_levels(const std::string& text) {
  std::vector<int> levels;
  for (float v : parse_float_list(text, "--levels")) {
    if (v < 3 || v > 4096 || v != std::floor(v)) throw UsageError("--levels: each level is an integer in [3, 4096]");
    levels.push_back(static_cast<int>(v));
  }
  return levels;
}

void add_levels_flag(CLI::App& cmd, std::string& text, const std::string& help) {
  auto* o = cmd.add_option("--levels", text, help);
  if (!text.empty()) o->capture_default_str();
}

void check_lighting(const std::string& name) {
  if (!has_illumination_model(name)) throw unknown_word("--lighting", name, model_names());
}

void add_lighting_flag(CLI::App& cmd, std::string& name) {
  std::string models;
  for (const std::string& m : model_names()) models += (models.empty() ? "" : " | ") + m;
  cmd.add_option("--lighting", name, "illumination model: " + models + " (default blinn-phong)");
}

MaterialParam parse_param_flag(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--param '" + text + "' must be NAME=VALUE, e.g. --param roughness=0.3");
  return {text.substr(0, eq), parse_float_strict(text.substr(eq + 1), "--param " + text.substr(0, eq)), true};
}

void add_param_flag(CLI::App& cmd, std::vector<std::string>& params) {
  cmd.add_option("--param", params,
                 "an illumination-model parameter NAME=VALUE on every material (repeatable; see `shadelab models`)");
}

void apply_param_flags(const std::vector<std::string>& flags, const std::string& lighting, std::vector<MaterialParam>& params) {
  for (const std::string& p : flags) set_material_param(params, parse_param_flag(p));
  if (const IlluminationModel* model = find_illumination_model(lighting.empty() ? "blinn-phong" : lighting)) {
    try {
      model_param_values(*model, params);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
}

void add_output_flag(CLI::App& cmd, std::string& path, const std::string& help) {
  cmd.add_option("-o,--output", path, help)->required();
}

CLI::Option* add_output_dir_flag(CLI::App& cmd, std::string& dir, const std::string& help) {
  return cmd.add_option("-o,--out", dir, help);
}

void check_output_file(const std::string& path, const std::string& flag, const std::vector<std::string>& allowed,
                       const std::string& kind) {
  if (path.empty()) return;
  const std::string ext = lower_extension(path);
  if (std::find(allowed.begin(), allowed.end(), ext) == allowed.end())
    throw OutputError(path + ": unsupported " + kind + " type '" + ext + "' for " + flag + " (supported: " + joined(allowed) + ")");
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw OutputError(path + ": is a directory (" + flag + ")");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) throw OutputError(path + ": the folder '" + dir.string() + "' does not exist (" + flag + ")");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError(path + ": the folder '" + dir.string() + "' is not writable (" + flag + ")");
}

void refuse_overwriting_input(const std::string& output, const std::string& input) {
  if (output.empty() || input.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && std::filesystem::equivalent(output, input, ec))
    throw UsageError("output " + output + " is the input file " + input + "; refusing to overwrite an input");
}

std::vector<FlagGroup> flag_groups() {
  std::vector<FlagGroup> groups;
  auto collect = [&](const std::string& name, const std::function<void(CLI::App&)>& add) {
    CLI::App scratch;
    add(scratch);
    FlagGroup g{name, {}, {}};
    for (const CLI::Option* o : scratch.get_options()) {
      for (const std::string& n : o->get_lnames()) {
        if (n == "help") continue;
        g.flags.push_back("--" + n);
        g.takes_value.push_back(o->get_expected_min() > 0);  // 0: a switch (--cull)
      }
    }
    groups.push_back(std::move(g));
  };
  std::string text;
  std::vector<std::string> list;
  ThreadsFlag threads;
  SceneFlags scene;
  LimitFlags limits;
  collect("threads", [&](CLI::App& c) { add_threads_flag(c, threads); });
  collect("mode", [&](CLI::App& c) { add_mode_flag(c, text); });
  collect("modes", [&](CLI::App& c) { add_modes_flag(c, text); });
  collect("levels", [&](CLI::App& c) { add_levels_flag(c, text, ""); });
  collect("lighting", [&](CLI::App& c) { add_lighting_flag(c, text); });
  collect("param", [&](CLI::App& c) { add_param_flag(c, list); });
  collect("scene", [&](CLI::App& c) { add_scene_flags(c, scene, {}); });
  collect("limits", [&](CLI::App& c) { add_limit_flags(c, limits, LimitSet::renders); });
  return groups;
}

}  // namespace shadelab::cli
