// The pluggable illumination model, as seen from outside the renderer.
//
// A model only says how much of light j a surface point reflects: the
// renderer sums, for every light j,
//     I += I_j * ( k_d * Model::diffuse(n, l) + k_s * Model::specular(n, l, e, m) )
// on top of the ambient term k_a * I_a, and clamps to [0,1].
// See src/illumination/blinn_phong.h for a complete model in one short file
// and docs/illumination.md for how to add one.
#pragma once
#include <string>
#include <vector>

namespace shadelab {

// A parameter a model declares beyond k_a, k_d, k_s and m (e.g. a roughness).
struct IlluminationParamInfo {
  std::string name;     // as given to --param NAME=VALUE and in a material's "params"
  std::string summary;  // one line
  float default_value = 0.0f;
  float min_value = 0.0f, max_value = 0.0f;  // the valid range
  bool min_open = false, max_open = false;   // true: the bound itself is excluded, e.g. (0, 1]
};

struct IlluminationInfo {
  std::string name;     // as given to --lighting
  std::string summary;  // one line for --help
  std::vector<IlluminationParamInfo> params;  // empty for the lecture's models
};

std::vector<IlluminationInfo> illumination_models();
bool has_illumination_model(const std::string& name);

}  // namespace shadelab
