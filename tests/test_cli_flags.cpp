// The shared flag layer through the real binary: every flag of a flag group
// (src/cli/flag_groups.h's registry) is refused with the same message and
// exit code by every subcommand that has it, and every subcommand on the
// scene-request path (render, compare, budget: the ones taking --scene)
// holds every --max-* limit exactly as `render` does. Subcommands and their
// flags are read from `shadelab --help` and `shadelab SUB --help`, so a new
// subcommand or group flag is covered without editing this file (a group
// flag with no bad value below fails, asking for one).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/flag_groups.h"
#include "corpus/run_cli.h"
#include "scratch.h"

namespace fs = std::filesystem;
using shadelab::testing::CliResult;
using shadelab::testing::run_cli;

namespace {

struct HelpOption {
  std::vector<std::string> names;  // "-o", "--output"; a positional's name
  bool positional = false, required = false;
};

// The options and positionals of `shadelab ARGS --help`, as CLI11 prints them.
std::vector<HelpOption> help_options(const std::vector<std::string>& args) {
  std::vector<std::string> argv = args;
  argv.push_back("--help");
  const CliResult r = run_cli(argv, 30.0);
  std::vector<HelpOption> out;
  std::istringstream in(r.output);
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') {
      section = line;
      continue;
    }
    if (line.rfind("  ", 0) != 0 || line.size() < 3 || line[2] == ' ') continue;
    if (section != "Options:" && section != "Positionals:") continue;
    HelpOption o;
    o.positional = section == "Positionals:";
    std::istringstream words(line);
    std::string names;
    words >> names;
    std::stringstream split(names);
    for (std::string n; std::getline(split, n, ',');) o.names.push_back(n);
    o.required = line.find(" REQUIRED ") != std::string::npos;
    out.push_back(o);
  }
  return out;
}

std::vector<std::string> subcommands() {
  const CliResult r = run_cli({"--help"}, 30.0);
  std::vector<std::string> names;
  std::istringstream in(r.output);
  std::string line;
  bool in_list = false;
  while (std::getline(in, line)) {
    if (line == "Subcommands:") in_list = true;
    else if (in_list && line.rfind("  ", 0) == 0) names.push_back(line.substr(2, line.find(' ', 2) - 2));
    else if (in_list) in_list = false;
  }
  return names;
}

bool has_flag(const std::vector<HelpOption>& options, const std::string& flag) {
  for (const HelpOption& o : options)
    if (std::find(o.names.begin(), o.names.end(), flag) != o.names.end()) return true;
  return false;
}

// The first "shadelab: error: ..." line of an output ("" if none).
std::string error_line(const std::string& output) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("shadelab: error: ", 0) == 0) return line;
  return "";
}

class CliFlags : public shadelab::testing::ScratchDirTest {
 protected:
  // The arguments a subcommand requires (CLI11's REQUIRED: -o, positionals),
  // each given a file in the scratch folder (`out.png`: a name every
  // command's outputs accept), and what else it needs to get as far as
  // rendering.
  std::vector<std::string> base_args(const std::string& sub, const std::vector<HelpOption>& options) const {
    std::vector<std::string> args{sub};
    for (const HelpOption& o : options) {
      if (!o.required) continue;
      if (!o.positional) args.push_back(o.names.back());
      args.push_back(p("out.png"));
    }
    if (sub == "budget") args.insert(args.end(), {"--target-rmse", "0.01", "-q", "--frames", "1"});
    return args;
  }
};

