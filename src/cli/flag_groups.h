// The flag groups every subcommand draws from: threads, shading modes,
// tessellation levels, illumination model and its parameters, output files.
// Each group registers its flags on a CLI11 command and parses their text
// into a typed value, so a flag is spelled, parsed and refused the same way
// (same message, exit 2 for a bad value, 4 for an unusable output) in every
// subcommand that has it. The scene flags (cli/scene_flags.h) and the limit
// flags (cli/limit_flags.h) are groups of the same kind.
#pragma once
#include <string>
#include <vector>

#include "shadelab/material.h"
#include "shadelab/render.h"

namespace CLI {
class App;
class Option;
}

namespace shadelab::cli {

// --threads N: worker threads, 0 = all cores, at most kMaxThreads.
struct ThreadsFlag {
  std::string text;
  int parse() const;  // UsageError naming --threads
};
void add_threads_flag(CLI::App& cmd, ThreadsFlag& flag);

// --mode M (one of mask, flat, gouraud, phong) and --modes M,M,... (any of
// flat, gouraud, phong, in order; mask is not a mode to compare). Unknown
// names get a "did you mean".
Shading parse_mode(const std::string& text, const std::string& flag);
std::vector<Shading> parse_modes(const std::string& text, const std::string& flag);
void add_mode_flag(CLI::App& cmd, std::string& text);
// `text` holds the default list (empty: the command's own default).
void add_modes_flag(CLI::App& cmd, std::string& text);

// --levels L,L,...: tessellation levels, each a whole number in [3, 4096].
std::vector<int> parse_levels(const std::string& text);
void add_levels_flag(CLI::App& cmd, std::string& text, const std::string& help);

// --lighting NAME: an illumination model of the registry ("did you mean"
// otherwise), and --param NAME=VALUE (repeatable) for its parameters.
void check_lighting(const std::string& name);
void add_lighting_flag(CLI::App& cmd, std::string& name);
MaterialParam parse_param_flag(const std::string& text);
void add_param_flag(CLI::App& cmd, std::vector<std::string>& params);
// Every --param on `params`; with a model named, each is checked against the
// model's declared parameters and ranges (UsageError, "did you mean").
void apply_param_flags(const std::vector<std::string>& flags, const std::string& lighting,
                       std::vector<MaterialParam>& params);

// -o,--output FILE, required: a command's one output file (its types in `help`).
void add_output_flag(CLI::App& cmd, std::string& path, const std::string& help);
// -o,--out DIR: the folder a command writes its files into.
CLI::Option* add_output_dir_flag(CLI::App& cmd, std::string& dir, const std::string& help);

// An output file named by `flag`: its extension (any case) among `allowed`
// ("unsupported KIND type" otherwise), its folder existing and writable, not
// a directory. OutputError otherwise. Checked before anything is loaded or
// rendered, so a typo fails at once.
void check_output_file(const std::string& path, const std::string& flag, const std::vector<std::string>& allowed,
                       const std::string& kind = "image");
// UsageError when `output` is the file `input` (an input is never overwritten).
void refuse_overwriting_input(const std::string& output, const std::string& input);

// The groups by name with the long flags each registers (read off a scratch
// CLI11 command), for `--help` cross-checks and the tests that run every
// shared flag through every subcommand.
struct FlagGroup {
  std::string name;
  std::vector<std::string> flags;  // "--threads", ...
  std::vector<bool> takes_value;   // parallel to flags: false for switches
};
std::vector<FlagGroup> flag_groups();

}  // namespace shadelab::cli
