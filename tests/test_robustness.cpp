// Numerical robustness: degenerate and extreme input given directly to the
// public Renderer, in every mode, must never crash or produce NaN/Inf pixels
// or depths outside [0,1]; and the rasterizer stays watertight (every pixel
// center covered exactly once, counted as in tests/test_raster.cpp) on
// random and adversarial meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "hit_counts.h"
#include "pipeline/rasterizer.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"
#include "shadelab/generators.h"
#include "shadelab/render.h"

using namespace shadelab;
using glm::vec3;

namespace {

constexpr Shading kAllModes[] = {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong};
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kW = 64, kH = 48;

// Colors must stay within [0,1] exactly (Gouraud clamps its interpolated
// colors, see Robustness.GouraudColorsNeverExceedOne).
constexpr float kColorSlack = 0.0f;

Scene scene_of(Mesh mesh) {
  Scene s;
  s.mesh = std::move(mesh);
  if (s.mesh.normals.size() != s.mesh.positions.size()) s.mesh.normals.assign(s.mesh.positions.size(), vec3(0, 0, 1));
  Material m;
  m.ka = vec3(0.1f), m.kd = vec3(0.8f, 0.3f, 0.2f), m.ks = vec3(0.6f), m.shininess = 40;
  s.mesh.materials = {m};
  s.camera.eye = vec3(0, 0, 3), s.camera.target = vec3(0);
  s.lights = {PointLight{vec3(3, 4, 5), vec3(1), vec3(1, 0, 0)}, DirectionalLight{vec3(-1, -0.2f, 0.3f), vec3(0.2f, 0.2f, 0.4f)}};
  return s;
}

// Triangles given by their corners (each its own three vertices), normals +Z.
Mesh soup(const std::vector<std::array<vec3, 3>>& tris) {
  Mesh m;
  for (const auto& t : tris) {
    const auto b = static_cast<unsigned>(m.positions.size());
    for (const vec3& p : t) m.positions.push_back(p), m.normals.emplace_back(0, 0, 1);
    m.triangles.emplace_back(b, b + 1, b + 2);
  }
  return m;
}

void append(Mesh& dst, const Mesh& src) {
  const auto b = static_cast<unsigned>(dst.positions.size());
  dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
  dst.normals.insert(dst.normals.end(), src.normals.begin(), src.normals.end());
  for (const auto& t : src.triangles) dst.triangles.push_back(t + glm::uvec3(b));
}

// The frame's contract: finite colors in [0,1], finite depth in [0,1], and
// uncovered pixels exactly background at depth 1.
::testing::AssertionResult sane(const Frame& f, const Scene& s) {
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = f.index(x, y);
      const vec3 c = f.color[i];
      const float d = f.depth[i];
      auto bad = [&](const char* what) {
        return ::testing::AssertionFailure() << what << " at pixel " << x << "," << y << ": color " << c.r << " " << c.g
                                             << " " << c.b << ", depth " << d << ", coverage " << int(f.coverage[i]);
      };
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(c[k]) || c[k] < 0.0f || c[k] > 1.0f + kColorSlack) return bad("color outside [0,1]");
      if (!std::isfinite(d) || d < 0.0f || d > 1.0f) return bad("depth outside [0,1]");
      if (!f.coverage[i] && (d != 1.0f || c != s.background)) return bad("uncovered pixel not background at depth 1");
    }
  return ::testing::AssertionSuccess();
}

// Renders in every mode (Phong also without renormalization and affine),
// asserting the contract; returns the frames in kAllModes order.
std::vector<Frame> render_checked(const Scene& s, int w = kW, int h = kH) {
  std::vector<Frame> frames;
  for (Shading mode : kAllModes) {
    RenderSettings rs;
    rs.width = w, rs.height = h, rs.shading = mode, rs.threads = 1;
    frames.push_back(render(s, rs));
    EXPECT_TRUE(sane(frames.back(), s)) << shading_name(mode);
    if (mode != Shading::phong) continue;
    rs.renormalize = false;
    EXPECT_TRUE(sane(render(s, rs), s)) << "phong, renormalize off";
    rs.renormalize = true, rs.perspective_correct = false;
    EXPECT_TRUE(sane(render(s, rs), s)) << "phong, affine";
  }
  return frames;
}

std::size_t covered(const Frame& f) {
  std::size_t n = 0;
  for (auto c : f.coverage) n += c;
  return n;
}

