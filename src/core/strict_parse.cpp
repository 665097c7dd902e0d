#include "core/strict_parse.h"

#include <charconv>
#include <cmath>

#include "shadelab/error.h"

namespace shadelab {

float parse_float_strict(std::string_view text, const std::string& what) {
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // from_chars takes '-' only
  float v = 0.0f;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size() || !std::isfinite(v))
    throw UsageError(what + ": '" + std::string(text) + "' is not a finite number");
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
