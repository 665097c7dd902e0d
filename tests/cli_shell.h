// Runs the real `shadelab` binary through the shell, for tests whose
// arguments are easiest to write as one line: `shadelab <args> 2>&1`, output
// captured, exit status returned. (tests/corpus/run_cli.h is the stricter
// runner: argv without a shell, a timeout, the child's peak memory.)
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace shadelab::testing {

struct ShellRun {
  int code;         // exit status, or -1 if killed by a signal
  std::string out;  // stdout + stderr
};

inline ShellRun run_shell(const std::string& args) {
  const std::string cmd = std::string(SHADELAB_CLI) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::string out;
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace shadelab::testing
