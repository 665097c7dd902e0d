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

struct IlluminationInfo {
  std::string name;     // as given to --lighting
  std::string summary;  // one line for --help
};

std::vector<IlluminationInfo> illumination_models();
bool has_illumination_model(const std::string& name);

}  // namespace shadelab