void expect_same_frames(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t m = 0; m < a.size(); ++m) {
    EXPECT_EQ(a[m].coverage, b[m].coverage) << shading_name(kAllModes[m]);
    EXPECT_EQ(a[m].depth, b[m].depth) << shading_name(kAllModes[m]);
    EXPECT_EQ(a[m].color, b[m].color) << shading_name(kAllModes[m]);
  }
}

const std::array<vec3, 3> kValid = {vec3(-0.8f, -0.6f, 0), vec3(0.8f, -0.5f, 0.1f), vec3(0.1f, 0.7f, -0.2f)};

}  // namespace

// ---- degenerate and extreme geometry through the renderer ----------------

TEST(Robustness, ZeroAreaAndCollinearTrianglesDrawNothing) {
  const vec3 a(0.1f, 0.2f, 0), b(0.5f, -0.3f, 0.2f);
  // y = 0 projects exactly onto a pixel row boundary of the 48-pixel-high
  // frame, so these stay collinear after snapping.
  const vec3 c0(-0.5f, 0, 0), c1(0, 0, 0), c2(0.7f, 0, 0);
  const Scene with = scene_of(soup({kValid, {a, a, a}, {a, b, a}, {b, b, a}, {c0, c1, c2}, {c2, c0, c1}, {c0, c0, c2}}));
  const Scene without = scene_of(soup({kValid}));
  expect_same_frames(render_checked(with), render_checked(without));
}

// Uncovered pixels next to covered ones in the same tile get the
// background, never a color left in the tile's buffers by an earlier tile or
// frame: one Renderer draws a sphere, then a small triangle elsewhere, at
// tile sizes that put both inside and across tiles, in the four untextured
// modes (the background select does not depend on the mode).
TEST(Robustness, UncoveredPixelsBesideCoveredOnesAreBackground) {
  Scene sphere = scene_of(make_uv_sphere(vec3(0), 1.0f, 24, 24));
  Scene small = scene_of(soup({{vec3(-0.9f, 0.5f, 0), vec3(-0.6f, 0.55f, 0), vec3(-0.7f, 0.8f, 0)}}));
  for (Scene* s : {&sphere, &small}) s->background = vec3(0.25f, 0.5f, 0.75f);
  for (int tile : {4, 13, 16, 64})
    for (Shading mode : kAllModes) {
      RenderSettings rs;
      rs.width = kW, rs.height = kH, rs.shading = mode, rs.threads = 2, rs.tile_size = tile;
      Renderer r(rs);
      for (const Scene* s : {&sphere, &small, &sphere}) {
        const Frame& f = r.render(*s);
        EXPECT_TRUE(sane(f, *s)) << shading_name(mode) << ", tile " << tile;
        EXPECT_GT(covered(f), 0u);
      }
    }
}

TEST(Robustness, SubPixelAndLongThinTrianglesStayFinite) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), angle(0, 6.2831853f);
  std::vector<std::array<vec3, 3>> tris;
  for (int i = 0; i < 300; ++i) {  // about a twentieth of a pixel across
    const vec3 p(u(rng), u(rng), u(rng) * 0.5f);
    tris.push_back({p, p + vec3(2e-3f, 0, 0), p + vec3(0, 2e-3f, 1e-4f)});
  }
  for (float width : {1e-2f, 1e-4f, 1e-7f})  // across the frame, at most a hundredth of a pixel wide
    for (int i = 0; i < 20; ++i) {
      const float t = angle(rng);
      const vec3 d(3 * std::cos(t), 3 * std::sin(t), 0.3f), side(-std::sin(t) * width, std::cos(t) * width, 0);
      tris.push_back({-d, d, d * 0.5f + side});
    }
  const Scene s = scene_of(soup(tris));
  const auto frames = render_checked(s);
  EXPECT_GT(covered(frames[0]), 0u);
}

namespace {

// A triangle far larger than the view, in the plane z = 0: whatever its
// size, the pixels must show the plane exactly as a moderate triangle does.
void expect_huge_triangle_covers_the_view(float size) {
  SCOPED_TRACE(size);
  const auto reference = render_checked(scene_of(soup({{vec3(-20, -20, 0), vec3(20, -20, 0), vec3(0, 20, 0)}})));
  ASSERT_EQ(covered(reference[0]), std::size_t{kW * kH});
  const auto frames = render_checked(scene_of(soup({{vec3(-size, -size, 0), vec3(size, -size, 0), vec3(0, size, 0)}})));
  EXPECT_EQ(covered(frames[0]), std::size_t{kW * kH});
  for (std::size_t i = 0; i < frames[0].depth.size(); ++i)
    ASSERT_NEAR(frames[0].depth[i], reference[0].depth[i], 1e-5) << "pixel " << i;
}

}  // namespace

