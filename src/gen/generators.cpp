// Procedural meshes. Every surface point is computed from its analytic
// parametrization in double precision and rounded once, so normals are the
// exact unit normals of the shape (rounded to float), and every triangle is
// wound counter-clockwise seen from outside (OpenGL's default front face).
#include "shadelab/generators.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace shadelab {
namespace {

using glm::dvec3;
using std::numbers::pi;

void require(bool ok, const std::string& why) {
  if (!ok) throw UsageError(why);
}

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void check_size(const char* shape, const char* what, double v) {
  require(std::isfinite(v) && v > 0.0, std::string(shape) + ": " + what + " must be a finite number > 0, got " + num(v));
}

void check_count(const char* shape, const char* what, int v, int minimum) {
  require(v >= minimum, std::string(shape) + ": " + what + " must be at least " + std::to_string(minimum) +
                            ", got " + std::to_string(v));
}

// Counts are checked one by one first, so this product cannot overflow a double's exact range.
void check_triangles(const char* shape, double triangles) {
  require(triangles <= static_cast<double>(kMaxGeneratedTriangles),
          std::string(shape) + ": these parameters make " + num(triangles) + " triangles; the limit is " +
              std::to_string(kMaxGeneratedTriangles));
}

// Every coordinate of the mesh must stay a finite float: |center| + extent.
void check_extent(const char* shape, glm::vec3 center, double extent) {
  for (int k = 0; k < 3; ++k) {
    require(std::isfinite(center[k]), std::string(shape) + ": the center must be finite");
    require(std::abs(static_cast<double>(center[k])) + extent <= std::numeric_limits<float>::max(),
            std::string(shape) + ": the mesh would reach coordinates beyond the float range");
  }
}

class Builder {
 public:
  explicit Builder(glm::vec3 center) : center_(center) {}

  // A point on the surface at `offset` from the center, with unit normal n.
  std::uint32_t vertex(dvec3 offset, dvec3 n) {
    mesh_.positions.emplace_back(dvec3(center_) + offset);
    mesh_.normals.emplace_back(n);
    return static_cast<std::uint32_t>(mesh_.positions.size() - 1);
  }
  // The same with texture coordinates (u, v).
  std::uint32_t vertex(dvec3 offset, dvec3 n, double u, double v) {
    mesh_.uvs.emplace_back(u, v);
    return vertex(offset, n);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { mesh_.triangles.emplace_back(a, b, c); }
  // a, b, c, d counter-clockwise seen from outside; split along a-c.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  void reserve(std::size_t vertices, std::size_t triangles) {
    mesh_.positions.reserve(vertices);
    mesh_.normals.reserve(vertices);
    mesh_.triangles.reserve(triangles);
  }
  std::uint32_t size() const { return static_cast<std::uint32_t>(mesh_.positions.size()); }
  Mesh take() { return std::move(mesh_); }

 private:
  glm::vec3 center_;
  Mesh mesh_;
};

// Offset k of n+1 evenly spaced ones across [-size/2, size/2].
// Shared by every face of the cube, so vertices on a common edge are bitwise equal.
double lattice(float size, int k, int n) {
  return static_cast<double>(size) * (static_cast<double>(k) / n - 0.5);
}

}  // namespace

