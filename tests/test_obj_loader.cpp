// OBJ/MTL loading (src/io/obj_loader.cpp) and smooth normals (src/core/mesh.cpp).
// Fixtures are written into a fresh temporary folder by each test.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

#include "shadelab/error.h"
#include "shadelab/image_io.h"
#include "shadelab/mesh.h"
#include "shadelab/obj_loader.h"
#include "shadelab/texture.h"
#include "shadelab/texture_file.h"

namespace {

namespace fs = std::filesystem;
using shadelab::InputError;
using shadelab::load_obj;
using shadelab::Mesh;
using shadelab::ObjLoadOptions;
using shadelab::ObjLoadResult;

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "shadelab-obj-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    root_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = root_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  fs::path root_;
};

class ObjLoaderFixture : public ::testing::Test {
 protected:
  TempDir dir;
};

// Expects load_obj to throw an InputError "path:line: ..." containing `part`.
void expect_input_error(const std::string& path, long line, const std::string& part,
                        const ObjLoadOptions& options = {}) {
  try {
    load_obj(path, options);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.line(), line) << what;
    const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_NE(what.find(part), std::string::npos) << "expected '" << part << "' in: " << what;
  }
}

bool has_warning(const ObjLoadResult& r, const std::string& part) {
  for (const auto& w : r.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

std::string all_warnings(const ObjLoadResult& r) {
  std::string s;
  for (const auto& w : r.warnings) s += "\n  " + w;
  return s;
}

// A string literal with embedded NUL bytes.
template <std::size_t N>
std::string bytes(const char (&s)[N]) {
  return std::string(s, N - 1);
}

glm::vec3 corner(const Mesh& m, std::size_t t, int k) { return m.positions[m.triangles[t][k]]; }

void expect_vec_near(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

// Every mesh invariant the renderer relies on.
void expect_valid_mesh(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.vertex_material.size(), m.positions.size());
  ASSERT_FALSE(m.materials.empty());
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    ASSERT_TRUE(std::isfinite(m.normals[v].x) && std::isfinite(m.normals[v].y) && std::isfinite(m.normals[v].z));
    ASSERT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-4f);
    ASSERT_LT(m.vertex_material[v], m.materials.size());
  }
}

const char* kTetra =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 0 1 0\n"
    "v 0 0 1\n"
    "f 1 3 2\n"
    "f 1 2 4\n"
    "f 1 4 3\n"
    "f 2 3 4\n";

// Unit cube, six outward-facing quads.
const char* kCube =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

// ---------------------------------------------------------------------------
// Geometry and triangulation

using ObjLoader = ObjLoaderFixture;

TEST_F(ObjLoader, TriangleQuadPentagonFanCounts) {
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.8 0\nv -0.5 1 0\n";
  EXPECT_EQ(load_obj(dir.write("tri.obj", verts + "f 1 2 3\n")).mesh.triangle_count(), 1u);
  EXPECT_EQ(load_obj(dir.write("quad.obj", verts + "f 1 2 3 4\n")).mesh.triangle_count(), 2u);
  const ObjLoadResult r = load_obj(dir.write("penta.obj", verts + "f 1 2 3 4 5\n"));
  ASSERT_EQ(r.mesh.triangle_count(), 3u);
  EXPECT_EQ(r.faces_skipped, 0u);
  // A fan from the first corner: (1,2,3), (1,3,4), (1,4,5).
  const glm::vec3 v[5] = {{0, 0, 0}, {1, 0, 0}, {1.5f, 1, 0}, {0.5f, 1.8f, 0}, {-0.5f, 1, 0}};
  for (int t = 0; t < 3; ++t) {
    expect_vec_near(corner(r.mesh, t, 0), v[0]);
    expect_vec_near(corner(r.mesh, t, 1), v[t + 1]);
    expect_vec_near(corner(r.mesh, t, 2), v[t + 2]);
  }
  expect_valid_mesh(r.mesh);
  const ObjLoadResult all = load_obj(dir.write("all.obj", verts + "f 1 2 3\nf 1 2 3 4\nf 1 2 3 4 5\n"));
  EXPECT_EQ(all.mesh.triangle_count(), 6u);
  EXPECT_EQ(all.mesh.vertex_count(), 5u);
}

// tinyobj stores corner counts in an unsigned char; 300 corners must not wrap to 44.
TEST_F(ObjLoader, FaceWithMoreThan255Corners) {
  std::ostringstream obj;
  obj << "# 300-gon\n";
  for (int i = 0; i < 300; ++i) {
    const double a = i * 2 * std::numbers::pi / 300;
    obj << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
  }
  obj << "f";
  for (int i = 1; i <= 300; ++i) obj << " " << i;
  obj << "\nf 1 2 3\n";
  const ObjLoadResult r = load_obj(dir.write("wide.obj", obj.str()));
  EXPECT_EQ(r.mesh.triangle_count(), 298u + 1u);
  EXPECT_EQ(r.mesh.vertex_count(), 300u);
  expect_valid_mesh(r.mesh);
}

TEST_F(ObjLoader, NegativeRelativeIndices) {
  const ObjLoadResult r = load_obj(dir.write("neg.obj",
                                             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                             "f -4 -3 -2 -1\n"
                                             "v 5 5 5\n"
                                             "f -1 -5 -4\n"));
  ASSERT_EQ(r.mesh.triangle_count(), 3u);
  expect_vec_near(corner(r.mesh, 0, 0), {0, 0, 0});
  expect_vec_near(corner(r.mesh, 0, 1), {1, 0, 0});
  expect_vec_near(corner(r.mesh, 0, 2), {1, 1, 0});
  expect_vec_near(corner(r.mesh, 1, 2), {0, 1, 0});
  // -1 is relative to the face's line: the vertex just defined.
  expect_vec_near(corner(r.mesh, 2, 0), {5, 5, 5});
  expect_vec_near(corner(r.mesh, 2, 1), {0, 0, 0});
}

