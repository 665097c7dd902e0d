// Procedural meshes: counts, exact normals, outward counter-clockwise winding,
// closedness, parameter checks, and the OBJ writer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <glm/geometric.hpp>

#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/obj_loader.h"
#include "shadelab/obj_writer.h"

using namespace shadelab;

namespace {

void expect_well_formed(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  EXPECT_TRUE(m.vertex_material.empty());
  EXPECT_TRUE(m.materials.empty());
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], m.positions.size());
  for (std::size_t i = 0; i < m.normals.size(); ++i)
    ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-6f) << "normal " << i;
}

// Counter-clockwise seen from outside: the right-handed face normal agrees
// with the outward vertex normal at every corner.
void expect_outward_ccw(const Mesh& m) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::uvec3 tri = m.triangles[t];
    const glm::vec3 a = m.positions[tri.x], b = m.positions[tri.y], c = m.positions[tri.z];
    const glm::vec3 face = glm::cross(b - a, c - a);
    ASSERT_GT(glm::length(face), 0.0f) << "degenerate triangle " << t;
    const glm::vec3 f = glm::normalize(face);
    for (int k = 0; k < 3; ++k)
      ASSERT_GT(glm::dot(f, m.normals[tri[k]]), 0.0f) << "triangle " << t << " corner " << k << " winds inward";
  }
}

// Closed and consistently oriented: every directed edge appears exactly once
// and its reverse exactly once. Vertices are identified by their exact
// position, so the cube's per-face copies of a corner count as one.
void expect_closed(const Mesh& m) {
  std::map<std::tuple<float, float, float>, std::uint32_t> weld;
  std::vector<std::uint32_t> id(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    id[i] = weld.emplace(std::make_tuple(p.x, p.y, p.z), static_cast<std::uint32_t>(weld.size())).first->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{id[t[k]], id[t[(k + 1) % 3]]}];
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " used twice in one direction";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " is on a boundary";
  }
}

}  // namespace

TEST(Generators, UvSphereCountsNormalsWinding) {
  const glm::vec3 c(1.0f, -2.0f, 0.5f);
  for (auto [s, r] : {std::pair{3, 2}, std::pair{4, 3}, std::pair{17, 9}, std::pair{64, 32}}) {
    SCOPED_TRACE(std::to_string(s) + "x" + std::to_string(r));
    const Mesh m = make_uv_sphere(c, 2.5f, s, r);
    EXPECT_EQ(m.triangle_count(), static_cast<std::size_t>(2 * s * (r - 1)));
    EXPECT_EQ(m.vertex_count(), static_cast<std::size_t>(s * (r - 1) + 2));
    expect_well_formed(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
      const glm::vec3 d = m.positions[i] - c;
      EXPECT_NEAR(glm::length(d), 2.5f, 1e-5f);
      EXPECT_LT(glm::distance(m.normals[i], d / 2.5f), 1e-5f) << "vertex " << i;
    }
    expect_outward_ccw(m);
    expect_closed(m);
  }
}

TEST(Generators, UvSpherePolesAreSingleVertices) {
  const Mesh m = make_uv_sphere(glm::vec3(0.0f), 1.0f, 8, 4);
  int north = 0, south = 0;
  for (const glm::vec3& p : m.positions) {
    north += p == glm::vec3(0, 1, 0);
    south += p == glm::vec3(0, -1, 0);
  }
  EXPECT_EQ(north, 1);
  EXPECT_EQ(south, 1);
}

TEST(Generators, IcosphereCountsNormalsWinding) {
  const glm::vec3 c(0.0f, 3.0f, -1.0f);
  for (int level = 0; level <= 4; ++level) {
    SCOPED_TRACE("level " + std::to_string(level));
    const Mesh m = make_icosphere(c, 0.75f, level);
    const std::size_t p = std::size_t{1} << (2 * level);  // 4^level
    EXPECT_EQ(m.triangle_count(), 20 * p);
    EXPECT_EQ(m.vertex_count(), 10 * p + 2);  // shared vertices: Euler V = E - F + 2
    expect_well_formed(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
      const glm::vec3 d = m.positions[i] - c;
      EXPECT_NEAR(glm::length(d), 0.75f, 1e-6f);
      EXPECT_LT(glm::distance(m.normals[i], d / 0.75f), 1e-5f) << "vertex " << i;
    }
    expect_outward_ccw(m);
    expect_closed(m);
  }
}