Mesh make_uv_sphere(glm::vec3 center, float radius, int segments, int rings) {
  check_size("sphere", "radius", radius);
  check_count("sphere", "segments", segments, 3);
  check_count("sphere", "rings", rings, 2);
  check_triangles("sphere", 2.0 * segments * (rings - 1.0));
  check_extent("sphere", center, radius);

  const int S = segments, R = rings;
  Builder b(center);
  b.reserve(static_cast<std::size_t>(S) * (R - 1) + 2, 2 * static_cast<std::size_t>(S) * (R - 1));

  // Ring k (0 = north pole, R = south pole) is at polar angle theta = pi k / R;
  // segment i at azimuth phi = 2 pi i / S. Unit direction:
  //   d = (sin theta cos phi, cos theta, sin theta sin phi).
  auto point = [&](int k, int i) {
    const double theta = pi * k / R, phi = 2.0 * pi * i / S;
    const dvec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    return b.vertex(d * static_cast<double>(radius), d);
  };
  const std::uint32_t north = b.vertex(dvec3(0, radius, 0), dvec3(0, 1, 0));
  for (int k = 1; k < R; ++k)
    for (int i = 0; i < S; ++i) point(k, i);
  const std::uint32_t south = b.vertex(dvec3(0, -static_cast<double>(radius), 0), dvec3(0, -1, 0));

  auto at = [&](int k, int i) {  // k in [1, R-1]
    return static_cast<std::uint32_t>(1 + (k - 1) * S + i % S);
  };
  // d/dphi x d/dtheta points outward, so going +phi then +theta is counter-clockwise.
  for (int k = 0; k < R; ++k) {
    for (int i = 0; i < S; ++i) {
      if (k == 0) {
        b.triangle(north, at(1, i + 1), at(1, i));
      } else if (k == R - 1) {
        b.triangle(at(k, i), at(k, i + 1), south);
      } else {
        b.quad(at(k, i), at(k, i + 1), at(k + 1, i + 1), at(k + 1, i));
      }
    }
  }
  return b.take();
}

Mesh make_icosphere(glm::vec3 center, float radius, int level) {
  check_size("icosphere", "radius", radius);
  check_count("icosphere", "level", level, 0);
  require(level <= 16, "icosphere: level " + std::to_string(level) + " is far too large");  // keeps 4^level exact
  check_triangles("icosphere", 20.0 * std::pow(4.0, level));
  check_extent("icosphere", center, radius);

  // The icosahedron's 12 vertices are the cyclic permutations of (0, +-1, +-g).
  const double g = std::numbers::phi;
  std::vector<dvec3> dirs;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-g, g}) {
      dirs.emplace_back(0.0, s1, s2);
      dirs.emplace_back(s1, s2, 0.0);
      dirs.emplace_back(s2, 0.0, s1);
    }
  // Its faces are the 20 triples of mutually adjacent vertices (edge length 2);
  // finding them beats a hand-typed table. Orient each one outward.
  std::vector<glm::uvec3> faces;
  auto adjacent = [&](std::size_t a, std::size_t b) { return std::abs(glm::distance(dirs[a], dirs[b]) - 2.0) < 1e-9; };
  for (std::uint32_t a = 0; a < 12; ++a)
    for (std::uint32_t b = a + 1; b < 12; ++b)
      for (std::uint32_t c = b + 1; c < 12; ++c) {
        if (!adjacent(a, b) || !adjacent(b, c) || !adjacent(a, c)) continue;
        const dvec3 n = glm::cross(dirs[b] - dirs[a], dirs[c] - dirs[a]);
        if (glm::dot(n, dirs[a] + dirs[b] + dirs[c]) > 0.0)
          faces.emplace_back(a, b, c);
        else
          faces.emplace_back(a, c, b);
      }
  for (dvec3& d : dirs) d = glm::normalize(d);

  // Split each triangle into four at its edge midpoints (projected onto the
  // sphere); a shared edge gets one midpoint, so the mesh stays closed.
  for (int l = 0; l < level; ++l) {
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
    midpoint.reserve(faces.size() * 2);
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(dirs.size()));
      if (inserted) dirs.push_back(glm::normalize(dirs[a] + dirs[b]));
      return it->second;
    };
    std::vector<glm::uvec3> next;
    next.reserve(faces.size() * 4);
    for (const glm::uvec3& f : faces) {
      const std::uint32_t ab = mid(f.x, f.y), bc = mid(f.y, f.z), ca = mid(f.z, f.x);
      next.emplace_back(f.x, ab, ca);
      next.emplace_back(ab, f.y, bc);
      next.emplace_back(ca, bc, f.z);
      next.emplace_back(ab, bc, ca);
    }
    faces = std::move(next);
  }

  Builder b(center);
  b.reserve(dirs.size(), faces.size());
  for (const dvec3& d : dirs) b.vertex(d * static_cast<double>(radius), d);
  for (const glm::uvec3& f : faces) b.triangle(f.x, f.y, f.z);
  return b.take();
}

