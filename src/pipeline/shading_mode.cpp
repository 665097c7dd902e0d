#include "pipeline/shading_mode.h"

#include "pipeline/resolve.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"

namespace shadelab {
namespace {

constexpr int kFlat = static_cast<int>(kFlatVaryings), kGouraud = static_cast<int>(kGouraudVaryings),
              kPhong = static_cast<int>(kPhongVaryings), kGouraud2 = static_cast<int>(kGouraudTwoSidedVaryings);

//                                     stride     pos  nrm  col  back
const ShadingMode kMask{Shading::mask, false, {0, -1, -1, -1, -1}, false, false, false,
                        nullptr, nullptr, resolve_mask};
const ShadingMode kFlatMode{Shading::flat, false, {kFlat, 0, -1, -1, -1}, true, false, false,
                            vertex_positions, face_light, resolve_flat};
const ShadingMode kGouraudMode{Shading::gouraud, false, {kGouraud, -1, -1, 0, -1}, true, true, true,
                               vertex_light, nullptr, resolve_gouraud};
const ShadingMode kGouraudTwoSided{Shading::gouraud, true, {kGouraud2, -1, -1, 0, kGouraud}, true, true, true,
                                   vertex_light_two_sided, nullptr, resolve_gouraud_two_sided};
const ShadingMode kPhongMode{Shading::phong, false, {kPhong, 0, 3, -1, -1}, true, true, true,
                             vertex_positions_normals, nullptr, resolve_phong};

}  // namespace

const ShadingMode& shading_mode(Shading shading, bool two_sided) {
  switch (shading) {
    case Shading::mask: return kMask;
    case Shading::flat: return kFlatMode;
    case Shading::gouraud: return two_sided ? kGouraudTwoSided : kGouraudMode;
    case Shading::phong: return kPhongMode;
  }
  return kMask;
}

}  // namespace shadelab