TEST_F(ObjLoader, ZeroIndexIsAnErrorWithItsLine) {
  expect_input_error(dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 0 1 2\n"), 5, "zero or malformed index");
  expect_input_error(dir.write("junk.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), 4, "zero or malformed index");
}

// Face lines at the edges of the pre-scan's one-pass check of plain indices
// (and of what it hands to the slower checks that word the errors): each is
// either loaded, with its triangle count, or refused on its line.
TEST_F(ObjLoader, FaceIndexSyntaxAcceptedOrRefusedOnItsLine) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n";
  struct Case {
    const char* face;
    std::size_t triangles;  // 0: refused
    const char* error;
  };
  const Case cases[] = {
      {"f 1 2 3", 1, ""},
      {"f\t1  2\t \t3\t", 1, ""},
      {"f 1/1 2/1 3/1 4/1", 2, ""},
      {"f 1//1 2//1 3//1", 1, ""},
      {"f 1/1/1 2/1/1 3/1/1", 1, ""},
      {"f 1/ 2/ 3/", 0, "zero or malformed index"},  // tinyobj reads the empty vt as a 0
      {"f 1/1/ 2/1/ 3/1/", 0, "zero or malformed index"},
      {"f -4 -3 -2", 1, ""},
      {"f +1 +2 +3", 1, ""},
      {"f 0000000001 2 3", 1, ""},   // ten digits
      {"f 00000000001 2 3", 1, ""},  // eleven: past the one-pass check, still a valid index
      {"f 1/1/1/ 2 3", 0, "has more than 3 indices"},
      {"f 1/1/1/1 2 3", 0, "has more than 3 indices"},
      {"f /1 2 3", 0, "has no position index"},
      {"f 1 - 3", 0, "is not a number"},
      {"f 1 2/+ 3", 0, "is not a number"},
      {"f 1 2 3x", 0, "is not a number"},
      {"f 1 2 3/x", 0, "is not a number"},
      {"f 1 2 2147483648", 0, "is out of range (indices are at most 2,147,483,647)"},
      {"f 1 2 99999999999", 0, "is out of range"},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.face);
    const std::string path = dir.write("face" + std::to_string(k++) + ".obj", head + c.face + "\n");
    if (c.triangles > 0) {
      EXPECT_EQ(load_obj(path).mesh.triangles.size(), c.triangles);
    } else {
      expect_input_error(path, 7, c.error);
    }
  }
}

TEST_F(ObjLoader, OutOfRangeIndexNamesPathAndLine) {
  // The bad face is the 3rd face line, after a comment, a blank line and a
  // 2-corner face (which tinyobj drops, so counting must skip it too).
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n# comment f 1 2 3\n\nf 1 2\nf 1 2 3\n";
  expect_input_error(dir.write("v.obj", head + "f 1 2 9\nf 1 2 3\n"), 9, "position 9, but the file has only 4");
  expect_input_error(dir.write("back.obj", head + "f 1 2 -7\n"), 9, "before the first 'v' line");
  expect_input_error(dir.write("vn.obj", head + "vn 0 0 1\nf 1//1 2//1 3//2\n"), 10, "normal 2");
  expect_input_error(dir.write("vt.obj", head + "vt 0 0\nf 1/1 2/3 3/1\n"), 10, "texture coordinate 3");
}

TEST_F(ObjLoader, LineNumbersWithCrlfAndLoneCr) {
  expect_input_error(dir.write("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n\r\nf 1 2 7\r\n"), 5, "position 7");
  expect_input_error(dir.write("cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\rf 1 2 8\r"), 5, "position 8");
  const ObjLoadResult ok = load_obj(dir.write("crlf_ok.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n"));
  EXPECT_EQ(ok.mesh.triangle_count(), 1u);
}

TEST_F(ObjLoader, ShortFacesAndRepeatedPositionsAreSkippedAndCounted) {
  const ObjLoadResult r = load_obj(dir.write("skip.obj",
                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                             "f 1 2\n"         // 2 corners
                                             "f 1 1 2\n"       // repeats a position
                                             "f 1 2 2 3\n"     // quad: (1,2,2) skipped, (1,2,3) kept
                                             "f 2 4 3\n"));
  EXPECT_EQ(r.mesh.triangle_count(), 2u);
  EXPECT_EQ(r.faces_skipped, 3u);
  EXPECT_TRUE(has_warning(r, "skipped 1 faces with fewer than 3 corners and 2 triangles")) << all_warnings(r);
}

TEST_F(ObjLoader, NonFiniteAndHugeCoordinatesNameTheirLine) {
  // tinyobj has no "nan" syntax (it reads it as 0), but 0e999 = 0 * inf is NaN.
  expect_input_error(dir.write("nan.obj", "v 0 0 0\nv 0e999 0 0\nv 0 1 0\nf 1 2 3\n"), 2, "is not finite");
  expect_input_error(dir.write("inf.obj", "v 0 0 0\nv 1 0 0\n# x\nv 0 1e39 0\nf 1 2 3\n"), 4, "is not finite");
  expect_input_error(dir.write("huge.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n"), 2, "beyond +-1e+15");
  expect_input_error(dir.write("vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 1e999 0\nf 1//1 2//1 3//2\n"), 5,
                     "normal (0, inf, 0) is not finite");
  // Just inside the limit is fine.
  const ObjLoadResult r = load_obj(dir.write("big.obj", "v 0 0 0\nv 1e14 0 0\nv 0 1e14 0\nf 1 2 3\n"));
  expect_valid_mesh(r.mesh);
  expect_vec_near(r.mesh.normals[0], {0, 0, 1});
}

TEST_F(ObjLoader, RefusesFilesThatAreNotRegularText) {
  expect_input_error(dir.write("empty.obj", ""), 0, "is empty");
  expect_input_error(dir.write("bin.obj", bytes("v 0 0 0\nv 1 0 0\nv 0 1\0 0\nf 1 2 3\n")), 3,
                     "binary file, not an OBJ");
  fs::create_directories(dir.path("folder.obj"));
  expect_input_error(dir.path("folder.obj"), 0, "is a directory");
  expect_input_error("/dev/zero", 0, "is a character device");
  expect_input_error(dir.path("missing.obj"), 0, "cannot open: No such file or directory");
  ASSERT_EQ(mkfifo(dir.path("fifo.obj").c_str(), 0600), 0);
  expect_input_error(dir.path("fifo.obj"), 0, "is a FIFO");  // must not block waiting for a writer
  expect_input_error(dir.write("nofaces.obj", "v 0 0 0\nv 1 0 0\n"), 0, "contains no faces");
  expect_input_error(dir.write("allshort.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), 0, "no usable triangles");
}

TEST_F(ObjLoader, RefusesUnreadableFile) {
  const std::string p = dir.write("secret.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_EQ(chmod(p.c_str(), 0), 0);
  if (geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not apply";
  expect_input_error(p, 0, "Permission denied");
}

// ---------------------------------------------------------------------------
// Limits: each one names the flag that raises it.

using ObjLoaderLimits = ObjLoaderFixture;

TEST_F(ObjLoaderLimits, FileSize) {
  ObjLoadOptions o;
  o.limits.max_file_bytes = 16;
  expect_input_error(dir.write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), 0, "--max-file-mb", o);
}

TEST_F(ObjLoaderLimits, LineLength) {
  ObjLoadOptions o;
  o.limits.max_line_bytes = 20;
  const std::string p = dir.write("a.obj", "v 0 0 0\n# " + std::string(30, 'x') + "\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_input_error(p, 2, "32 bytes long, over the limit of 20 bytes (raise it with --max-line)", o);
  o.limits.max_line_bytes = 32;
  EXPECT_EQ(load_obj(p, o).mesh.triangle_count(), 1u);
}

TEST_F(ObjLoaderLimits, CornersPerFace) {
  ObjLoadOptions o;
  o.limits.max_polygon_corners = 4;
  const std::string p = dir.write("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\nf 1 2 3 4\nf 1 2 3 4 5\n");
  expect_input_error(p, 7, "face has 5 corners, over the limit of 4 (raise it with --max-corners)", o);
}

TEST_F(ObjLoaderLimits, Triangles) {
  ObjLoadOptions o;
  o.limits.max_triangles = 2;
  const std::string p = dir.write("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 2 3\n");
  expect_input_error(p, 0, "needs 3 triangles after triangulation, over the limit of 2 (raise it with --max-triangles)",
                     o);
  o.limits.max_triangles = 3;
  EXPECT_EQ(load_obj(p, o).mesh.triangle_count(), 3u);
}

TEST_F(ObjLoaderLimits, Memory) {
  ObjLoadOptions o;
  o.limits.max_memory_bytes = 100;
  expect_input_error(dir.write("a.obj", kTetra), 0, "over the limit of 0 MiB (raise it with --max-memory-mb)", o);
}

// ---------------------------------------------------------------------------
// Materials

using ObjLoaderMtl = ObjLoaderFixture;

// The literal mapping: these tests check what the loader read from the MTL.
ObjLoadOptions raw_mtl() {
  ObjLoadOptions o;
  o.mtl = shadelab::MtlMapping::raw;
  return o;
}

const char* kTwoQuads =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n";

TEST_F(ObjLoaderMtl, PerFaceMaterialsMapToVertexMaterial) {
  dir.write("m.mtl",
            "newmtl red\nKa 0.1 0 0\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nNs 64\n"
            "newmtl blue\n  Ka 0 0 0.2\n\tKd 0.1 0.1 0.8\nKs 0 0 0\nNs 8\n");
  const std::string p = dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                               "usemtl red\nf 1 2 3 4\nusemtl blue\nf 2 5 6 3\n");
  const ObjLoadResult r = load_obj(p, raw_mtl());
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  const Mesh& m = r.mesh;
  ASSERT_EQ(m.materials.size(), 2u);  // no face needs the default one
  EXPECT_EQ(m.materials[0].name, "red");
  expect_vec_near(m.materials[0].ka, {0.1f, 0, 0});
  expect_vec_near(m.materials[0].kd, {0.9f, 0.1f, 0.1f});
  expect_vec_near(m.materials[0].ks, {0.5f, 0.5f, 0.5f});
  EXPECT_FLOAT_EQ(m.materials[0].shininess, 64.0f);
  EXPECT_EQ(m.materials[1].name, "blue");
  expect_vec_near(m.materials[1].kd, {0.1f, 0.1f, 0.8f});
  EXPECT_FLOAT_EQ(m.materials[1].shininess, 8.0f);
  ASSERT_EQ(m.triangle_count(), 4u);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.vertex_material[m.triangles[t][k]], t < 2 ? 0u : 1u);
  // Positions 2 and 3 are used by both materials, so each becomes two vertices.
  EXPECT_EQ(m.vertex_count(), 8u);
  // ... which still share one smooth normal (all faces are in the z = 0 plane).
  for (const auto& n : m.normals) expect_vec_near(n, {0, 0, 1});
  expect_valid_mesh(m);
}

TEST_F(ObjLoaderMtl, FacesWithoutAKnownMaterialGetTheDefault) {
  dir.write("m.mtl", "newmtl red\nKd 1 0 0\n");
  const ObjLoadResult r = load_obj(dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                                          "f 1 2 3\nusemtl red\nf 1 3 4\nusemtl nosuch\nf 2 5 6\n"));
  ASSERT_EQ(r.mesh.materials.size(), 2u);
  EXPECT_EQ(r.mesh.materials[1].name, "default");
  EXPECT_EQ(r.mesh.vertex_material[r.mesh.triangles[0][0]], 1u);
  EXPECT_EQ(r.mesh.vertex_material[r.mesh.triangles[1][0]], 0u);
  EXPECT_EQ(r.mesh.vertex_material[r.mesh.triangles[2][0]], 1u);
  EXPECT_TRUE(has_warning(r, "usemtl 'nosuch': no such material")) << all_warnings(r);
}

TEST_F(ObjLoaderMtl, TinyobjWarningsAreSummarized) {
  std::string obj = std::string(kTwoQuads) + "l 1 2\n";
  for (int i = 0; i < 15; ++i) obj += "usemtl m" + std::to_string(i) + "\nf 1 2 3\nusemtl m0\nf 1 3 4\n";
  const ObjLoadResult r = load_obj(dir.write("w.obj", obj));
  EXPECT_LE(r.warnings.size(), 13u) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "usemtl 'm0': no such material in the loaded MTL files; its faces use the default "
                             "material (16 times)"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "... and 5 more kinds of tinyobjloader warnings")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "ignored 1 line (l) and point (p) elements")) << all_warnings(r);
  ASSERT_EQ(r.mesh.materials.size(), 1u);
  EXPECT_EQ(r.mesh.triangle_count(), 30u);
}

