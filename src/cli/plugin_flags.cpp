// The global --plugin PATH flags, read before CLI11 builds the subcommands:
// `--lighting` and `shadelab models` must already see the plugins' models.
#include <cstring>
#include <string>

#include "cli/cli_common.h"
#include "shadelab/error.h"
#include "shadelab/illumination_model.h"

namespace shadelab::cli {

int load_plugin_flags(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    if (arg[0] != '-') break;  // the subcommand: --plugin after it is that command's unknown flag
    std::string path;
    if (std::strcmp(arg, "--plugin") == 0) {
      if (i + 1 >= argc) return guarded([]() -> int { throw UsageError("--plugin needs a PATH to a shared object"); });
      path = argv[++i];
    } else if (std::strncmp(arg, "--plugin=", 9) == 0) {
      path = arg + 9;
    } else {
      continue;
    }
    if (const int code = guarded([&] {
          load_illumination_plugin(path.c_str());
          return 0;
        });
        code != 0)
      return code;
  }
  return 0;
}

}  // namespace shadelab::cli