// A value each shared flag must refuse, and the exit code it is refused with
// (2 usage; 3 for a scene file that is not there).
const std::map<std::string, std::pair<std::string, int>>& bad_values() {
  static const std::map<std::string, std::pair<std::string, int>> values = {
      {"--threads", {"-1", 2}},
      {"--mode", {"phongg", 2}},
      {"--modes", {"flat,phongg", 2}},
      {"--levels", {"2", 2}},
      {"--lighting", {"blinn-phongg", 2}},
      {"--param", {"roughness", 2}},
      {"--scene", {"/nonexistent/scene.json", 3}},
      {"--shape", {"cone:1", 2}},
      {"--size", {"0x5", 2}},
      {"--eye", {"1,2", 2}},
      {"--target", {"1,2", 2}},
      {"--up", {"1,2", 2}},
      {"--fov", {"nan", 2}},
      {"--near", {"1e", 2}},
      {"--far", {"inf", 2}},
      {"--ia", {"1,2", 2}},
      {"--ka", {"1,2,x", 2}},
      {"--kd", {"1,2", 2}},
      {"--ks", {"nan,0,0", 2}},
      {"--shininess", {"nan", 2}},
      {"--light", {"bogus:1,2,3", 2}},
      {"--background", {"1", 2}},
      {"--terms", {"ambient,glow", 2}},
      {"--two-sided", {"maybe", 2}},
      {"--mtl", {"rawr", 2}},
      {"--crease-angle", {"200", 2}},
      {"--interpolation", {"linear", 2}},
      {"--max-size", {"0", 2}},
      {"--max-triangles", {"-1", 2}},
      {"--max-file-mb", {"nan", 2}},
      {"--max-memory-mb", {"0", 2}},
      {"--max-line", {"0x10", 2}},
      {"--max-corners", {"2", 2}},
      {"--max-fragments", {"0", 2}},
  };
  return values;
}

}  // namespace

TEST_F(CliFlags, EverySharedFlagIsRefusedAlikeByEverySubcommandThatHasIt) {
  std::map<std::string, std::vector<HelpOption>> help;
  for (const std::string& sub : subcommands()) help[sub] = help_options({sub});
  ASSERT_GE(help.size(), 5u) << "shadelab --help lists too few subcommands";

  std::set<std::string> checked;
  for (const shadelab::cli::FlagGroup& group : shadelab::cli::flag_groups()) {
    for (std::size_t i = 0; i < group.flags.size(); ++i) {
      const std::string& flag = group.flags[i];
      if (!group.takes_value[i] || !checked.insert(flag).second) continue;  // switches have no bad value
      const auto bad = bad_values().find(flag);
      if (bad == bad_values().end()) {
        ADD_FAILURE() << "group '" << group.name << "' has " << flag << ", which has no bad value in this test: add one";
        continue;
      }
      std::string first_sub, first_message;
      int users = 0;
      for (const auto& [sub, options] : help) {
        if (!has_flag(options, flag)) continue;
        ++users;
        std::vector<std::string> args = base_args(sub, options);
        args.push_back(flag);
        args.push_back(bad->second.first);
        const CliResult r = run_cli(args, 30.0);
        EXPECT_EQ(r.exit_code, bad->second.second) << sub << " " << flag << " " << bad->second.first << ": " << r.describe();
        const std::string message = error_line(r.output);
        EXPECT_NE(message.find(flag.substr(2)), std::string::npos)
            << sub << ": the error does not name " << flag << ": " << r.describe();
        if (first_sub.empty()) {
          first_sub = sub, first_message = message;
        } else {
          EXPECT_EQ(message, first_message) << flag << " " << bad->second.first << ": " << sub << " and " << first_sub
                                            << " say it differently";
        }
      }
      EXPECT_GE(users, 1) << flag << " is in no subcommand's --help";
    }
  }
  EXPECT_GE(checked.size(), 20u);
}

