// Removes named members from the top-level object of a JSON text, keeping
// every other byte and every line break where it was: the scene parser then
// reads the rest with its own line numbers, duplicate-key check and "did you
// mean" for unknown keys, while the server reads the removed members itself.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace shadelab::serve {

struct StrippedJson {
  std::string text;                 // the input with the members blanked out
  std::vector<std::string> found;   // the removed members' keys, in order (repeats kept)
};

// Nothing if the text is not one JSON object the scanner can follow (the
// scene parser then reports the syntax error on the original text). Keys
// written with escapes are compared raw.
std::optional<StrippedJson> strip_members(const std::string& text, const std::vector<std::string>& keys);

}  // namespace shadelab::serve
