// Stage 2 (only for triangles that need it): Sutherland–Hodgman clipping in
// homogeneous clip space, before the perspective divide, so that points
// behind the eye never reach it (Blinn & Newell, "Clipping using homogeneous
// coordinates", SIGGRAPH 1978).
//
// Each output vertex carries its barycentric coordinates with respect to the
// ORIGINAL triangle. Attributes are linear in clip space, so the later stages
// interpolate the original vertices' attributes with these weights instead of
// creating new vertices.
#pragma once
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/viewport.h"

namespace shadelab {

// Up to 3 + one vertex per clip plane (near, far, 4 guard-band planes).
inline constexpr int kMaxClipVertices = 9;

struct ClipPolygon {
  int count = 0;
  glm::vec4 pos[kMaxClipVertices];
  glm::vec3 bary[kMaxClipVertices];  // weights of the original triangle's vertices
};

// Clips triangle v[0..2] against the planes named by `planes` (kNear, kFar,
// kGuard bits). The result is a convex polygon with 0 or 3..9 vertices, in
// the input's winding order.
void clip_triangle(const glm::vec4 v[3], std::uint8_t planes, const Viewport& vp, ClipPolygon& out);

}  // namespace shadelab