// Every subcommand that builds its scene through the scene-request path
// (it takes --scene) offers every limit flag and refuses over-limit input
// with the limit's exit code and message, as `render` does.
TEST_F(CliFlags, EveryScenePathSubcommandHoldsEveryLimitAsRender) {
  // A 10 x 10 grid of quads (200 triangles after triangulation) facing the
  // default camera: enough geometry for budget's level-of-detail search.
  const std::string grid = p("grid.obj");
  {
    std::ofstream o(grid);
    for (int y = 0; y <= 10; ++y)
      for (int x = 0; x <= 10; ++x) o << "v " << x * 0.1 - 0.5 << " " << y * 0.1 - 0.5 << " 0\n";
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) {
        const int a = y * 11 + x + 1;
        o << "f " << a << " " << a + 1 << " " << a + 12 << " " << a + 11 << "\n";
      }
  }
  struct Case {
    std::string limit;
    std::vector<std::string> args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--max-triangles", {grid, "--size", "32x24", "--max-triangles", "100"}, 3,
       "needs 200 triangles after triangulation, over the limit of 100 (raise it with --max-triangles)"},
      {"--max-file-mb", {grid, "--size", "32x24", "--max-file-mb", "0.001"}, 3, "bytes (raise it with --max-file-mb)"},
      {"--max-line", {grid, "--size", "32x24", "--max-line", "8"}, 3, "over the limit of 8 bytes (raise it with --max-line)"},
      {"--max-corners", {grid, "--size", "32x24", "--max-corners", "3"}, 3, "over the limit of 3 (raise it with --max-corners)"},
      {"--max-memory-mb", {grid, "--size", "32x24", "--max-memory-mb", "0.001"}, 3,
       "loading 200 triangles needs about 1 MiB, over the limit of 0 MiB (raise it with --max-memory-mb)"},
      // An image too large for the limits is a usage error (docs/robustness.md).
      {"--max-memory-mb", {grid, "--size", "4000x3000", "--max-size", "4000", "--max-memory-mb", "1"}, 2,
       "; the limit is 1 MiB (raise it with --max-memory-mb)"},
      {"--max-size", {grid, "--size", "300x200", "--max-size", "256"}, 2,
       "the image size 300x200 is out of range: each side must be in [1, 256] (raise the limit with --max-size)"},
      {"--max-fragments", {grid, "--size", "32x24", "--max-fragments", "10"}, 3,
       "the frame needs more than 10 depth-tested fragments (--max-fragments"},
  };
  int scene_commands = 0;
  for (const std::string& sub : subcommands()) {
    const std::vector<HelpOption> options = help_options({sub});
    if (!has_flag(options, "--scene")) continue;
    ++scene_commands;
    for (const shadelab::cli::FlagGroup& group : shadelab::cli::flag_groups()) {
      if (group.name != "limits") continue;
      for (const std::string& flag : group.flags) EXPECT_TRUE(has_flag(options, flag)) << sub << " lacks " << flag;
    }
    for (const Case& c : cases) {
      std::vector<std::string> args = base_args(sub, options);
      args.insert(args.end(), c.args.begin(), c.args.end());
      const CliResult r = run_cli(args, 60.0);
      EXPECT_EQ(r.exit_code, c.code) << sub << " " << c.limit << ": " << r.describe();
      EXPECT_NE(error_line(r.output).find(c.message), std::string::npos) << sub << " " << c.limit << ": " << r.describe();
      EXPECT_FALSE(fs::exists(p("out.png"))) << sub << " " << c.limit << " wrote an output";
    }
  }
  EXPECT_GE(scene_commands, 3) << "render, compare and budget take --scene";
}

// The same over-limit scene is refused through a scene file as through flags:
// the limits apply to whatever the scene-request path loads.
TEST_F(CliFlags, LimitsHoldForTheModelASceneFileNames) {
  const std::string quad = p("quad.obj");
  std::ofstream(quad) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const std::string scene = p("scene.json");
  std::ofstream(scene) << "{\"model\": \"" << quad << "\"}\n";
  for (const std::string& sub : subcommands()) {
    const std::vector<HelpOption> options = help_options({sub});
    if (!has_flag(options, "--scene")) continue;
    std::vector<std::string> args = base_args(sub, options);
    for (const char* a : {"--scene", scene.c_str(), "--size", "16x16", "--max-corners", "3"}) args.push_back(a);
    const CliResult r = run_cli(args, 60.0);
    EXPECT_EQ(r.exit_code, 3) << sub << ": " << r.describe();
    EXPECT_NE(error_line(r.output).find("(raise it with --max-corners)"), std::string::npos) << sub << ": " << r.describe();
  }
}
