// The committed models/ files are exactly what `shadelab gen` makes today.
// Each file's first line names the command that made it; it is parsed into
// arguments (only `gen KIND --flag value ...` with plain words is accepted)
// and run without a shell.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <unistd.h>

#include "corpus/run_cli.h"
#include "scratch.h"

namespace fs = std::filesystem;

using shadelab::testing::read_file;
using shadelab::testing::run_cli;

namespace {

// "# shadelab gen sphere --segments 16 ..." -> {"gen", "sphere", "--segments", "16", ...},
// or {} if the line is anything else.
std::vector<std::string> gen_args(const std::string& first_line) {
  const std::string prefix = "# shadelab gen ";
  if (first_line.rfind(prefix, 0) != 0) return {};
  std::istringstream words(first_line.substr(prefix.size() - 4));
  std::vector<std::string> args;
  for (std::string w; words >> w;) args.push_back(w);
  const std::regex kind("[a-z]+"), flag("--[a-z][a-z-]*"), value("[A-Za-z0-9.,+-]+");
  if (args.size() < 2 || args[0] != "gen" || !std::regex_match(args[1], kind)) return {};
  for (std::size_t i = 2; i < args.size(); i += 2)
    if (i + 1 >= args.size() || !std::regex_match(args[i], flag) || !std::regex_match(args[i + 1], value)) return {};
  return args;
}

}  // namespace

TEST(Models, FirstLineParserAcceptsOnlyPlainGenCommands) {
  EXPECT_EQ(gen_args("# shadelab gen sphere --segments 16 --radius 1").size(), 6u);
  EXPECT_TRUE(gen_args("# shadelab gen sphere --segments 16; rm -rf /").empty());
  EXPECT_TRUE(gen_args("# shadelab gen sphere --segments $(id)").empty());
  EXPECT_TRUE(gen_args("# shadelab render x").empty());
  EXPECT_TRUE(gen_args("# shadelab gen sphere --segments").empty());
}

TEST(Models, CommittedFilesMatchTheGenerator) {
  const fs::path models = fs::path(SHADELAB_SOURCE_DIR) / "models";
  const fs::path tmp = fs::temp_directory_path() / ("shadelab_models_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".obj") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);  // "# shadelab gen KIND FLAGS..."
    std::vector<std::string> args = gen_args(first);
    ASSERT_FALSE(args.empty()) << entry.path() << ": the first line is not a plain '# shadelab gen KIND --flag value ...': " << first;
    const fs::path out = tmp / entry.path().filename();
    args.push_back("-o");
    args.push_back(out.string());
    const auto r = run_cli(args, 60.0);
    ASSERT_EQ(r.exit_code, 0) << first << ": " << r.describe();
    EXPECT_EQ(read_file(out), read_file(entry.path())) << entry.path() << " differs from: " << first;
    ++checked;
  }
  // What gen writes beside an OBJ (a textured model's MTL and PNG) is
  // committed too, byte for byte, and nothing else is: every other file of
  // models/ is an OBJ or its README.
  std::set<std::string> companions;
  for (const auto& entry : fs::directory_iterator(tmp)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".obj") continue;
    companions.insert(name);
    ASSERT_TRUE(fs::exists(models / name)) << "gen wrote " << name << " beside a model, but models/ does not have it";
    EXPECT_EQ(read_file(entry.path()), read_file(models / name)) << (models / name) << " differs from what gen writes";
  }
  for (const auto& entry : fs::directory_iterator(models)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".obj" || name == "README.md") continue;
    EXPECT_TRUE(companions.count(name)) << (models / name) << " is not written by any model's gen command";
  }
  fs::remove_all(tmp);
  EXPECT_GE(checked, 5);
}
