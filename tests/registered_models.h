// The models every registry-driven test checks: all registered ones, after
// loading the example's Minnaert plugin (built by tests/CMakeLists.txt from
// examples/custom-model/minnaert.cpp), so an out-of-tree model is checked too.
#pragma once
#include <cctype>
#include <string>
#include <vector>

#include "shadelab/illumination.h"

namespace shadelab::testing {

inline std::vector<std::string> models_under_test() {
  static const bool loaded = [] {
    if (!has_illumination_model("minnaert")) load_illumination_plugin(SHADELAB_TEST_PLUGIN);
    return true;
  }();
  (void)loaded;
  std::vector<std::string> names;
  for (const IlluminationInfo& m : illumination_models()) names.push_back(m.name);
  return names;
}

// A GoogleTest name for a model: "cook-torrance" -> "cook_torrance".
inline std::string model_test_name(const std::string& model) {
  std::string s = model;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace shadelab::testing