TEST(Robustness, HugeTrianglesUpTo1e10CoverTheView) {
  for (float size : {1e3f, 1e6f, 1e8f, 1e10f}) expect_huge_triangle_covers_the_view(size);
}

TEST(Robustness, HugeTrianglesBeyond1e11CoverTheView) {
  // The clipper intersects in double precision, which holds to about 1e18.
  for (float size : {1e11f, 1e12f, 1e15f, 1e18f}) expect_huge_triangle_covers_the_view(size);
}

TEST(Robustness, HugeTrianglesBeyond1e19CoverTheView) {
  for (float size : {1e20f, 1e30f}) expect_huge_triangle_covers_the_view(size);
}

TEST(Robustness, VerticesAtPlusMinus1e30StayFinite) {
  const float big = 1e30f;
  std::vector<std::array<vec3, 3>> tris;
  for (vec3 far : {vec3(big, 0, 0), vec3(-big, 0, 0), vec3(0, big, 0), vec3(0, -big, 0), vec3(0, 0, big), vec3(0, 0, -big),
                   vec3(big, big, -big), vec3(-big, big, big)}) {
    tris.push_back({vec3(-0.5f, -0.5f, 0), vec3(0.5f, -0.4f, 0), far});
    tris.push_back({far, -far, vec3(0.2f, 0.3f, 0.1f)});
  }
  const auto frames = render_checked(scene_of(soup(tris)));
  EXPECT_GT(covered(frames[0]), 0u);
}

TEST(Robustness, NonFinitePositionsAreDropped) {
  Mesh m = make_uv_sphere(vec3(0), 1.0f, 16, 8);
  const Scene clean = scene_of(m);
  for (vec3 bad : {vec3(kNaN, 0, 0), vec3(0, 0, kNaN), vec3(kInf, 0, 0), vec3(0, -kInf, 0), vec3(kNaN, kInf, -kInf)}) {
    Mesh dirty = m;
    const auto v = static_cast<unsigned>(dirty.positions.size());
    dirty.positions.push_back(bad), dirty.normals.emplace_back(0, 0, 1);
    // Fan the bad vertex onto existing vertices, so its triangles share
    // vertices with good ones.
    for (unsigned k = 0; k + 1 < 8; ++k) dirty.triangles.emplace_back(k, k + 1, v);
    expect_same_frames(render_checked(scene_of(dirty)), render_checked(clean));
  }
}

TEST(Robustness, TrianglesBehindTheEyeAreInvisible) {
  // The eye is at z = 3 looking down -Z: these lie entirely behind it.
  const Scene s = scene_of(soup({{vec3(-1, -1, 3.5f), vec3(1, -1, 3.5f), vec3(0, 1, 3.5f)},
                                 {vec3(-50, -50, 10), vec3(50, -50, 10), vec3(0, 50, 200)},
                                 {vec3(-1, -1, 3), vec3(1, -1, 3), vec3(0, 1, 3)}}));  // in the eye's own plane
  for (const Frame& f : render_checked(s)) EXPECT_EQ(covered(f), 0u);
}

TEST(Robustness, TrianglesCrossingTheNearPlaneAreClipped) {
  // One vertex behind the eye, one exactly at it, one on the near plane
  // (z_view = -0.1), and a floor reaching far behind the camera.
  const Scene s = scene_of(soup({{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 0.2f, 6)},
                                 {vec3(-1, 0.5f, 0), vec3(1, 0.5f, 0), vec3(0, 0, 3)},
                                 {vec3(-0.5f, -0.2f, 2.9f), vec3(0.5f, -0.2f, 2.9f), vec3(0, 0.6f, 0)},
                                 {vec3(-100, -1, -100), vec3(100, -1, -100), vec3(0, -1, 100)}}));
  const auto frames = render_checked(s);
  EXPECT_GT(covered(frames[0]), std::size_t{kW * kH / 3});
}

