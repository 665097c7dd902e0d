// The resource-limit flags (--max-size, --max-memory-mb, ...) and the strict
// number parsing behind them, shared by every subcommand that reads untrusted
// input (render, diff), so each flag means the same and fails the same way.
#pragma once
#include <cstdint>
#include <string>

#include "shadelab/limits.h"

namespace CLI {
class App;
}

namespace shadelab::cli {

// A whole number in [lo, hi]; "-1", "1e6", "0x10" and "12abc" are UsageErrors
// naming `flag`.
std::uint64_t count_flag(const std::string& text, const char* flag, std::uint64_t lo, std::uint64_t hi);

// Limit flags arrive as text and are parsed by apply_limit_flags() (CLI11
// would wrap "-1" into an unsigned limit, i.e. switch it off silently).
struct LimitFlags {
  std::string max_size, max_triangles, max_file_mb, max_memory_mb, max_line, max_corners;
};

// Which flags a subcommand offers: images only (--max-size, --max-memory-mb)
// or everything a model adds (file size, triangles, line length, corners).
enum class LimitSet { images, models };

// Registers the flags of `set` on `cmd`, with the defaults of Limits in the help.
void add_limit_flags(CLI::App& cmd, LimitFlags& flags, LimitSet set);

// Sets the limits the given flags name. Throws UsageError naming the flag.
void apply_limit_flags(const LimitFlags& flags, Limits& limits);

}  // namespace shadelab::cli