TEST(Generators, TorusCountsNormalsWinding) {
  const glm::vec3 c(-1.0f, 0.5f, 2.0f);
  const float R = 2.0f, r = 0.5f;
  const Mesh m = make_torus(c, R, r, 24, 12);
  EXPECT_EQ(m.triangle_count(), 2u * 24 * 12);
  EXPECT_EQ(m.vertex_count(), 24u * 12);
  expect_well_formed(m);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 d = m.positions[i] - c;
    // The tube's center circle lies in the XZ plane (the torus is around +Y).
    const glm::vec3 tube = R * glm::normalize(glm::vec3(d.x, 0.0f, d.z));
    EXPECT_NEAR(glm::distance(d, tube), r, 1e-5f);
    EXPECT_LT(glm::distance(m.normals[i], (d - tube) / r), 1e-5f) << "vertex " << i;
  }
  expect_outward_ccw(m);
  expect_closed(m);
}

TEST(Generators, CubeFlatFacesAndWinding) {
  const glm::vec3 c(0.5f, 0.25f, -3.0f);
  for (int n : {1, 2, 5}) {
    SCOPED_TRACE("subdiv " + std::to_string(n));
    const Mesh m = make_cube(c, 3.0f, n);
    EXPECT_EQ(m.triangle_count(), static_cast<std::size_t>(12 * n * n));
    EXPECT_EQ(m.vertex_count(), static_cast<std::size_t>(6 * (n + 1) * (n + 1)));
    expect_well_formed(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
      const glm::vec3 nn = m.normals[i], d = m.positions[i] - c;
      // Axis-aligned unit normal, and the vertex lies on that face's plane.
      EXPECT_FLOAT_EQ(std::abs(nn.x) + std::abs(nn.y) + std::abs(nn.z), 1.0f);
      EXPECT_NEAR(glm::dot(d, nn), 1.5f, 1e-6f);
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(d[k]), 1.5f + 1e-6f);
    }
    // Flat faces: a triangle's three normals are equal.
    for (const glm::uvec3& t : m.triangles) {
      EXPECT_EQ(m.normals[t.x], m.normals[t.y]);
      EXPECT_EQ(m.normals[t.x], m.normals[t.z]);
    }
    expect_outward_ccw(m);
    expect_closed(m);
  }
}

TEST(Generators, PlaneFacesUpAndDiagonalsDiffer) {
  const glm::vec3 c(1.0f, 2.0f, 3.0f);
  for (Diagonal diag : {Diagonal::forward, Diagonal::backward}) {
    const Mesh m = make_plane(c, 4.0f, 3, diag);
    EXPECT_EQ(m.triangle_count(), 18u);
    EXPECT_EQ(m.vertex_count(), 16u);
    expect_well_formed(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
      EXPECT_EQ(m.normals[i], glm::vec3(0, 1, 0));
      EXPECT_EQ(m.positions[i].y, 2.0f);
      EXPECT_LE(std::abs(m.positions[i].x - c.x), 2.0f);
      EXPECT_LE(std::abs(m.positions[i].z - c.z), 2.0f);
    }
    expect_outward_ccw(m);
  }
  // With one quad: forward joins (x0,z0)-(x1,z1), backward (x1,z0)-(x0,z1).
  auto has_edge = [](const Mesh& m, glm::vec3 p, glm::vec3 q) {
    for (const glm::uvec3& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3 a = m.positions[t[k]], b = m.positions[t[(k + 1) % 3]];
        if ((a == p && b == q) || (a == q && b == p)) return true;
      }
    return false;
  };
  const Mesh f = make_plane(glm::vec3(0.0f), 2.0f, 1, Diagonal::forward);
  const Mesh b = make_plane(glm::vec3(0.0f), 2.0f, 1, Diagonal::backward);
  const glm::vec3 x0z0(-1, 0, -1), x1z1(1, 0, 1), x1z0(1, 0, -1), x0z1(-1, 0, 1);
  EXPECT_TRUE(has_edge(f, x0z0, x1z1));
  EXPECT_FALSE(has_edge(f, x1z0, x0z1));
  EXPECT_TRUE(has_edge(b, x1z0, x0z1));
  EXPECT_FALSE(has_edge(b, x0z0, x1z1));
  // The default is forward.
  EXPECT_EQ(make_plane(glm::vec3(0.0f), 2.0f, 1).triangles, f.triangles);
}