TEST(Robustness, EyeInsideAClosedMeshSeesItEverywhere) {
  for (const Mesh& m : {make_uv_sphere(vec3(0, 0, 3), 1.0f, 16, 8), make_cube(vec3(0.1f, -0.2f, 3), 1.5f, 2),
                        make_icosphere(vec3(0, 0, 3), 0.5f, 1)}) {
    const auto frames = render_checked(scene_of(m));
    for (const Frame& f : frames) EXPECT_EQ(covered(f), std::size_t{kW * kH});
  }
}

TEST(Robustness, ZeroNaNInfAndHugeNormalsGiveNoNaNPixels) {
  Mesh m = make_uv_sphere(vec3(0), 1.0f, 16, 8);
  const vec3 bad[] = {vec3(0), vec3(kNaN, 0, 0), vec3(kNaN), vec3(kInf, 0, 0), vec3(0, -kInf, kInf), vec3(1e30f, 0, 0),
                      vec3(1e-30f, 0, 0), vec3(0, 1e-45f, 0)};
  for (std::size_t i = 0; i < m.normals.size(); ++i)
    if (i % 3 == 0) m.normals[i] = bad[(i / 3) % std::size(bad)];
  const auto frames = render_checked(scene_of(m));
  EXPECT_GT(covered(frames[0]), 0u);
}

TEST(Robustness, InterpolatedNormalsThatCancelStayFinite) {
  // Opposite normals at the ends of every edge: the interpolated normal
  // passes through zero inside the triangles.
  Mesh m = soup({{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)}, {vec3(-1, 1, 0.1f), vec3(1, 1, 0.1f), vec3(0, -1, 0.1f)}});
  m.normals = {vec3(0, 0, 1), vec3(0, 0, -1), vec3(0, 0, 1), vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 0, 1)};
  // A symmetric pair: the pixel column x = 31.5 sees exactly the midpoint of
  // normals (1,0,0) and (-1,0,0).
  append(m, soup({{vec3(-1.5f, -0.2f, -0.5f), vec3(1.5f, -0.2f, -0.5f), vec3(0, -0.9f, -0.5f)}}));
  m.normals[6] = vec3(1, 0, 0), m.normals[7] = vec3(-1, 0, 0), m.normals[8] = vec3(0, 0, 0);
  const auto frames = render_checked(scene_of(m));
  EXPECT_GT(covered(frames[0]), 0u);
}

TEST(Robustness, DepthStaysInsideZeroOneAtTheNearAndFarPlanes) {
  // Surfaces touching and crossing the near (0.1) and far (100) planes.
  Scene s = scene_of(soup({{vec3(-5, -5, 2.9f), vec3(5, -5, 2.9f), vec3(0, 5, 2.9f)},          // exactly on the near plane
                           {vec3(-200, -200, -97), vec3(200, -200, -97), vec3(0, 200, -97)},     // exactly on the far plane
                           {vec3(-3, -3, 2.95f), vec3(3, -3, 2.95f), vec3(0, 3, -150)},          // from before near to past far
                           {vec3(-1, 0.2f, 2.8f), vec3(1, 0.2f, 2.9f), vec3(0, -1, 2.85f)}}));  // just behind the near plane
  render_checked(s);
}

TEST(Robustness, GouraudColorsNeverExceedOne) {
  // The study's patch at 16x16 quads: vertex colors saturate at 1 in the highlight.
  Mesh m = make_plane(vec3(0), 2.0f, 16);
  for (std::size_t i = 0; i < m.positions.size(); ++i) m.normals[i] = glm::normalize(m.positions[i] - vec3(0, -1.5f, 0));
  Scene s = scene_of(m);
  s.camera.eye = vec3(0, 2.6f, 1.6f);
  s.lights = {PointLight{vec3(0.4f, 0.9f, 0.6f), vec3(1), vec3(1, 0, 0)}};
  RenderSettings rs;
  rs.width = 160, rs.height = 120, rs.shading = Shading::gouraud, rs.threads = 1;
  const Frame f = render(s, rs);
  float worst = 0;
  for (const vec3& c : f.color) worst = std::max({worst, c.r, c.g, c.b});
  EXPECT_LE(worst, 1.0f) << std::setprecision(9) << worst;
}

// ---- watertightness: hit counts on adversarial meshes --------------------

