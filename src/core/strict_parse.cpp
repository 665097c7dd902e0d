#include "core/strict_parse.h"

#include <charconv>
#include <cmath>

#include "shadelab/error.h"

namespace shadelab {

namespace {

// what + ": " + detail, built by appending (GCC 12 warns falsely, -Wrestrict,
// about chains of std::string operator+ here).
[[noreturn]] void fail(const std::string& what, std::string_view quoted, const char* problem) {
  std::string msg = what;
  msg += ": ";
  msg.append(quoted);
  msg += problem;
  throw UsageError(msg);
}

}  // namespace

float parse_float_strict(std::string_view text, const std::string& what) {
  std::string_view s = text;
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) fail(what, "expected a number, got '" + std::string(text) + "'", "");
  std::string_view digits = s;
  // from_chars takes a '-' but no '+'; allow "+1", not "+-1".
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
  float v = 0.0f;
  const char* end = digits.data() + digits.size();
  const auto r = std::from_chars(digits.data(), end, v);
  std::string quoted = "'";
  quoted.append(s);
  quoted += "'";
  if (r.ec == std::errc::result_out_of_range && r.ptr == end) fail(what, quoted, " is not a finite number (out of the float range)");
  if (r.ec != std::errc() || r.ptr != end) fail(what, quoted, " is not a number");
  if (!std::isfinite(v)) fail(what, quoted, " is not a finite number");
  return v;
}

std::vector<float> parse_float_list(std::string_view text, const std::string& what) {
  std::vector<float> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(parse_float_strict(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start), what));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace shadelab
