#include "shadelab/mesh.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace shadelab {

namespace {

// Cross products are taken in double: with float coordinates up to ~3e38 the
// edge vectors reach ~7e38 and their cross product ~5e77, which overflows float
// but is far inside double's range (~1e308). Summing millions of them stays
// finite too.
glm::dvec3 face_cross(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::dvec3 e1 = glm::dvec3(b) - glm::dvec3(a);
  const glm::dvec3 e2 = glm::dvec3(c) - glm::dvec3(a);
  return {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector in float, or false if v is zero, non-finite, or so small or large
// that the result would not be a finite unit vector.
bool normalize_to(const glm::dvec3& v, glm::vec3& out) {
  if (!finite(v)) return false;
  // Scale by the largest component first so the squared length cannot
  // overflow or underflow.
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0.0)) return false;
  const glm::dvec3 s = v / m;
  const double len = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  const glm::dvec3 u = s / len;
  out = glm::vec3(u);
  return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
}

}  // namespace

void compute_smooth_normals(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<glm::dvec3> sum(n, glm::dvec3(0.0));
  // Unit normal of the first face that uses each vertex, for the fallback
  // below; `first` says whether it is set (1), set but unusable (2) or unset (0).
  std::vector<glm::vec3> first_unit(n, glm::vec3(0.0f, 0.0f, 1.0f));
  std::vector<unsigned char> first(n, 0);

  for (const glm::uvec3& tri : mesh.triangles) {
    if (tri.x >= n || tri.y >= n || tri.z >= n) continue;  // not ours to judge; never crash
    const glm::dvec3 c = face_cross(mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]);
    // A NaN/Inf face (only possible if the mesh holds non-finite positions)
    // would poison every neighbour, so it adds nothing.
    const bool ok = finite(c);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = tri[k];
      if (first[v] == 0) first[v] = normalize_to(c, first_unit[v]) ? 1 : 2;
      if (ok) sum[v] += c;
    }
  }

  mesh.normals.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    glm::vec3 u;
    if (normalize_to(sum[v], u)) {
      mesh.normals[v] = u;
    } else if (first[v] == 1) {
      mesh.normals[v] = first_unit[v];
    } else {
      mesh.normals[v] = glm::vec3(0.0f, 0.0f, 1.0f);
    }
  }
}

Bounds mesh_bounds(const Mesh& mesh) {
  Bounds b;
  for (const glm::vec3& p : mesh.positions) {
    // A non-finite position would make every later use of the box NaN.
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (b.empty) {
      b.min = b.max = p;
      b.empty = false;
    } else {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
  }
  const glm::vec3 center = 0.5f * (b.min + b.max);
  for (const glm::vec3& p : mesh.positions)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) b.radius = std::max(b.radius, glm::length(p - center));
  return b;
}

}  // namespace shadelab