TEST_F(ObjLoaderMtl, TextureMapsWarnAndFallBackToTheColors) {
  dir.write("sub/m.mtl",
            "newmtl here\nKd 1 0 0\nmap_Kd tex.png\n"
            "newmtl gone\nKd 0 1 0\nmap_Kd missing.png\nmap_Ks spec.png\n"
            "newmtl out\nKd 0 0 1\nmap_d ../outside.png\n"
            "newmtl abs\nmap_Kd /etc/passwd\n");
  dir.write("sub/tex.png", "x");
  dir.write("outside.png", "x");
  const ObjLoadResult r = load_obj(dir.write("sub/m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                                              "usemtl here\nf 1 2 3\nusemtl gone\nf 1 3 4\n"
                                                              "usemtl out\nf 2 5 6\nusemtl abs\nf 2 3 5\n"),
                                   raw_mtl());
  EXPECT_TRUE(has_warning(r, "material 'here': map_Kd 'tex.png': cannot be used: ")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "tex.png: not a PNG or JPEG texture")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "material 'gone': map_Kd 'missing.png': ")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "missing.png: No such file or directory; using Kd")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "material 'gone': map_Ks 'spec.png': ")) << all_warnings(r);
  // map_d is not read at all (cut-outs are not rendered): the warning says
  // so before any path rule is applied.
  EXPECT_TRUE(has_warning(r, "material 'out': map_d '../outside.png': cut-outs are not supported, the file is not read; "
                             "the material is opaque"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "map_Kd '/etc/passwd': absolute paths are not followed")) << all_warnings(r);
  ASSERT_GE(r.mesh.materials.size(), 3u);
  expect_vec_near(r.mesh.materials[0].kd, {1, 0, 0});  // the color, unchanged
  for (const auto& m : r.mesh.materials) EXPECT_FALSE(m.map_kd || m.map_ks) << m.name;
}