Mesh make_torus(glm::vec3 center, float major_radius, float minor_radius, int major_segments, int minor_segments,
                bool uvs) {
  check_size("torus", "major radius", major_radius);
  check_size("torus", "minor radius", minor_radius);
  require(minor_radius < major_radius, "torus: the minor radius (" + num(minor_radius) +
                                           ") must be smaller than the major radius (" + num(major_radius) +
                                           "), or the surface intersects itself");
  check_count("torus", "major segments", major_segments, 3);
  check_count("torus", "minor segments", minor_segments, 3);
  check_triangles("torus", 2.0 * major_segments * minor_segments);
  check_extent("torus", center, static_cast<double>(major_radius) + minor_radius);

  const int M = major_segments, N = minor_segments;
  const double R = major_radius, r = minor_radius;
  // With uvs the seams (i = M, j = N) get their own vertices, at the same
  // points as i = 0, j = 0 but with u = 1, v = 1.
  const int MI = uvs ? M + 1 : M, NJ = uvs ? N + 1 : N;
  Builder b(center);
  b.reserve(static_cast<std::size_t>(MI) * NJ, 2 * static_cast<std::size_t>(M) * N);
  // Ring i at azimuth phi = 2 pi i / M around +Y; tube angle theta = 2 pi j / N.
  //   n = (cos theta cos phi, sin theta, cos theta sin phi),  p = R (cos phi, 0, sin phi) + r n.
  for (int i = 0; i < MI; ++i) {
    const double phi = 2.0 * pi * (i % M) / M;
    const dvec3 radial(std::cos(phi), 0.0, std::sin(phi));
    for (int j = 0; j < NJ; ++j) {
      const double theta = 2.0 * pi * (j % N) / N;
      const dvec3 n = std::cos(theta) * radial + dvec3(0.0, std::sin(theta), 0.0);
      if (uvs)
        b.vertex(R * radial + r * n, n, static_cast<double>(i) / M, static_cast<double>(j) / N);
      else
        b.vertex(R * radial + r * n, n);
    }
  }
  auto at = [&](int i, int j) {
    return uvs ? static_cast<std::uint32_t>(i * NJ + j) : static_cast<std::uint32_t>((i % M) * N + j % N);
  };
  // d/dtheta x d/dphi points outward: +theta then +phi is counter-clockwise.
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) b.quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
  return b.take();
}

Mesh make_cube(glm::vec3 center, float size, int subdiv) {
  check_size("cube", "size", size);
  check_count("cube", "subdiv", subdiv, 1);
  check_triangles("cube", 12.0 * subdiv * subdiv);
  check_extent("cube", center, size);

  struct Face {
    int axis, u, v;  // cross(e_u, e_v) = the outward normal
    double sign;
  };
  constexpr Face kFaces[] = {{0, 1, 2, +1.0}, {0, 2, 1, -1.0}, {1, 2, 0, +1.0},
                             {1, 0, 2, -1.0}, {2, 0, 1, +1.0}, {2, 1, 0, -1.0}};
  const int n = subdiv;
  Builder b(center);
  b.reserve(6 * static_cast<std::size_t>(n + 1) * (n + 1), 12 * static_cast<std::size_t>(n) * n);
  for (const Face& f : kFaces) {
    // Each face gets its own vertices, so its normal is flat.
    const std::uint32_t first = b.size();
    dvec3 normal(0.0);
    normal[f.axis] = f.sign;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        dvec3 p;
        p[f.axis] = lattice(size, f.sign > 0 ? n : 0, n);
        p[f.u] = lattice(size, i, n);
        p[f.v] = lattice(size, j, n);
        b.vertex(p, normal);
      }
    auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) b.quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  }
  return b.take();
}

