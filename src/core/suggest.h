// "Did you mean ...?" for unknown flags, keys and names.
#pragma once
#include <string>
#include <vector>

namespace shadelab {

// The candidate closest to `word` by edit distance, or "" when none is close
// enough to be a plausible typo.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace shadelab