// A w x h PNG whose texel (i, j) (j = 0 the bottom row) is (i/255, j/255, k/255).
void write_texture_png(const std::string& path, int w, int h, int k = 0) {
  std::vector<glm::vec3> rgb(static_cast<std::size_t>(w) * h);
  for (int row = 0; row < h; ++row)
    for (int i = 0; i < w; ++i)
      rgb[static_cast<std::size_t>(row) * w + i] = glm::vec3(i, h - 1 - row, k) / 255.0f;
  const std::vector<std::uint8_t> png = shadelab::encode_png(w, h, rgb);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
}

const char* kTexturedQuads =
    "mtllib m.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.25\n"
    "usemtl a\nf 1/1 2/2 3/3 4/4\nusemtl b\nf 2/5 5/2 6/3 3/3\n";

TEST_F(ObjLoaderMtl, TextureMapsLoadIntoTheMaterialOncePerFile) {
  dir.write("m.mtl", "newmtl a\nKd 1 0 0\nmap_Kd tex.png\nmap_Ks tex.png\nnewmtl b\nKd 0 1 0\nmap_Kd ./tex.png\nmap_Ks spec.png\n");
  write_texture_png(dir.path("tex.png"), 4, 2);
  write_texture_png(dir.path("spec.png"), 2, 2, 7);
  const ObjLoadResult r = load_obj(dir.write("m.obj", kTexturedQuads), raw_mtl());
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  ASSERT_EQ(r.mesh.materials.size(), 2u);
  const auto& a = r.mesh.materials[0];
  const auto& b = r.mesh.materials[1];
  ASSERT_TRUE(a.map_kd && a.map_ks && b.map_kd && b.map_ks);
  EXPECT_EQ(a.map_kd.get(), a.map_ks.get());  // one file, one texture, shared
  EXPECT_EQ(a.map_kd.get(), b.map_kd.get());
  ASSERT_EQ(a.map_kd->levels[0].width, 4);
  ASSERT_EQ(a.map_kd->levels[0].height, 2);
  // Row 0 of the texture is the image's bottom row.
  EXPECT_FLOAT_EQ(a.map_kd->levels[0].at(3, 1).x, 3.0f / 255.0f);
  EXPECT_FLOAT_EQ(a.map_kd->levels[0].at(3, 1).y, 1.0f / 255.0f);
  EXPECT_FLOAT_EQ(b.map_ks->levels[0].at(0, 0).z, 7.0f / 255.0f);
  expect_vec_near(a.kd, {1, 0, 0});
}

TEST_F(ObjLoaderMtl, TexCoordsSplitVerticesByCorner) {
  dir.write("m.mtl", "newmtl a\nnewmtl b\n");
  const ObjLoadResult r = load_obj(dir.write("m.obj", kTexturedQuads));
  ASSERT_EQ(r.mesh.uvs.size(), r.mesh.positions.size());
  // Position 2 appears with vt 2 and vt 5, position 3 with vt 3 (twice,
  // across two materials: a split by material): 4 + 4 vertices.
  EXPECT_EQ(r.mesh.vertex_count(), 8u);
  std::set<std::pair<float, float>> at_x1y0;
  for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    if (r.mesh.positions[v] == glm::vec3(1, 0, 0)) at_x1y0.insert({r.mesh.uvs[v].x, r.mesh.uvs[v].y});
    if (r.mesh.positions[v] == glm::vec3(2, 1, 0)) {
      EXPECT_EQ(r.mesh.uvs[v], glm::vec2(1, 1));
    }
  }
  EXPECT_EQ(at_x1y0, (std::set<std::pair<float, float>>{{1.0f, 0.0f}, {0.5f, 0.25f}}));
  // Every triangle corner carries the vt its face named.
  for (const auto& t : r.mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (r.mesh.positions[t[k]] == glm::vec3(0, 1, 0)) {
        EXPECT_EQ(r.mesh.uvs[t[k]], glm::vec2(0, 1));
      }
}