namespace {

using shadelab::testing::hit_counts;

::testing::AssertionResult all_once(const std::vector<int>& hits, int w) {
  for (std::size_t i = 0; i < hits.size(); ++i)
    if (hits[i] != 1)
      return ::testing::AssertionFailure() << "pixel " << i % w << "," << i / w << " hit " << hits[i] << " times";
  return ::testing::AssertionSuccess();
}

// Window pixel coordinates (y down) to NDC.
vec3 ndc(float px, float py, int w, int h) { return vec3(px / w * 2 - 1, 1 - py / h * 2, 0); }

// A fan from `center` to a closed ring of points (counter-clockwise in NDC).
Mesh fan(vec3 center, const std::vector<vec3>& ring) {
  Mesh m;
  m.positions.push_back(center);
  m.positions.insert(m.positions.end(), ring.begin(), ring.end());
  m.normals.assign(m.positions.size(), vec3(0, 0, 1));
  const auto n = static_cast<unsigned>(ring.size());
  for (unsigned k = 0; k < n; ++k) m.triangles.emplace_back(0u, 1 + k, 1 + (k + 1) % n);
  return m;
}

// A ring of radius r (NDC) around c at the given angles (sorted, radians).
std::vector<vec3> ring(vec3 c, float r, const std::vector<float>& angles) {
  std::vector<vec3> out;
  for (float a : angles) out.push_back(c + vec3(r * std::cos(a), r * std::sin(a), 0));
  return out;
}

}  // namespace

TEST(Robustness, WatertightRandomFans) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f), gap(0.02f, 0.15f);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 40 + trial, h = 30 + 2 * trial;
    std::vector<float> angles;
    for (float a = 0; a < 6.2831853f; a += gap(rng)) angles.push_back(a);  // gaps < 90 degrees: the ring contains the frame
    const vec3 c(u(rng), u(rng), 0);
    const auto hits = hit_counts(fan(c, ring(c, 4.0f, angles)), w, h);
    ASSERT_TRUE(all_once(hits, w)) << "trial " << trial;
  }
}

TEST(Robustness, WatertightFansWithManySpokesAtCentersAndCorners) {
  const int w = 48, h = 40;
  for (const auto& [cx, cy] : {std::pair{24.5f, 20.5f}, std::pair{24.0f, 20.0f}, std::pair{24.5f, 20.0f}}) {
    for (int spokes : {64, 256, 1024}) {
      std::vector<float> angles;
      for (int k = 0; k < spokes; ++k) angles.push_back(6.2831853f * static_cast<float>(k) / static_cast<float>(spokes));
      // Outer vertices snapped to pixel corners, so many spokes pass exactly through pixel centers or edges.
      std::vector<vec3> outer;
      for (float a : angles) outer.push_back(ndc(std::round(cx + 60 * std::cos(a)), std::round(cy - 60 * std::sin(a)), w, h));
      const auto hits = hit_counts(fan(ndc(cx, cy, w, h), outer), w, h);
      ASSERT_TRUE(all_once(hits, w)) << "center " << cx << "," << cy << ", " << spokes << " spokes";
    }
  }
}

TEST(Robustness, WatertightLongSlivers) {
  // A zigzag strip across the frame: 2 n triangles, each spanning the full
  // height and a small fraction of a pixel wide.
  const int w = 50, h = 40;
  for (int n : {100, 1000}) {
    Mesh m;
    for (int i = 0; i <= n; ++i) {
      const float x = -1.2f + 2.4f * static_cast<float>(i) / static_cast<float>(n);
      m.positions.emplace_back(x, -1.3f, 0), m.positions.emplace_back(x + 1.2f / n, 1.3f, 0);
    }
    m.normals.assign(m.positions.size(), vec3(0, 0, 1));
    for (unsigned i = 0; i < static_cast<unsigned>(n); ++i) {
      m.triangles.emplace_back(2 * i, 2 * i + 2, 2 * i + 1);
      m.triangles.emplace_back(2 * i + 1, 2 * i + 2, 2 * i + 3);
    }
    EXPECT_TRUE(all_once(hit_counts(m, w, h), w)) << n << " slivers";
  }
}

