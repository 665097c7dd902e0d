// The registry of illumination models, as seen from outside the renderer.
//
// A model only says how much of light j a surface point reflects (see
// illumination_model.h, the contract for writing one); the renderer adds
// the ambient term k_a I_a, sums over the lights and clamps to [0,1]. The
// registry holds the built-in models (src/illumination/models/, one file
// each), models a program registers itself, and models from plugins.
// Register and load plugins before rendering: the registry is not locked.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "shadelab/illumination_model.h"
#include "shadelab/material.h"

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
  std::string origin;   // "built-in", "program" or the plugin's path
};

// A registered model: its description and its batch kernels.
struct IlluminationModel {
  IlluminationInfo info;
  ShadeFn shade = nullptr;             // clamped colors
  ShadeSplitFn shade_split = nullptr;  // diffuse and specular sums apart
  bool has_specular = true;
};

std::vector<IlluminationInfo> illumination_models();  // in registration order, built-ins first
bool has_illumination_model(const std::string& name);
const IlluminationModel* find_illumination_model(std::string_view name);  // nullptr if unknown

// "" if `value` is valid for `param`, else e.g. "sigma = 2 is out of range [0, 1.5708]".
std::string model_param_problem(const IlluminationParamInfo& param, float value);
// "[0, 1.5708]" or "(0, 1]".
std::string model_param_range(const IlluminationParamInfo& param);

// The values a model's kernel reads for a material: the declared defaults,
// then the material's params by name. Throws std::invalid_argument for a
// strict parameter the model does not declare or any value out of range
// (non-strict ones, e.g. from MTL, apply only where the model declares them).
ModelParams model_param_values(const IlluminationModel& model, const std::vector<MaterialParam>& given);

}  // namespace shadelab
