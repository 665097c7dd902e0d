// `shadelab study NAME --out DIR`: runs one stability study (or all of them)
// and writes DIR/NAME.json, DIR/NAME.csv and its figures; `--list` names them.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "shadelab/error.h"
#include "shadelab/lab/studies.h"

namespace shadelab::cli {
namespace {

struct Args {
  std::string name, out = ".";
  bool list = false;
  ThreadsFlag threads;
};

void print_list() {
  for (const StudyInfo& s : study_list()) std::printf("%-17s %s\n", s.name.c_str(), s.summary.c_str());
}

// The names to run: one study, or every one for "all". Unknown names are a
// usage error with the closest name as a hint.
std::vector<std::string> selected(const std::string& name) {
  std::vector<std::string> names;
  for (const StudyInfo& s : study_list()) names.push_back(s.name);
  if (name == "all") return names;
  for (const std::string& n : names)
    if (n == name) return {name};
  const std::string hint = closest(name, names);
  throw UsageError("unknown study '" + name + "'" + (hint.empty() ? "" : "; did you mean " + hint + "?") +
                   " (shadelab study --list)");
}

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw OutputError(dir + ": cannot create the output directory");
}

int run(const Args& a) {
  if (a.list) {
    print_list();
    return kExitOk;
  }
  const int threads = a.threads.parse();
  if (a.name.empty()) throw UsageError("name a study (shadelab study --list) or pass --list");
  const std::vector<std::string> names = selected(a.name);
  make_dir(a.out);
  for (const std::string& name : names) {
    const StudyResult r = run_study(name, threads);
    write_study(r, a.out);
    std::printf("%s: %s\n", r.name.c_str(), r.summary.c_str());
    for (const auto& [key, value] : r.metrics) std::printf("  %-52s %.6g\n", key.c_str(), value);
    std::printf("  wrote %s/%s.json, %s.csv", a.out.c_str(), r.name.c_str(), r.name.c_str());
    for (const StudyFigure& f : r.figures) std::printf(", %s", f.file.c_str());
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace

void add_study_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      add_command(app, "study", "Stability studies: where each shading method fails, measured (docs/stability.md)",
                  "Studies: highlight-motion, triangulation, mach-bands, normal-length, grazing, perspective, or all.\n");
  cmd->add_option("name", a->name, "the study to run (see --list), or 'all'");
  cmd->add_flag("--list", a->list, "list the studies and exit");
  add_output_dir_flag(*cmd, a->out, "output directory (created if missing)")->capture_default_str();
  add_threads_flag(*cmd, a->threads);
  on_run(*cmd, exit_code, [a] { return run(*a); });
}

}  // namespace shadelab::cli
