// Ray intersections in double precision, with exact surface normals.
#pragma once
#include <glm/vec3.hpp>

#include "shadelab/analytic.h"

namespace shadelab {

struct RayHit {
  double t;        // ray parameter of the nearest hit with t > t_min
  glm::dvec3 n;    // unit outward normal at the hit
};

// Nearest hit of origin + t dir (dir need not be unit) with t in (t_min, t_max).
bool intersect(const AnalyticShape& shape, const glm::dvec3& origin, const glm::dvec3& dir, double t_min, double t_max,
               RayHit& hit);

// Real roots of c4 t^4 + c3 t^3 + c2 t^2 + c1 t + c0 in [lo, hi], ascending.
// The derivative's roots (a cubic, solved in closed form) split [lo, hi]
// into intervals where the quartic is monotonic; each sign change is then
// refined by bisection to full double precision. Returns the count.
int quartic_roots_in(const double c[5], double lo, double hi, double roots[4]);

}  // namespace shadelab