TEST_F(ObjLoaderFixture, NoTexCoordsLeaveUvsEmptyAndSplitsUnchanged) {
  const ObjLoadResult r = load_obj(dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_TRUE(r.mesh.uvs.empty());
  EXPECT_EQ(r.mesh.vertex_count(), 4u);
  const ObjLoadResult partial =
      load_obj(dir.write("p.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0.5 0.5\nf 1/1 2/1 3/1\nf 1 3 4\n"));
  ASSERT_EQ(partial.mesh.uvs.size(), partial.mesh.vertex_count());
  EXPECT_EQ(partial.mesh.vertex_count(), 6u);  // 1 and 3 with and without a vt
  EXPECT_TRUE(partial.warnings.empty()) << all_warnings(partial);  // no texture needs them
  for (std::size_t v = 0; v < partial.mesh.vertex_count(); ++v)
    if (partial.mesh.positions[v] == glm::vec3(0, 1, 0)) {
      EXPECT_EQ(partial.mesh.uvs[v], glm::vec2(0, 0));
    }
}

TEST_F(ObjLoaderMtl, TexturedCornersWithoutTexCoordsWarn) {
  dir.write("m.mtl", "newmtl a\nmap_Kd tex.png\nnewmtl b\n");
  write_texture_png(dir.path("tex.png"), 2, 2);
  const ObjLoadResult r = load_obj(dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                                          "vt 0.5 0.5\nusemtl a\nf 1/1 2/1 3\nusemtl b\nf 1 3 4\n"));
  EXPECT_EQ(r.warnings.size(), 1u) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "material 'a' has a texture map, but 1 of its face corners have no texture coordinate (vt); they use (0, 0)"))
      << all_warnings(r);
}

TEST_F(ObjLoaderMtl, NoTexturesOptionReadsNoTextureFile) {
  dir.write("m.mtl", "newmtl a\nmap_Kd garbage.png\nnewmtl b\nmap_Kd missing.png\n");
  dir.write("garbage.png", "not a png");
  ObjLoadOptions o;
  o.textures = false;
  const ObjLoadResult r = load_obj(dir.write("m.obj", kTexturedQuads), o);
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);  // neither file was looked at
  for (const auto& m : r.mesh.materials) EXPECT_FALSE(m.map_kd) << m.name;
  EXPECT_EQ(r.mesh.uvs.size(), r.mesh.vertex_count());  // the coordinates are still the mesh's
  const ObjLoadResult on = load_obj(dir.path("m.obj"));
  EXPECT_TRUE(has_warning(on, "material 'a': map_Kd 'garbage.png': cannot be used: ")) << all_warnings(on);
  EXPECT_TRUE(has_warning(on, "garbage.png: not a PNG or JPEG texture")) << all_warnings(on);
  EXPECT_TRUE(has_warning(on, "missing.png: No such file or directory; using Kd")) << all_warnings(on);
}

TEST_F(ObjLoaderMtl, TextureWithoutTexCoordsIsNotApplied) {
  dir.write("m.mtl", "newmtl a\nKd 0.2 0.3 0.4\nmap_Kd tex.png\n");
  write_texture_png(dir.path("tex.png"), 2, 2);
  const ObjLoadResult r = load_obj(dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads + "usemtl a\nf 1 2 3\n"));
  EXPECT_TRUE(has_warning(r, "material 'a': map_Kd '")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "tex.png' is not applied: the model has no texture coordinates (vt lines); using Kd"))
      << all_warnings(r);
  ASSERT_EQ(r.mesh.materials.size(), 1u);
  EXPECT_FALSE(r.mesh.materials[0].map_kd);
}

TEST_F(ObjLoaderMtl, TextureMemoryLimitCountsAllTexturesTogether) {
  dir.write("m.mtl", "newmtl a\nmap_Kd one.png\nnewmtl b\nmap_Kd two.png\n");
  write_texture_png(dir.path("one.png"), 256, 256);
  write_texture_png(dir.path("two.png"), 256, 256);
  ObjLoadOptions o;
  // One 256x256 texture (about 1.4 MB with its mips) fits; two do not.
  o.limits.max_memory_bytes = shadelab::texture_bytes(256, 256) * 3 / 2;
  const ObjLoadResult r = load_obj(dir.write("m.obj", kTexturedQuads), o);
  ASSERT_EQ(r.mesh.materials.size(), 2u);
  EXPECT_TRUE(r.mesh.materials[0].map_kd);
  EXPECT_FALSE(r.mesh.materials[1].map_kd);
  EXPECT_TRUE(has_warning(r, "two.png: texture 256x256 needs about 1 MiB, with the model's other textures (1 MiB), over the limit of "))
      << all_warnings(r);
  o.limits.max_memory_bytes = shadelab::texture_bytes(256, 256) * 2;
  const ObjLoadResult both = load_obj(dir.path("m.obj"), o);
  EXPECT_TRUE(both.mesh.materials[1].map_kd) << all_warnings(both);
}

TEST_F(ObjLoaderFixture, TexCoordValuesAreChecked) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
  expect_input_error(dir.write("nan.obj", head + "vt 0 0\nvt 0e999 0.5\nf 1/1 2/2 3/1\n"), 5,
                     "texture coordinate (vt) (nan, 0.5) is not finite");
  expect_input_error(dir.write("big.obj", head + "vt 1e30 0\nf 1/1 2/1 3/1\n"), 4,
                     "texture coordinate (vt) (1e+30, 0) has a coordinate beyond +-1e+15");
  expect_input_error(dir.write("idx.obj", head + "vt 0 0\nf 1/1 2/99999999 3/1\n"), 5, "texture coordinate 99999999");
}

