// Errors and the exit codes the CLI maps them to (stable; listed in --help).
#pragma once
#include <stdexcept>
#include <string>

namespace shadelab {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  // a render or comparison failed (e.g. `diff` over its threshold)
  kExitUsage = 2,    // bad command line or out-of-range setting
  kExitInput = 3,    // an input file is missing, unreadable, malformed or over a limit
  kExitOutput = 4,   // an output file could not be written
};

// A problem with an input file: carries the path and, where it applies, the
// 1-based line, so messages read "path:line: what is wrong".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, long line, const std::string& what)
      : std::runtime_error(format(path, line, what)), path_(path), line_(line) {}
  const std::string& path() const { return path_; }
  long line() const { return line_; }

 private:
  static std::string format(const std::string& path, long line, const std::string& what) {
    return line > 0 ? path + ":" + std::to_string(line) + ": " + what : path + ": " + what;
  }
  std::string path_;
  long line_;
};

// A bad command line, scene setting or value out of range.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A render stopped because it would do more work than a limit allows (e.g.
// RenderSettings::max_fragments); the message names the number and the flag
// that raises the limit. The CLI maps it to kExitInput, like the input limits.
class LimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output file could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shadelab