TEST(Generators, RejectBadParameters) {
  const glm::vec3 o(0.0f);
  const float nan = std::nanf(""), inf = INFINITY;
  auto message = [](auto f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([&] { make_uv_sphere(o, 1, 2, 2); }).find("segments must be at least 3"), std::string::npos);
  EXPECT_NE(message([&] { make_uv_sphere(o, 1, 3, 1); }).find("rings must be at least 2"), std::string::npos);
  EXPECT_NE(message([&] { make_uv_sphere(o, 0, 8, 4); }).find("radius"), std::string::npos);
  EXPECT_THROW(make_uv_sphere(o, -1, 8, 4), UsageError);
  EXPECT_THROW(make_uv_sphere(o, nan, 8, 4), UsageError);
  EXPECT_THROW(make_uv_sphere(o, inf, 8, 4), UsageError);
  EXPECT_THROW(make_uv_sphere(glm::vec3(nan, 0, 0), 1, 8, 4), UsageError);
  EXPECT_THROW(make_uv_sphere(glm::vec3(3e38f, 0, 0), 1e38f, 8, 4), UsageError);  // leaves the float range
  // Over the triangle cap, refused before anything is allocated.
  EXPECT_NE(message([&] { make_uv_sphere(o, 1, 1 << 30, 1 << 30); }).find("limit"), std::string::npos);
  EXPECT_THROW(make_icosphere(o, 1, -1), UsageError);
  EXPECT_THROW(make_icosphere(o, 1, 11), UsageError);
  EXPECT_THROW(make_icosphere(o, 1, 1000), UsageError);
  EXPECT_THROW(make_icosphere(o, 0, 2), UsageError);
  EXPECT_NE(message([&] { make_torus(o, 1, 1, 8, 8); }).find("smaller than the major"), std::string::npos);
  EXPECT_THROW(make_torus(o, 1, 0, 8, 8), UsageError);
  EXPECT_THROW(make_torus(o, 1, 0.5f, 2, 8), UsageError);
  EXPECT_THROW(make_torus(o, 1, 0.5f, 8, 2), UsageError);
  EXPECT_THROW(make_cube(o, 0, 1), UsageError);
  EXPECT_THROW(make_cube(o, 1, 0), UsageError);
  EXPECT_THROW(make_cube(o, 1, 100000), UsageError);
  EXPECT_THROW(make_plane(o, -2, 1), UsageError);
  EXPECT_THROW(make_plane(o, 2, 0), UsageError);
}

namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("shadelab_gen_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

// Just enough OBJ to read back what write_obj writes (v, vn, f a//a or f a).
Mesh read_simple_obj(const std::string& path, std::vector<std::string>& comments) {
  Mesh m;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    s.imbue(std::locale::classic());
    std::string tag;
    s >> tag;
    if (tag == "#") {
      comments.push_back(line.substr(2));
    } else if (tag == "v" || tag == "vn") {
      std::string x, y, z;
      s >> x >> y >> z;
      const glm::vec3 v(std::stof(x), std::stof(y), std::stof(z));
      (tag == "v" ? m.positions : m.normals).push_back(v);
    } else if (tag == "f") {
      glm::uvec3 t;
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        s >> corner;
        const auto slash = corner.find("//");
        const unsigned long v = std::stoul(corner.substr(0, slash));
        if (slash != std::string::npos) {
          EXPECT_EQ(std::stoul(corner.substr(slash + 2)), v);
        }
        t[k] = static_cast<std::uint32_t>(v - 1);
      }
      std::string extra;
      EXPECT_FALSE(s >> extra) << "more than 3 corners: " << line;
      m.triangles.push_back(t);
    }
  }
  return m;
}

}  // namespace