TEST(Robustness, WatertightVerticesOnPixelEdgesAndCenters) {
  std::mt19937 rng(77);
  const int w = 45, h = 37, n = 9;
  for (float snap : {1.0f, 0.5f}) {  // to pixel corners/edges, then to half pixels (centers and edges)
    for (int trial = 0; trial < 10; ++trial) {
      std::uniform_real_distribution<float> jit(-1.5f, 1.5f);
      std::bernoulli_distribution coin(0.5);
      Mesh m;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          float px = -8 + (w + 16) * static_cast<float>(i) / n, py = -8 + (h + 16) * static_cast<float>(j) / n;
          if (i > 0 && i < n && j > 0 && j < n) px += jit(rng), py += jit(rng);
          m.positions.push_back(ndc(std::round(px / snap) * snap, std::round(py / snap) * snap, w, h));
        }
      m.normals.assign(m.positions.size(), vec3(0, 0, 1));
      auto id = [](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const unsigned a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
          if (coin(rng)) m.triangles.emplace_back(a, b, c), m.triangles.emplace_back(a, c, d);
          else m.triangles.emplace_back(a, b, d), m.triangles.emplace_back(b, c, d);
        }
      ASSERT_TRUE(all_once(hit_counts(m, w, h), w)) << "snap " << snap << " trial " << trial;
    }
  }
}

namespace {

// A jittered 3 x 3 shared-edge grid `extent` across, in clip space with
// w = 1: the pieces the guard-band clipper cuts out of neighbours must meet.
void expect_huge_grid_watertight(float extent) {
  std::mt19937 rng(3);
  const int w = 40, h = 30, n = 3;
  std::uniform_real_distribution<float> jit(-extent / 10, extent / 10);
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      float x = -extent + 2 * extent * static_cast<float>(i) / n, y = -extent + 2 * extent * static_cast<float>(j) / n;
      if (i > 0 && i < n && j > 0 && j < n) x += jit(rng), y += jit(rng);
      m.positions.emplace_back(x, y, 0);
    }
  m.normals.assign(m.positions.size(), vec3(0, 0, 1));
  for (unsigned j = 0; j < static_cast<unsigned>(n); ++j)
    for (unsigned i = 0; i < static_cast<unsigned>(n); ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.emplace_back(a, b, c), m.triangles.emplace_back(a, c, d);
    }
  EXPECT_TRUE(all_once(hit_counts(m, w, h), w)) << "extent " << extent;
}

}  // namespace

TEST(Robustness, WatertightHugeGridsClippedByTheGuardBand) {
  for (float extent : {1e5f, 1e7f, 1e10f}) expect_huge_grid_watertight(extent);
}

TEST(Robustness, WatertightGridsBeyond1e11ClippedByTheGuardBand) {
  for (float extent : {1e12f, 1e15f}) expect_huge_grid_watertight(extent);
}

TEST(Robustness, WatertightGridsBeyond1e19ClippedByTheGuardBand) {
  for (float extent : {1e30f}) expect_huge_grid_watertight(extent);
}

TEST(Robustness, WatertightAcrossNearAndFarClipping) {
  // A tilted grid (z = 1.6 x in clip space, w = 1) crossing both the near
  // (z = -1) and far (z = 1) planes: every pixel center whose surface depth is
  // clearly inside is hit exactly once, none is hit twice.
  std::mt19937 rng(11);
  const int w = 64, h = 32, n = 8;
  std::uniform_real_distribution<float> jit(-0.05f, 0.05f);
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      float x = -1.3f + 2.6f * static_cast<float>(i) / n, y = -1.3f + 2.6f * static_cast<float>(j) / n;
      if (i > 0 && i < n && j > 0 && j < n) x += jit(rng), y += jit(rng);
      m.positions.emplace_back(x, y, 1.6f * x);
    }
  m.normals.assign(m.positions.size(), vec3(0, 0, 1));
  for (unsigned j = 0; j < static_cast<unsigned>(n); ++j)
    for (unsigned i = 0; i < static_cast<unsigned>(n); ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.emplace_back(a, b, d), m.triangles.emplace_back(b, c, d);
    }
  const auto hits = hit_counts(m, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = 1.6f * ((x + 0.5f) / w * 2 - 1);  // the surface is planar: z depends on x only
      const int hit = hits[static_cast<std::size_t>(y * w + x)];
      ASSERT_LE(hit, 1) << x << "," << y;
      if (std::abs(z) < 0.95f) {
        ASSERT_EQ(hit, 1) << x << "," << y;
      } else if (std::abs(z) > 1.05f) {
        ASSERT_EQ(hit, 0) << x << "," << y;
      }
    }
}
