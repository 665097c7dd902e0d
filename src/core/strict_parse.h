// Strict, locale-independent number parsing for command-line values.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

// One finite float in C syntax (std::from_chars, so the locale never
// matters), with nothing before or after it. Throws UsageError naming `what`.
float parse_float_strict(std::string_view text, const std::string& what);

// "a,b,c,...": every item through parse_float_strict.
std::vector<float> parse_float_list(std::string_view text, const std::string& what);

}  // namespace shadelab
