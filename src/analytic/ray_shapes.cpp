#include "analytic/ray_shapes.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace shadelab {
namespace {

double poly(const double* c, int degree, double t) {  // c[0] + c[1] t + ...
  double v = c[degree];
  for (int i = degree - 1; i >= 0; --i) v = v * t + c[i];
  return v;
}

// Real roots of a t^2 + b t + c (numerically stable form).
int quadratic(double a, double b, double c, double r[2]) {
  if (a == 0.0) {
    if (b == 0.0) return 0;
    r[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  r[0] = q / a;
  r[1] = q != 0.0 ? c / q : r[0];
  if (r[0] > r[1]) std::swap(r[0], r[1]);
  return 2;
}

// Real roots of the cubic c[0] + c[1] t + c[2] t^2 + c[3] t^3.
int cubic(const double c[4], double r[3]) {
  if (c[3] == 0.0) return quadratic(c[2], c[1], c[0], r);
  const double a = c[2] / c[3], b = c[1] / c[3], d = c[0] / c[3];
  const double q = (a * a - 3 * b) / 9, rr = (2 * a * a * a - 9 * a * b + 27 * d) / 54;
  const double q3 = q * q * q;
  if (rr * rr < q3) {  // three real roots: trigonometric form
    const double theta = std::acos(std::clamp(rr / std::sqrt(q3), -1.0, 1.0));
    const double s = -2 * std::sqrt(q);
    r[0] = s * std::cos(theta / 3) - a / 3;
    r[1] = s * std::cos((theta + 2 * M_PI) / 3) - a / 3;
    r[2] = s * std::cos((theta - 2 * M_PI) / 3) - a / 3;
    std::sort(r, r + 3);
    return 3;
  }
  const double A = -std::copysign(std::cbrt(std::fabs(rr) + std::sqrt(rr * rr - q3)), rr);
  const double B = A != 0.0 ? q / A : 0.0;
  r[0] = A + B - a / 3;
  return 1;
}

double bisect(const double* c, double lo, double hi) {
  double flo = poly(c, 4, lo);
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double fm = poly(c, 4, mid);
    if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

int quartic_roots_in(const double c[5], double lo, double hi, double roots[4]) {
  const double d[4] = {c[1], 2 * c[2], 3 * c[3], 4 * c[4]};
  double crit[3];
  const int nc = cubic(d, crit);
  double edges[5];
  int ne = 0;
  edges[ne++] = lo;
  for (int i = 0; i < nc; ++i)
    if (crit[i] > lo && crit[i] < hi) edges[ne++] = crit[i];
  edges[ne++] = hi;  // already ascending: cubic() returns sorted roots
  int n = 0;
  for (int i = 0; i + 1 < ne; ++i) {
    const double a = edges[i], b = edges[i + 1];
    const double fa = poly(c, 4, a), fb = poly(c, 4, b);
    if (fa == 0.0) {
      if (n == 0 || roots[n - 1] != a) roots[n++] = a;
    } else if ((fa < 0) != (fb < 0) && fb != 0.0) {
      roots[n++] = bisect(c, a, b);
    }
    if (i + 2 == ne && fb == 0.0) roots[n++] = b;
  }
  return n;
}

bool intersect(const AnalyticShape& s, const glm::dvec3& o_world, const glm::dvec3& dir, double t_min, double t_max,
               RayHit& hit) {
  const glm::dvec3 o = o_world - glm::dvec3(s.center);
  switch (s.kind) {
    case AnalyticShape::Kind::sphere: {
      const double R = s.radius;
      double r[2];
      const int n = quadratic(glm::dot(dir, dir), 2 * glm::dot(o, dir), glm::dot(o, o) - R * R, r);
      for (int i = 0; i < n; ++i)
        if (r[i] > t_min && r[i] < t_max) {
          hit.t = r[i];
          hit.n = (o + r[i] * dir) / R;
          return true;
        }
      return false;
    }
    case AnalyticShape::Kind::plane: {  // square in the XZ plane, side `size`, normal +Y
      if (dir.y == 0.0) return false;
      const double t = -o.y / dir.y;
      if (!(t > t_min && t < t_max)) return false;
      const glm::dvec3 p = o + t * dir;
      const double h = 0.5 * s.size;
      if (std::fabs(p.x) > h || std::fabs(p.z) > h) return false;
      hit.t = t;
      hit.n = glm::dvec3(0, 1, 0);
      return true;
    }
    case AnalyticShape::Kind::torus: {  // around +Y: (|p|^2 + R^2 - r^2)^2 = 4 R^2 (x^2 + z^2)
      const double R = s.radius, r = s.minor_radius;
      // Solve in the ray's own scale so the quartic is well conditioned.
      const double dd = glm::dot(dir, dir), od = glm::dot(o, dir), oo = glm::dot(o, o);
      const double k = oo + R * R - r * r;
      double c[5];
      c[4] = dd * dd;
      c[3] = 4 * dd * od;
      c[2] = 2 * dd * k + 4 * od * od - 4 * R * R * (dir.x * dir.x + dir.z * dir.z);
      c[1] = 4 * od * k - 8 * R * R * (o.x * dir.x + o.z * dir.z);
      c[0] = k * k - 4 * R * R * (o.x * o.x + o.z * o.z);
      // Only where the ray is within the torus's bounding sphere.
      double b[2];
      const double bound = R + r;
      if (quadratic(dd, 2 * od, oo - bound * bound, b) < 2) return false;
      const double lo = std::max(t_min, b[0]), hi = std::min(t_max, b[1]);
      if (!(lo < hi)) return false;
      double roots[4];
      const int n = quartic_roots_in(c, lo, hi, roots);
      for (int i = 0; i < n; ++i)
        if (roots[i] > t_min && roots[i] < t_max) {
          const glm::dvec3 p = o + roots[i] * dir;
          const double ring = std::sqrt(p.x * p.x + p.z * p.z);
          // Normal: from the nearest point of the core circle to p.
          const glm::dvec3 core = ring > 0 ? glm::dvec3(p.x * R / ring, 0, p.z * R / ring) : glm::dvec3(R, 0, 0);
          hit.t = roots[i];
          hit.n = glm::normalize(p - core);
          return true;
        }
      return false;
    }
  }
  return false;
}

}  // namespace shadelab
