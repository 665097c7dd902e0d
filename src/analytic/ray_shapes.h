// Ray intersections in double precision, with exact surface normals.
#pragma once
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "shadelab/analytic.h"
#include "shadelab/camera.h"

namespace shadelab {

struct RayHit {
  double t;        // ray parameter of the nearest hit with t > t_min
  glm::dvec3 n;    // unit outward normal at the hit
};

// The camera's rays through pixel centers (x + 0.5, y + 0.5) of a w x h
// image, row 0 at the top, in world space from the eye. A direction's view
// z is -1, so its ray parameter t equals -z_view and the near/far planes
// bound t directly. render_analytic casts these; so do the studies for
// exact per-pixel quantities the renderer does not output.
struct CameraRays {
  CameraRays(const Camera& cam, int w, int h)
      : origin(cam.eye),
        inv_view(glm::inverse(glm::lookAt(glm::dvec3(cam.eye), glm::dvec3(cam.target), glm::dvec3(cam.up)))),
        aspect(static_cast<double>(w) / h),
        tan_half(std::tan(glm::radians(double(cam.fov_y_deg)) / 2)),
        width(w),
        height(h) {}
  glm::dvec3 direction(int x, int y) const {
    const double sx = ((x + 0.5) / width * 2 - 1) * tan_half * aspect;
    const double sy = (1 - (y + 0.5) / height * 2) * tan_half;
    return glm::dvec3(inv_view * glm::dvec4(sx, sy, -1, 0));
  }
  glm::dvec3 origin;
  glm::dmat4 inv_view;
  double aspect, tan_half;
  int width, height;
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