TEST_F(ObjLoaderMtl, MissingFieldsAndShortForms) {
  dir.write("m.mtl",
            "newmtl a\nKd 0.5\n"                       // one value means grey
            "newmtl b\nKa 0.2 0.3 0.4 # comment\nKs 0.25 # comment\n"
            "newmtl  c\nNs 10\n");                     // two blanks: the name is still "c"
  const ObjLoadResult r = load_obj(dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                                          "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\nusemtl c\nf 2 5 6\n"),
                                   raw_mtl());
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  const auto& ms = r.mesh.materials;
  ASSERT_EQ(ms.size(), 3u);
  const shadelab::Material def;
  expect_vec_near(ms[0].kd, {0.5f, 0.5f, 0.5f});
  expect_vec_near(ms[0].ka, {0, 0, 0});            // missing colour terms are absent (0)
  expect_vec_near(ms[0].ks, {0, 0, 0});
  EXPECT_FLOAT_EQ(ms[0].shininess, def.shininess);  // missing Ns: our default, not tinyobj's 1
  expect_vec_near(ms[1].ka, {0.2f, 0.3f, 0.4f});
  expect_vec_near(ms[1].ks, {0.25f, 0.25f, 0.25f});
  EXPECT_EQ(ms[2].name, "c");
  EXPECT_FLOAT_EQ(ms[2].shininess, 10.0f);
  EXPECT_EQ(r.mesh.vertex_material[r.mesh.triangles[2][0]], 2u);
}

TEST_F(ObjLoaderMtl, BrokenNumbersWarnAndFallBack) {
  const std::string mtl = dir.write("m.mtl",
                                    "newmtl bad\n"
                                    "Kd abc 0.5 0.5\n"  // 2: not a number
                                    "Ks 0e999 0 0\n"    // 3: NaN
                                    "Ka -1 0 0\n"       // 4: negative
                                    "Ns -5\n"           // 5
                                    "newmtl big\n"
                                    "Ka 5000 1 1\n"     // 7: clamped
                                    "Kd 1 2\n"          // 8: two numbers
                                    "Ns 1e6\n"          // 9: clamped
                                    "newmtl word\nNs shiny\n");
  const ObjLoadResult r = load_obj(dir.write("m.obj", std::string("mtllib m.mtl\n") + kTwoQuads +
                                                          "usemtl bad\nf 1 2 3\nusemtl big\nf 1 3 4\n"
                                                          "usemtl word\nf 2 5 6\n"),
                                   raw_mtl());
  const shadelab::Material def;
  const auto& ms = r.mesh.materials;
  ASSERT_EQ(ms.size(), 3u);
  expect_vec_near(ms[0].kd, def.kd);
  expect_vec_near(ms[0].ks, def.ks);
  expect_vec_near(ms[0].ka, def.ka);
  EXPECT_FLOAT_EQ(ms[0].shininess, 0.0f);
  expect_vec_near(ms[1].ka, {1000, 1, 1});
  expect_vec_near(ms[1].kd, def.kd);
  EXPECT_FLOAT_EQ(ms[1].shininess, 1e4f);
  EXPECT_FLOAT_EQ(ms[2].shininess, def.shininess);
  EXPECT_TRUE(has_warning(r, mtl + ":2: material 'bad': Kd 'abc' is not a number; using the default 0.7 0.7 0.7"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":3: material 'bad': Ks nan 0 0 has a negative or non-finite component"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":4: material 'bad': Ka -1 0 0 has a negative")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":5: material 'bad': Ns -5 is negative; using 0")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":7: material 'big': Ka 5000 1 1 is implausibly large; clamped to 1000"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":8: material 'big': Kd expected 1 or 3 numbers, found 2")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":9: material 'big': Ns 1e+06 is implausibly large; clamped to 10000"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, mtl + ":11: material 'word': Ns 'shiny' is not a number")) << all_warnings(r);
}

