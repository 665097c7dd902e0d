#include "pipeline/shading_mode.h"

#include "pipeline/resolve.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"

namespace shadelab {
namespace {

constexpr int kFlatT = static_cast<int>(kFlatTexturedVaryings), kGouraudT = static_cast<int>(kGouraudTexturedVaryings),
              kPhongT = static_cast<int>(kPhongTexturedVaryings);
constexpr int kFlat = static_cast<int>(kFlatVaryings), kGouraud = static_cast<int>(kGouraudVaryings),
              kPhong = static_cast<int>(kPhongVaryings), kGouraud2 = static_cast<int>(kGouraudTwoSidedVaryings);

//                                                  stride     pos  nrm  col  back spec  uv   world normals interpolates
const ShadingMode kMask{Shading::mask, false, false, {0, -1, -1, -1, -1, -1, -1}, false, false, false,
                        nullptr, nullptr, resolve_mask};
const ShadingMode kFlatMode{Shading::flat, false, false, {kFlat, 0, -1, -1, -1, -1, -1}, true, false, false,
                            vertex_positions, face_light, resolve_flat};
const ShadingMode kGouraudMode{Shading::gouraud, false, false, {kGouraud, -1, -1, 0, -1, -1, -1}, true, true, true,
                               vertex_light, nullptr, resolve_gouraud};
const ShadingMode kGouraudTwoSided{Shading::gouraud, true, false, {kGouraud2, -1, -1, 0, kGouraud, -1, -1}, true, true,
                                   true, vertex_light_two_sided, nullptr, resolve_gouraud_two_sided};
const ShadingMode kPhongMode{Shading::phong, false, false, {kPhong, 0, 3, -1, -1, -1, -1}, true, true, true,
                             vertex_positions_normals, nullptr, resolve_phong};

const ShadingMode kFlatTextured{Shading::flat, false, true, {kFlatT, 0, -1, -1, -1, -1, 3}, true, false, true,
                                vertex_positions_uv, face_light_textured, resolve_flat_textured};
const ShadingMode kGouraudTextured{Shading::gouraud, false, true, {kGouraudT, -1, -1, 0, -1, 3, 6}, true, true, true,
                                   vertex_light_textured, nullptr, resolve_gouraud_textured};
const ShadingMode kGouraudTexturedTwoSided{Shading::gouraud, true, true, {2 * kGouraudT, -1, -1, 0, kGouraudT, 3, 6},
                                           true, true, true, vertex_light_textured_two_sided, nullptr,
                                           resolve_gouraud_textured};
const ShadingMode kPhongTextured{Shading::phong, false, true, {kPhongT, 0, 3, -1, -1, -1, 6}, true, true, true,
                                 vertex_positions_normals_uv, nullptr, resolve_phong_textured};

}  // namespace

const ShadingMode& shading_mode(Shading shading, bool two_sided, bool textured) {
  if (textured) switch (shading) {
      case Shading::mask: return kMask;
      case Shading::flat: return kFlatTextured;
      case Shading::gouraud: return two_sided ? kGouraudTexturedTwoSided : kGouraudTextured;
      case Shading::phong: return kPhongTextured;
    }
  switch (shading) {
    case Shading::mask: return kMask;
    case Shading::flat: return kFlatMode;
    case Shading::gouraud: return two_sided ? kGouraudTwoSided : kGouraudMode;
    case Shading::phong: return kPhongMode;
  }
  return kMask;
}

}  // namespace shadelab
