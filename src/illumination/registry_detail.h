// Between the registry and the plugin loader: a plugin's registrations are
// staged while it loads and committed only once its version is checked.
#pragma once
#include <string>
#include <vector>

#include "shadelab/illumination.h"

namespace shadelab {

struct StagedModel {
  std::string abi;          // the shadelab version the plugin was built against
  IlluminationModel model;  // filled only when abi is this version
};

void begin_staging(std::vector<StagedModel>& out);  // registrations go to `out` ...
void end_staging();                                 // ... until this
void commit_staged(std::vector<StagedModel>& staged, const std::string& origin);

}  // namespace shadelab