// Every way an mtllib can be unusable: a warning naming the OBJ line, and the default material.
TEST_F(ObjLoaderMtl, UnusableMtlFallsBackToTheDefaultMaterial) {
  TempDir outside;
  const std::string evil = outside.write("evil.mtl", "newmtl evil\nKd 1 0 0\n");
  dir.write("evil.mtl", "newmtl evil\nKd 1 0 0\n");  // one level up from the OBJ below
  fs::create_directories(dir.path("sub"));
  ASSERT_EQ(symlink(evil.c_str(), dir.path("sub/link.mtl").c_str()), 0);
  ASSERT_EQ(symlink("/dev/zero", dir.path("sub/zero.mtl").c_str()), 0);
  ASSERT_EQ(mkfifo(dir.path("sub/fifo.mtl").c_str(), 0600), 0);
  fs::create_directories(dir.path("sub/folder.mtl"));
  dir.write("sub/binary.mtl", bytes("newmtl x\nKd 1\0 1 1\n"));
  dir.write("sub/empty.mtl", "");
  dir.write("sub/nonewmtl.mtl", "Kd 1 0 0\n");

  struct Case {
    std::string mtllib, warning;
    bool names_obj_line;  // problems inside the MTL name the MTL's line instead
  } const cases[] = {
      {"missing.mtl", "missing.mtl: No such file or directory; falling back to the default material", true},
      {evil, "absolute paths are not followed", true},
      {"/dev/zero", "absolute paths are not followed", true},
      {"../evil.mtl", "leaves the OBJ's folder ('..'); not read", true},
      {"a/../../evil.mtl", "leaves the OBJ's folder", true},
      {"link.mtl", "outside the OBJ's folder; not read", true},
      {"zero.mtl", "resolves to /dev/zero, outside the OBJ's folder", true},
      {"fifo.mtl", "fifo.mtl: is a FIFO (named pipe), not a regular file; falling back", true},
      {"folder.mtl", "folder.mtl: is a directory, not a regular file", true},
      {"empty.mtl", "empty.mtl: is empty; falling back", true},
      {"binary.mtl", "binary.mtl:2: binary file, not an MTL", false},
      {"nonewmtl.mtl", "nonewmtl.mtl: defines no materials (no newmtl line)", false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("mtllib " + c.mtllib);
    const std::string obj = dir.write("sub/m.obj", "# x\nmtllib " + c.mtllib + "\n" + kTwoQuads +
                                                       "usemtl evil\nf 1 2 3\nusemtl x\nf 2 5 6\n");
    const ObjLoadResult r = load_obj(obj);
    ASSERT_EQ(r.mesh.materials.size(), 1u);
    EXPECT_EQ(r.mesh.materials[0].name, "default");
    expect_vec_near(r.mesh.materials[0].kd, shadelab::Material{}.kd);
    EXPECT_TRUE(has_warning(r, c.warning)) << all_warnings(r);
    if (c.names_obj_line) {
      EXPECT_TRUE(has_warning(r, obj + ":2: mtllib '" + c.mtllib + "': ")) << all_warnings(r);
    }
    EXPECT_EQ(r.mesh.triangle_count(), 2u);
  }
}

TEST_F(ObjLoaderMtl, WindowsSeparatorsEscapedSpacesAndSubfolders) {
  dir.write("sub/mats/m.mtl", "newmtl green\nKd 0 1 0\n");
  dir.write("sub/my mat.mtl", "newmtl blue\nKd 0 0 1\n");
  const std::string tail = std::string(kTwoQuads) + "usemtl green\nf 1 2 3\nusemtl blue\nf 2 5 6\n";
  const ObjLoadResult r = load_obj(dir.write("sub/a.obj", "mtllib mats\\m.mtl my\\ mat.mtl\n" + tail));
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  ASSERT_EQ(r.mesh.materials.size(), 2u);
  EXPECT_EQ(r.mesh.materials[0].name, "green");
  EXPECT_EQ(r.mesh.materials[1].name, "blue");
  // Inside the folder after normalization: allowed.
  const ObjLoadResult r2 = load_obj(dir.write("sub/b.obj", "mtllib ./mats/../mats/m.mtl\n" + tail));
  ASSERT_GE(r2.mesh.materials.size(), 1u);
  EXPECT_EQ(r2.mesh.materials[0].name, "green");
}

// ---------------------------------------------------------------------------
// Normals

using ObjLoaderNormals = ObjLoaderFixture;

TEST_F(ObjLoaderNormals, FileNormalsUsedWhenEveryCornerHasOne) {
  const ObjLoadResult r = load_obj(dir.write("n.obj",
                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                             "vn 0 0 2\nvn 0 3 4\n"
                                             "f 1//1 2//1 3//2\nf 2//2 4//2 3//2\n"));
  EXPECT_TRUE(r.normals_from_file);
  const Mesh& m = r.mesh;
  ASSERT_EQ(m.triangle_count(), 2u);
  expect_vec_near(m.normals[m.triangles[0][0]], {0, 0, 1});  // normalized
  expect_vec_near(m.normals[m.triangles[0][2]], {0, 0.6f, 0.8f});
  // Positions 2 and 3 appear with two different normals: split.
  EXPECT_EQ(m.vertex_count(), 5u);
  expect_valid_mesh(m);
}

TEST_F(ObjLoaderNormals, PartialNormalsAreReplacedBySmoothOnes) {
  const ObjLoadResult r = load_obj(dir.write("n.obj",
                                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 1 0 0\n"
                                             "f 1//1 2//1 3//1\nf 2 4 3\n"));
  EXPECT_FALSE(r.normals_from_file);
  EXPECT_TRUE(has_warning(r, "only 3 of 6 face corners have a normal")) << all_warnings(r);
  for (const auto& n : r.mesh.normals) expect_vec_near(n, {0, 0, 1});
}

TEST_F(ObjLoaderNormals, ZeroLengthFileNormalIsRepairedWithTheFaceNormal) {
  const std::string p = dir.write("n.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                  "vn 0 0 1\nvn 0 0 0\n"
                                  "f 1//1 2//1 3//1\nf 1//2 2//2 4//2\n");
  const ObjLoadResult r = load_obj(p);
  EXPECT_TRUE(r.normals_from_file);
  const Mesh& m = r.mesh;
  for (int k = 0; k < 3; ++k) expect_vec_near(m.normals[m.triangles[1][k]], {0, -1, 0});  // face (1,2,4)
  for (int k = 0; k < 3; ++k) expect_vec_near(m.normals[m.triangles[0][k]], {0, 0, 1});
  EXPECT_TRUE(has_warning(r, p + ":6: normal (vn) has zero length; it and any others like it are used by 3 face corners"))
      << all_warnings(r);
  expect_valid_mesh(m);
}

// The tetrahedron (0,0,0), e_x, e_y, e_z: hand-computed area-weighted normals.
// At e_x the faces are z=0 (cross (0,0,-1)), y=0 (cross (0,-1,0)) and the
// slanted face (cross (1,1,1)): the sum is exactly (1,0,0). An unweighted
// average of unit normals would tilt it.
void expect_tetra_normals(const Mesh& m) {
  const float s = 1.0f / std::sqrt(3.0f);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.positions[v];
    const glm::vec3 want = p == glm::vec3(0.0f) ? glm::vec3(-s, -s, -s) : p;
    expect_vec_near(m.normals[v], want);
  }
}

TEST_F(ObjLoaderNormals, SmoothNormalsAreAreaWeighted) {
  const ObjLoadResult r = load_obj(dir.write("t.obj", kTetra));
  EXPECT_FALSE(r.normals_from_file);
  ASSERT_EQ(r.mesh.vertex_count(), 4u);
  expect_tetra_normals(r.mesh);
  expect_valid_mesh(r.mesh);
}

TEST_F(ObjLoaderNormals, CreaseAngleSplitsSharpEdges) {
  const std::string p = dir.write("cube.obj", kCube);
  const ObjLoadResult smooth = load_obj(p);
  ASSERT_EQ(smooth.mesh.vertex_count(), 8u);
  for (std::size_t v = 0; v < 8; ++v) {  // points out of the cube, diagonally
    const glm::vec3 out = smooth.mesh.positions[v] * 2.0f - 1.0f, n = smooth.mesh.normals[v];
    for (int i = 0; i < 3; ++i) EXPECT_GT(n[i] * out[i], 0.2f);
  }
  ObjLoadOptions o;
  o.crease_angle_deg = 30.0f;
  const ObjLoadResult creased = load_obj(p, o);
  ASSERT_EQ(creased.mesh.triangle_count(), 12u);
  EXPECT_EQ(creased.mesh.vertex_count(), 24u);  // 3 normals per corner
  for (std::size_t t = 0; t < 12; ++t) {
    const Mesh& m = creased.mesh;
    const glm::vec3 face = glm::normalize(glm::cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0)));
    for (int k = 0; k < 3; ++k) expect_vec_near(m.normals[m.triangles[t][k]], face);
  }
  expect_valid_mesh(creased.mesh);
  // A smooth surface keeps one normal per position even with creases on.
  o.crease_angle_deg = 100.0f;
  EXPECT_EQ(load_obj(p, o).mesh.vertex_count(), 8u);
}

