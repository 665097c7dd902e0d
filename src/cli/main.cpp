// shadelab: command-line front end. Each subcommand lives in its own file and
// only parses flags, loads inputs, calls the library and writes outputs.
#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "shadelab/error.h"

int main(int argc, char** argv) {
  CLI::App app{"shadelab: a CPU rasterizer for comparing flat, Gouraud and Phong shading"};
  app.footer(shadelab::cli::kExitCodesHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", "shadelab 0.1.0");
  int exit_code = 0;
  shadelab::cli::add_render_command(app, exit_code);
  shadelab::cli::add_gen_command(app, exit_code);
  shadelab::cli::add_diff_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return shadelab::kExitUsage;
  }
  return exit_code;
}
