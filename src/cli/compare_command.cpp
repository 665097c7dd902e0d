// placeholder: being written
#include <CLI/CLI.hpp>
#include "cli/cli_common.h"
namespace shadelab::cli {
void add_compare_command(CLI::App& app, int& exit_code) { (void)app; (void)exit_code; }
}  // namespace shadelab::cli
