// Runs the real `shadelab` binary the way a script would, without a shell:
// argv as given, stdin from /dev/null, stdout and stderr captured together,
// a hard timeout (SIGKILL), and the child's own exit status, run time and
// peak memory (wait4). Used by test_corpus.cpp and test_limits.cpp.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace shadelab::testing {

struct CliResult {
  int exit_code = -1;     // 0..255 when the process exited
  int signal = 0;         // the signal that ended it, if any
  bool timed_out = false;  // killed by us after the timeout
  double seconds = 0.0;
  long max_rss_kb = 0;
  std::string output;  // stdout + stderr

  std::string describe() const {
    std::ostringstream s;
    s << "exit " << exit_code;
    if (signal) s << ", signal " << signal;
    if (timed_out) s << " (TIMED OUT)";
    s << ", " << seconds << " s, " << max_rss_kb << " KB; output:\n" << output;
    return s.str();
  }
};

// `kill_after` < timeout sends SIGKILL at that time on purpose (for the
// killed-mid-write test); the result then has signal == SIGKILL.
inline CliResult run_cli(const std::vector<std::string>& args, double timeout_s = 10.0, double kill_after_s = -1.0,
                         const std::vector<std::string>& env = {}) {
  CliResult r;
  char out_tmpl[] = "/tmp/shadelab-cli-out-XXXXXX";
  const int out_fd = ::mkstemp(out_tmpl);
  if (out_fd < 0) {
    r.output = "mkstemp failed";
    return r;
  }
  ::unlink(out_tmpl);
  std::vector<std::string> argv_s;
  argv_s.push_back(SHADELAB_CLI);
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment is built before fork(): the child only calls
  // async-signal-safe functions.
  std::vector<std::string> env_s = env;
  for (char** e = environ; *e; ++e) env_s.emplace_back(*e);  // earlier entries win in getenv
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::dup2(out_fd, 1);
    ::dup2(out_fd, 2);
    ::execve(argv[0], argv.data(), envp.data());
    std::_Exit(127);
  }
  const double limit = kill_after_s >= 0.0 ? kill_after_s : timeout_s;
  int status = 0;
  rusage ru{};
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > limit) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &ru);
      r.timed_out = kill_after_s < 0.0;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(t < 0.2 ? 1 : 5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = ru.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);

  ::lseek(out_fd, 0, SEEK_SET);
  char buf[4096];
  for (ssize_t n; (n = ::read(out_fd, buf, sizeof buf)) > 0;) r.output.append(buf, static_cast<std::size_t>(n));
  ::close(out_fd);
  return r;
}

}  // namespace shadelab::testing