TEST(Generators, WriteObjRoundTripsExactly) {
  TempDir dir;
  const std::string path = (dir.path / "torus.obj").string();
  const Mesh m = make_torus(glm::vec3(0.1f, -0.2f, 1e-3f), 1.2345678f, 0.3f, 7, 5);
  write_obj(path, m, "line one\nline two");
  std::vector<std::string> comments;
  const Mesh back = read_simple_obj(path, comments);
  ASSERT_GE(comments.size(), 2u);
  EXPECT_EQ(comments[0], "line one");
  EXPECT_EQ(comments[1], "line two");
  EXPECT_EQ(back.positions, m.positions);  // bitwise: the shortest round-trip form
  EXPECT_EQ(back.normals, m.normals);
  EXPECT_EQ(back.triangles, m.triangles);
  // No temporary file is left next to it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()), 1);
}

TEST(Generators, WriteObjWithoutNormals) {
  TempDir dir;
  const std::string path = (dir.path / "cube.obj").string();
  const Mesh m = make_cube(glm::vec3(0.0f), 2.0f, 1);
  write_obj(path, m, "", false);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("vn "), std::string::npos);
  EXPECT_EQ(text.find("//"), std::string::npos);
  std::vector<std::string> comments;
  const Mesh back = read_simple_obj(path, comments);
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(back.triangles, m.triangles);
}

TEST(Generators, WriteObjIsLocaleIndependent) {
  // A locale whose decimal point is a comma must not leak into the file.
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };
  const std::locale saved = std::locale::global(std::locale(std::locale::classic(), new Comma));
  TempDir dir;
  const std::string path = (dir.path / "plane.obj").string();
  Mesh m = make_plane(glm::vec3(0.5f), 1.5f, 1);
  write_obj(path, m, "");
  std::locale::global(saved);
  std::vector<std::string> comments;
  EXPECT_EQ(read_simple_obj(path, comments).positions, m.positions);
}

TEST(Generators, WriteObjRejectsBrokenMeshes) {
  TempDir dir;
  const std::string path = (dir.path / "bad.obj").string();
  Mesh m = make_plane(glm::vec3(0.0f), 1.0f, 1);
  m.triangles.push_back(glm::uvec3(0, 1, 99));
  EXPECT_THROW(write_obj(path, m, ""), OutputError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(write_obj((dir.path / "no_such_dir" / "x.obj").string(), make_plane(glm::vec3(0.0f), 1.0f, 1), ""),
               OutputError);
}

TEST(Generators, WriteObjLoadsBackThroughTheLoader) {
  TempDir dir;
  const std::string path = (dir.path / "sphere.obj").string();
  const Mesh m = make_uv_sphere(glm::vec3(0.5f, 0.0f, -1.0f), 1.5f, 12, 7);
  write_obj(path, m, "generated by a test");
  const ObjLoadResult r = load_obj(path);
  EXPECT_TRUE(r.normals_from_file);
  EXPECT_EQ(r.faces_skipped, 0u);
  ASSERT_EQ(r.mesh.triangle_count(), m.triangle_count());
  // The loader may renumber vertices; compare what each corner refers to.
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(r.mesh.positions[r.mesh.triangles[t][k]], m.positions[m.triangles[t][k]]) << "triangle " << t;
      ASSERT_EQ(r.mesh.normals[r.mesh.triangles[t][k]], m.normals[m.triangles[t][k]]) << "triangle " << t;
    }
}