Mesh make_plane(glm::vec3 center, float size, int subdiv, Diagonal diagonal, bool uvs) {
  check_size("plane", "size", size);
  check_count("plane", "subdiv", subdiv, 1);
  check_triangles("plane", 2.0 * subdiv * subdiv);
  check_extent("plane", center, size);

  const int n = subdiv;
  Builder b(center);
  b.reserve(static_cast<std::size_t>(n + 1) * (n + 1), 2 * static_cast<std::size_t>(n) * n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const dvec3 p(lattice(size, i, n), 0.0, lattice(size, j, n));
      if (uvs)
        b.vertex(p, dvec3(0, 1, 0), static_cast<double>(i) / n, 1.0 - static_cast<double>(j) / n);
      else
        b.vertex(p, dvec3(0, 1, 0));
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // Seen from +Y (x right, z down the screen) (x0,z0) -> (x0,z1) -> (x1,z1)
      // -> (x1,z0) is counter-clockwise; start the quad at an end of the diagonal.
      const std::uint32_t a = at(i, j), bb = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (diagonal == Diagonal::forward)
        b.quad(a, d, c, bb);  // split along a-c
      else
        b.quad(d, c, bb, a);  // split along d-b
    }
  return b.take();
}

namespace {

void append_number(std::string& out, float v) {
  char buf[32];
  // Shortest text that reads back to the same float, independent of the locale.
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_vec3(std::string& out, const char* tag, glm::vec3 v) {
  out += tag;
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, v[k]);
  }
  out += '\n';
}

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh, const std::string& header_comment, bool write_normals,
               const std::string& mtllib, const std::string& usemtl) {
  const std::size_t nv = mesh.positions.size();
  const bool write_uvs = !mesh.uvs.empty();
  if (write_uvs && mesh.uvs.size() != nv)
    throw OutputError("cannot write " + path + ": the mesh has " + std::to_string(mesh.uvs.size()) +
                      " texture coordinates for " + std::to_string(nv) + " positions");
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
      throw OutputError("cannot write " + path + ": texture coordinate " + std::to_string(i) + " is not finite");
  if (write_normals && mesh.normals.empty()) write_normals = false;
  if (write_normals && mesh.normals.size() != nv)
    throw OutputError("cannot write " + path + ": the mesh has " + std::to_string(mesh.normals.size()) +
                      " normals for " + std::to_string(nv) + " positions");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= nv)
        throw OutputError("cannot write " + path + ": triangle " + std::to_string(t) + " uses vertex " +
                          std::to_string(mesh.triangles[t][k]) + " of " + std::to_string(nv));
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.positions[i][k]) || (write_normals && !std::isfinite(mesh.normals[i][k])))
        throw OutputError("cannot write " + path + ": vertex " + std::to_string(i) + " is not finite");

  std::string out;
  out.reserve(64 + nv * (write_normals ? 80 : 40) + mesh.triangles.size() * 40);
  std::size_t begin = 0;
  while (begin < header_comment.size()) {
    std::size_t end = header_comment.find('\n', begin);
    if (end == std::string::npos) end = header_comment.size();
    out += "# ";
    out.append(header_comment, begin, end - begin);
    out += '\n';
    begin = end + 1;
  }
  out += "# " + std::to_string(nv) + " vertices, " + std::to_string(mesh.triangles.size()) + " triangles\n";
  if (!mtllib.empty()) out += "mtllib " + mtllib + "\n";
  for (const glm::vec3& p : mesh.positions) append_vec3(out, "v", p);
  if (write_uvs)
    for (const glm::vec2& uv : mesh.uvs) {
      out += "vt ";
      append_number(out, uv.x);
      out += ' ';
      append_number(out, uv.y);
      out += '\n';
    }
  if (write_normals)
    for (const glm::vec3& n : mesh.normals) append_vec3(out, "vn", n);
  if (!usemtl.empty()) out += "usemtl " + usemtl + "\n";
  for (const glm::uvec3& t : mesh.triangles) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(std::uint64_t{t[k]} + 1);  // OBJ indices start at 1
      out += ' ';
      out += i;
      if (write_uvs || write_normals) {
        out += '/';
        if (write_uvs) out += i;
      }
      if (write_normals) {
        out += '/';
        out += i;
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out.data(), out.size());
}

}  // namespace shadelab
