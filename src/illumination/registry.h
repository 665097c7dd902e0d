// The list of illumination models the renderer can use, by name.
#pragma once
#include <string_view>

#include "illumination/shade_kernel.h"

namespace shadelab {

struct IlluminationEntry {
  const char* name;
  const char* summary;
  ShadeFn shade;  // shade_batch<Model>
};

const IlluminationEntry* find_illumination(std::string_view name);  // nullptr if unknown

}  // namespace shadelab
