#include "cli/cli_common.h"

#include <exception>
#include <fstream>
#include <iterator>
#include <iostream>

#include <CLI/CLI.hpp>

#include "core/suggest.h"
#include "shadelab/error.h"
#include "shadelab/render.h"

namespace shadelab::cli {

const char* const kExitCodesHelp =
    "Exit codes: 0 success, 1 render/compare failure, 2 usage error, 3 input error, 4 output error.";

CLI::App* add_command(CLI::App& parent, const std::string& name, const std::string& summary, const std::string& footer) {
  CLI::App* cmd = parent.add_subcommand(name, summary);
  cmd->footer(footer + kExitCodesHelp);
  return cmd;
}

void on_run(CLI::App& cmd, int& exit_code, std::function<int()> body) {
  cmd.callback([body = std::move(body), &exit_code] { exit_code = guarded(body); });
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const LimitError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const OutputError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    std::cerr << "shadelab: error: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitFailure;
  }
}

void warn(const std::string& message) { std::cerr << "shadelab: warning: " << message << "\n"; }

std::string command_line(const std::string& fallback) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string cmd;
  for (std::size_t start = 0; start < raw.size();) {
    std::size_t end = raw.find('\0', start);
    if (end == std::string::npos) end = raw.size();
    const std::string arg = cmd.empty() ? "shadelab" : raw.substr(start, end - start);
    const bool plain = !arg.empty() && arg.find_first_of(" \t\"'\\$`*?;&|<>()") == std::string::npos;
    cmd += (cmd.empty() ? "" : " ") + (plain ? arg : "'" + arg + "'");
    start = end + 1;
  }
  return cmd.empty() ? fallback : cmd;
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  return closest_match(word, candidates);
}

}  // namespace shadelab::cli
