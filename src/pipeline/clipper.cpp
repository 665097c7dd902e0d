#include "pipeline/clipper.h"

#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

namespace shadelab {
namespace {

// Signed distance-like value of clip-space point c to a plane: >= 0 inside.
enum Plane { kPlaneNear, kPlaneFar, kPlaneLeft, kPlaneRight, kPlaneBottom, kPlaneTop };

// Evaluated in double: for triangles many orders of magnitude larger than
// the guard band, float cancellation would place the intersection outside
// the band (or lose it).
double plane_value(const glm::dvec4& c, Plane plane, const Viewport& vp) {
  const double gx = vp.guard_x, gy = vp.guard_y;
  switch (plane) {
    case kPlaneNear: return c.z + c.w;      // z >= -w
    case kPlaneFar: return c.w - c.z;       // z <= w
    case kPlaneLeft: return c.x + gx * c.w;   // x >= -g w
    case kPlaneRight: return gx * c.w - c.x;  // x <= g w
    case kPlaneBottom: return c.y + gy * c.w;
    case kPlaneTop: return gy * c.w - c.y;
  }
  return 0.0;
}

// The guard planes x = +-g w and y = +-g w are lines in the projective
// (x, y, w) plane, so the intersection with edge a-b is the cross product of
// the two lines: no cancellation, even for edges 1e30 long, where the
// parametric a + t (b - a) cannot resolve a point near the guard band. The
// point's weights on the edge, X = alpha a + beta b, come from cross
// products too, and give z, w and the barycentrics. Everything depends on
// the edge alone (and its inside-to-outside order), so the two triangles
// sharing the edge get the bit-identical vertex.
bool guard_intersection(const glm::vec4& pa, const glm::vec4& pb, const glm::vec3& ba, const glm::vec3& bb, Plane plane,
                        const Viewport& vp, glm::vec4& out_pos, glm::vec3& out_bary) {
  const glm::dvec3 a(pa.x, pa.y, pa.w), b(pb.x, pb.y, pb.w);
  glm::dvec3 guard(0.0);
  const double gx = vp.guard_x, gy = vp.guard_y;
  switch (plane) {
    case kPlaneLeft: guard = {1.0, 0.0, gx}; break;     // x + g w = 0
    case kPlaneRight: guard = {-1.0, 0.0, gx}; break;   // g w - x = 0
    case kPlaneBottom: guard = {0.0, 1.0, gy}; break;
    case kPlaneTop: guard = {0.0, -1.0, gy}; break;
    default: return false;
  }
  const glm::dvec3 edge = glm::cross(a, b);
  const glm::dvec3 x = glm::cross(edge, guard);
  const double ll = glm::dot(edge, edge);
  const double alpha = glm::dot(glm::cross(x, b), edge) / ll;
  const double beta = glm::dot(glm::cross(a, x), edge) / ll;
  const double sum = alpha + beta;
  if (!(std::isfinite(sum) && sum != 0.0 && x.z != 0.0 && std::isfinite(x.x) && std::isfinite(x.y))) return false;
  const double wa = alpha / sum, wb = beta / sum;
  const double w = wa * pa.w + wb * pb.w;
  const double z = wa * pa.z + wb * pb.z;
  out_pos = glm::vec4(glm::dvec4(x.x / x.z * w, x.y / x.z * w, z, w));
  out_bary = glm::vec3(wa * glm::dvec3(ba) + wb * glm::dvec3(bb));
  return true;
}

void clip_against(const ClipPolygon& in, Plane plane, const Viewport& vp, ClipPolygon& out) {
  out.count = 0;
  if (in.count == 0) return;
  for (int i = 0; i < in.count; ++i) {
    const int j = (i + 1) % in.count;
    const double di = plane_value(glm::dvec4(in.pos[i]), plane, vp);
    const double dj = plane_value(glm::dvec4(in.pos[j]), plane, vp);
    if (di >= 0.0f) {
      out.pos[out.count] = in.pos[i];
      out.bary[out.count] = in.bary[i];
      ++out.count;
    }
    if ((di >= 0.0f) != (dj >= 0.0f)) {
      // Always interpolate from the inside vertex toward the outside one, so
      // the two triangles sharing this edge compute the bit-identical point
      // (they walk the edge in opposite directions): watertight after clipping.
      const bool i_inside = di >= 0.0f;
      const glm::vec4& pa = i_inside ? in.pos[i] : in.pos[j];
      const glm::vec4& pb = i_inside ? in.pos[j] : in.pos[i];
      const glm::vec3& ba = i_inside ? in.bary[i] : in.bary[j];
      const glm::vec3& bb = i_inside ? in.bary[j] : in.bary[i];
      const double da = i_inside ? di : dj;
      const double db = i_inside ? dj : di;
      if (plane == kPlaneNear || plane == kPlaneFar || !guard_intersection(pa, pb, ba, bb, plane, vp, out.pos[out.count], out.bary[out.count])) {
        const double t = da / (da - db);
        out.pos[out.count] = glm::vec4(glm::dvec4(pa) + t * (glm::dvec4(pb) - glm::dvec4(pa)));
        out.bary[out.count] = glm::vec3(glm::dvec3(ba) + t * (glm::dvec3(bb) - glm::dvec3(ba)));
      }
      ++out.count;
    }
  }
  if (out.count < 3) out.count = 0;
}

}  // namespace

void clip_triangle(const glm::vec4 v[3], std::uint8_t planes, const Viewport& vp, ClipPolygon& out) {
  ClipPolygon a, b;
  a.count = 3;
  for (int k = 0; k < 3; ++k) {
    a.pos[k] = v[k];
    a.bary[k] = glm::vec3(0.0f);
    a.bary[k][k] = 1.0f;
  }
  ClipPolygon* cur = &a;
  ClipPolygon* next = &b;
  auto apply = [&](Plane p) {
    clip_against(*cur, p, vp, *next);
    std::swap(cur, next);
  };
  if (planes & kNear) apply(kPlaneNear);
  if (planes & kFar) apply(kPlaneFar);
  if (planes & kGuard) {
    apply(kPlaneLeft);
    apply(kPlaneRight);
    apply(kPlaneBottom);
    apply(kPlaneTop);
  }
  out = *cur;
}

}  // namespace shadelab
