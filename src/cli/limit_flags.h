// The resource-limit flag group (--max-size, --max-memory-mb, ...) and the
// strict number parsing behind it, shared by every subcommand that reads
// untrusted input (render, compare, budget, diff, serve), so each flag means
// the same and fails the same way.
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
  std::string max_size, max_triangles, max_file_mb, max_memory_mb, max_line, max_corners, max_fragments;
};

// Which flags a subcommand offers, each set including the one before:
// images (--max-size, --max-memory-mb); meshes (+ --max-triangles, for
// tessellations); models (+ --max-file-mb, --max-line, --max-corners, for
// OBJ/MTL files); renders (+ --max-fragments, the renderer's work budget).
enum class LimitSet { images, meshes, models, renders };

// Registers the flags of `set` on `cmd`, with the values of `defaults` in the help.
void add_limit_flags(CLI::App& cmd, LimitFlags& flags, LimitSet set, const Limits& defaults = Limits{});

// Sets the limits the given flags name. Throws UsageError naming the flag.
void apply_limit_flags(const LimitFlags& flags, Limits& limits);
// --max-fragments, or kDefaultMaxFragments when not given.
std::uint64_t fragment_limit(const LimitFlags& flags);

}  // namespace shadelab::cli
