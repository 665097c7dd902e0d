// Lights prepared for shading: every light type reduced to one flat record
// (PreparedLight, in shadelab/shade_kernel.h), area lights expanded into their
// grid of point samples, dark lights dropped.
#pragma once
#include <vector>

#include "shadelab/light.h"
#include "shadelab/shade_kernel.h"

namespace shadelab {

// Appends the prepared form of `lights` to `out` (cleared first).
void prepare_lights(const std::vector<Light>& lights, std::vector<PreparedLight>& out);

}  // namespace shadelab
