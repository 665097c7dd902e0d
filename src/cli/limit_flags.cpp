#include "cli/limit_flags.h"

#include <charconv>
#include <cmath>

#include <CLI/CLI.hpp>

#include "core/strict_parse.h"
#include "shadelab/error.h"
#include "shadelab/render.h"

namespace shadelab::cli {
namespace {

// --max-file-mb / --max-memory-mb: at most 2^40 MiB, so bytes fit in 64 bits.
constexpr double kMaxMiB = 1099511627776.0;

std::uint64_t mib_flag(const std::string& text, const char* flag) {
  const double v = parse_float_strict(text, flag);
  if (!(v > 0.0 && v <= kMaxMiB)) throw UsageError(std::string(flag) + ": must be > 0 and at most 2^40 MiB, got " + text);
  return static_cast<std::uint64_t>(std::ceil(v * 1048576.0));
}

}  // namespace

std::uint64_t count_flag(const std::string& text, const char* flag, std::uint64_t lo, std::uint64_t hi) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ptr != end || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    throw UsageError(std::string(flag) + ": '" + text + "' is not a whole number");
  if (r.ec == std::errc::result_out_of_range || v < lo || v > hi)
    throw UsageError(std::string(flag) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     text);
  return v;
}

void add_limit_flags(CLI::App& cmd, LimitFlags& f, LimitSet set, const Limits& d) {
  cmd.add_option("--max-size", f.max_size,
                 "limit: image side in pixels (default " + std::to_string(d.max_image_side) + "; at most 32768)");
  if (set >= LimitSet::meshes)
    cmd.add_option("--max-triangles", f.max_triangles, "limit: triangles after triangulation (default " + std::to_string(d.max_triangles) + ")");
  if (set >= LimitSet::models)
    cmd.add_option("--max-file-mb", f.max_file_mb, "limit: input file size in MiB (default " + std::to_string(d.max_file_bytes >> 20) + ")");
  cmd.add_option("--max-memory-mb", f.max_memory_mb,
                 "limit: estimated memory in MiB (default " + std::to_string(d.max_memory_bytes >> 20) + ")");
  if (set >= LimitSet::models) {
    cmd.add_option("--max-line", f.max_line, "limit: OBJ/MTL line length in bytes (default " + std::to_string(d.max_line_bytes) + ")");
    cmd.add_option("--max-corners", f.max_corners, "limit: corners of one face (default " + std::to_string(d.max_polygon_corners) + ")");
  }
  if (set >= LimitSet::renders)
    cmd.add_option("--max-fragments", f.max_fragments,
                   "limit: covered pixels depth-tested in one frame (default " + std::to_string(kDefaultMaxFragments) + ")");
}

void apply_limit_flags(const LimitFlags& t, Limits& l) {
  if (!t.max_size.empty()) l.max_image_side = static_cast<int>(count_flag(t.max_size, "--max-size", 1, 32768));
  if (!t.max_triangles.empty()) l.max_triangles = count_flag(t.max_triangles, "--max-triangles", 1, 0xffffffffu / 3);
  if (!t.max_line.empty()) l.max_line_bytes = count_flag(t.max_line, "--max-line", 1, 1ull << 40);
  if (!t.max_corners.empty()) l.max_polygon_corners = count_flag(t.max_corners, "--max-corners", 3, 1ull << 32);
  if (!t.max_file_mb.empty()) l.max_file_bytes = mib_flag(t.max_file_mb, "--max-file-mb");
  if (!t.max_memory_mb.empty()) l.max_memory_bytes = mib_flag(t.max_memory_mb, "--max-memory-mb");
}

std::uint64_t fragment_limit(const LimitFlags& t) {
  return t.max_fragments.empty() ? kDefaultMaxFragments : count_flag(t.max_fragments, "--max-fragments", 1, ~0ull);
}

}  // namespace shadelab::cli
