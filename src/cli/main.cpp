// shadelab: command-line front end. Each subcommand lives in its own file and
// only parses flags, loads inputs, calls the library and writes outputs.
#include <algorithm>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "shadelab/error.h"

namespace {

// CLI11 names unknown arguments but does not guess what was meant: for each
// unknown --flag, suggest the closest flag of the subcommand in use.
void suggest_flags(CLI::App& app, int argc, char** argv) {
  CLI::App* sub = &app;
  for (CLI::App* s : app.get_subcommands())
    if (s->parsed()) sub = s;
  std::vector<std::string> names;
  for (const CLI::Option* o : sub->get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) continue;
    arg = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), arg) != names.end()) continue;
    const std::string hint = shadelab::cli::closest(arg, names);
    if (!hint.empty()) std::cerr << "shadelab: unknown flag " << arg << "; did you mean " << hint << "?\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (const int code = shadelab::cli::load_plugin_flags(argc, argv); code != 0) return code;
  CLI::App app{"shadelab: a CPU rasterizer for comparing flat, Gouraud and Phong shading"};
  app.footer(shadelab::cli::kExitCodesHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", "shadelab 0.1.0");
  int exit_code = 0;
  shadelab::cli::add_render_command(app, exit_code);
  shadelab::cli::add_gen_command(app, exit_code);
  shadelab::cli::add_diff_command(app, exit_code);
  shadelab::cli::add_convergence_command(app, exit_code);
  shadelab::cli::add_bench_command(app, exit_code);
  shadelab::cli::add_compare_command(app, exit_code);
  shadelab::cli::add_study_command(app, exit_code);
  shadelab::cli::add_budget_command(app, exit_code);
  shadelab::cli::add_models_command(app, exit_code);
  std::vector<std::string> plugins;  // loaded above, before the subcommands were built
  app.add_option("--plugin", plugins,
                 "load illumination models from a shared object (repeatable; before the subcommand)");
  shadelab::cli::add_serve_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    app.exit(e);
    suggest_flags(app, argc, argv);
    return shadelab::kExitUsage;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    // "shadelab rendr ...": CLI11 only says a subcommand is required.
    std::vector<std::string> names;
    for (const CLI::App* s : app.get_subcommands({})) names.push_back(s->get_name());
    if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const std::string hint = shadelab::cli::closest(argv[1], names);
      std::cerr << "shadelab: unknown command '" << argv[1] << "'"
                << (hint.empty() ? "" : "; did you mean '" + hint + "'?") << "\n";
    }
    return shadelab::kExitUsage;
  }
  return exit_code;
}