// ---------------------------------------------------------------------------
// compute_smooth_normals and mesh_bounds directly

Mesh make_mesh(std::vector<glm::vec3> pos, std::vector<glm::uvec3> tris) {
  Mesh m;
  m.positions = std::move(pos);
  m.triangles = std::move(tris);
  return m;
}

TEST(MeshNormals, TetrahedronAreaWeighted) {
  Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  shadelab::compute_smooth_normals(m);
  ASSERT_EQ(m.normals.size(), 4u);
  expect_tetra_normals(m);
}

TEST(MeshNormals, HugeCoordinatesStayFinite) {
  for (float s : {1e30f, 3e38f}) {
    Mesh m = make_mesh({{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {-s, -s, 0}}, {{0, 1, 2}, {0, 2, 3}});
    shadelab::compute_smooth_normals(m);
    for (const auto& n : m.normals) expect_vec_near(n, {0, 0, 1});
  }
  Mesh tiny = make_mesh({{0, 0, 0}, {1e-30f, 0, 0}, {0, 1e-30f, 0}}, {{0, 1, 2}});
  shadelab::compute_smooth_normals(tiny);
  for (const auto& n : tiny.normals) expect_vec_near(n, {0, 0, 1});
}

TEST(MeshNormals, FallbacksNeverProduceNaN) {
  // Two faces with opposite winding cancel: the first face's normal wins.
  Mesh cancel = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 2, 1}, {0, 1, 2}});
  shadelab::compute_smooth_normals(cancel);
  for (const auto& n : cancel.normals) expect_vec_near(n, {0, 0, -1});
  // Unused vertex, collinear (degenerate) face, non-finite position, bad index.
  const float inf = std::numeric_limits<float>::infinity();
  Mesh odd = make_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {5, 5, 5}, {inf, 0, 0}, {0, 1, 0}},
                       {{0, 1, 2}, {0, 4, 5}, {0, 1, 99}});
  shadelab::compute_smooth_normals(odd);
  ASSERT_EQ(odd.normals.size(), 6u);
  for (const auto& n : odd.normals) expect_vec_near(n, {0, 0, 1});
  EXPECT_TRUE(shadelab::mesh_bounds(Mesh{}).empty);
}

TEST(MeshNormals, BoundsSkipNonFinitePositions) {
  Mesh m = make_mesh({{1, 2, 3}, {-1, 5, 0}, {std::nanf(""), 0, 0}, {0, 0, -4}}, {});
  const shadelab::Bounds b = shadelab::mesh_bounds(m);
  ASSERT_FALSE(b.empty);
  expect_vec_near(b.min, {-1, 0, -4});
  expect_vec_near(b.max, {1, 5, 3});
}

// ---------------------------------------------------------------------------
// The shared corpus (see its SOURCES.md): triangle counts after fan
// triangulation. No face in these files repeats a position, so nothing is
// skipped and the counts are exactly SOURCES.md's "tris" column. (SOURCES.md
// also lists zero-area faces; those are kept, they are not repeats.)

TEST(ObjLoaderSharedModels, LoadEveryModelWithSourcesCounts) {
  const fs::path root = SHADELAB_SHARED_MODELS;
  if (!fs::is_directory(root)) {
    GTEST_SKIP() << "\n\n*** SHARED MODELS NOT FOUND at " << root.string()
                 << " -- the real-model OBJ tests did NOT run ***\n";
  }
  struct Model {
    const char* file;
    std::size_t triangles;
    bool normals;
    std::size_t materials;  // from the MTL (+1 "default" where faces have none)
    const char* warning;    // expected warning, or nullptr for none
  } const models[] = {
      {"cornell-box/CornellBox-Original.obj", 36, false, 8, nullptr},
      {"spot/spot_control_mesh.obj", 372, false, 1, nullptr},
      {"kenney-tree/tree.obj", 560, true, 2, nullptr},
      {"spider/spider.obj", 1368, true, 5, "normal (vn) has zero length; it and any others like it are used by 108 face"},
      {"regr01-house/regr01.obj", 2710, false, 12, nullptr},
      {"spot/spot_quadrangulated.obj", 5856, false, 1, nullptr},
      {"spot/spot_triangulated.obj", 5856, false, 1, nullptr},
      {"mori-knob/testObj.obj", 11970, true, 5, nullptr},
      {"teapot/teapot.obj", 15704, false, 1, "map_Kd 'default.png': "},  // dangles on purpose (SOURCES.md)
      {"stanford-bunny/stanford-bunny.obj", 69451, false, 1, nullptr},
      {"sports-car/sportsCar.obj", 300603, true, 38, "Ka '0.0000c' is not a number"},
      {"armadillo/armadillo.obj", 345944, false, 1, nullptr},
  };
  std::set<std::string> listed;
  for (const Model& m : models) listed.insert(m.file);
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() == ".obj") {
      EXPECT_TRUE(listed.count(fs::relative(e.path(), root).string())) << "not in the table: " << e.path();
    }
  }
  for (const Model& m : models) {
    SCOPED_TRACE(m.file);
    const ObjLoadResult r = load_obj((root / m.file).string());
    EXPECT_EQ(r.mesh.triangle_count(), m.triangles);
    EXPECT_EQ(r.faces_skipped, 0u);
    EXPECT_EQ(r.normals_from_file, m.normals);
    EXPECT_EQ(r.mesh.materials.size(), m.materials);
    if (m.warning) {
      EXPECT_TRUE(has_warning(r, m.warning)) << all_warnings(r);
    } else {
      EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
    }
    expect_valid_mesh(r.mesh);
  }
  // Details SOURCES.md calls out.
  const auto tree = load_obj((root / "kenney-tree/tree.obj").string());
  for (const auto& mat : tree.mesh.materials) EXPECT_FLOAT_EQ(mat.shininess, shadelab::Material{}.shininess);
  const auto car = load_obj((root / "sports-car/sportsCar.obj").string());
  bool rear_lights = false;
  for (const auto& mat : car.mesh.materials) rear_lights |= mat.name == "RearLights";  // "newmtl  RearLights"
  EXPECT_TRUE(rear_lights);
}

}  // namespace
