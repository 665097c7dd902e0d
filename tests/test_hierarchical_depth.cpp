// The hierarchical depth test and the work budget: skipping blocks a piece
// cannot win must never change a pixel, must measurably skip work where
// there is hidden work, and a frame over --max-fragments must stop cleanly.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "cli_shell.h"
#include "scratch.h"
#include "pipeline/rasterizer.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"
#include "shadelab/error.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

Scene base_scene() {
  Scene s;
  Material m;
  m.kd = glm::vec3(0.8f, 0.3f, 0.2f);
  m.ks = glm::vec3(0.6f);
  m.shininess = 40.0f;
  s.mesh.materials = {m};
  s.camera.eye = glm::vec3(0, 0, 3);
  s.camera.target = glm::vec3(0);
  s.camera.up = glm::vec3(0, 1, 0);
  s.camera.fov_y_deg = 45.0f;
  s.camera.near = 0.1f;
  s.camera.far = 100.0f;
  s.lights = {PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)}};
  return s;
}

void add_triangle(Mesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
  for (glm::vec3 p : {a, b, c}) {
    m.positions.push_back(p);
    m.normals.push_back(n);
  }
  m.triangles.push_back({base, base + 1, base + 2});
}

// `count` quads filling the view of a camera at (0,0,3), at distances 3.5 ..
// 9.5, in the order asked.
Scene quad_stack(int count, bool front_to_back) {
  Scene s = base_scene();
  for (int i = 0; i < count; ++i) {
    const int k = front_to_back ? i : count - 1 - i;
    const float dist = 3.5f + 6.0f * static_cast<float>(k) / static_cast<float>(count - 1);
    const float hh = 1.05f * dist * 0.41421356f, hw = hh * 2.0f, z = 3.0f - dist;
    add_triangle(s.mesh, {-hw, -hh, z}, {hw, -hh, z}, {hw, hh, z});
    add_triangle(s.mesh, {-hw, -hh, z}, {hw, hh, z}, {-hw, hh, z});
  }
  return s;
}

// Large random triangles, tilted, at random depths: most of them partly
// hidden behind others, in no particular order.
Scene random_big_triangles(int count, unsigned seed) {
  Scene s = base_scene();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-1.6f, 1.6f), z(-2.0f, 1.0f);
  for (int i = 0; i < count; ++i)
    add_triangle(s.mesh, {xy(rng), xy(rng), z(rng)}, {xy(rng), xy(rng), z(rng)}, {xy(rng), xy(rng), z(rng)});
  return s;
}

// `count` copies of one triangle, facing the camera or tilted.
Scene coincident(int count, bool tilted) {
  Scene s = base_scene();
  add_triangle(s.mesh, {-1.5f, -1.0f, tilted ? -0.8f : 0.0f}, {1.5f, -1.0f, tilted ? 0.4f : 0.0f}, {-1.5f, 1.0f, 0.0f});
  s.mesh.triangles.assign(static_cast<std::size_t>(count), s.mesh.triangles[0]);
  return s;
}

bool same_bits(const Frame& a, const Frame& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof a.color[0]) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0 && a.coverage == b.coverage;
}

RenderSettings settings(Shading mode, int threads, int tile) {
  RenderSettings rs;
  rs.width = 200, rs.height = 100, rs.shading = mode, rs.threads = threads, rs.tile_size = tile;
  return rs;
}

}  // namespace

// Exactness: every scene, mode, thread count and tile size renders the same
// bits with the hierarchical test as without it.
TEST(HierarchicalDepth, NeverChangesAPixel) {
  const std::pair<const char*, Scene> scenes[] = {
      {"quads back to front", quad_stack(12, false)}, {"quads front to back", quad_stack(12, true)},
      {"random big triangles", random_big_triangles(60, 7)}, {"random big triangles 2", random_big_triangles(200, 11)},
      {"coincident facing", coincident(20, false)},        {"coincident tilted", coincident(20, true)}};
  for (const auto& [name, scene] : scenes)
    for (Shading mode : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong})
      for (int threads : {1, 2})
        for (int tile : {13, 64, 128}) {
          RenderSettings on = settings(mode, threads, tile), off = on;
          off.hierarchical_depth = false;
          Renderer a(on), b(off);
          const Frame& fa = a.render(scene);
          const Frame& fb = b.render(scene);
          EXPECT_TRUE(same_bits(fa, fb)) << name << ", " << shading_name(mode) << ", " << threads << " threads, tile "
                                         << tile;
          EXPECT_EQ(a.stats().fragments, b.stats().fragments) << name;
          EXPECT_LE(a.stats().fragments_tested, b.stats().fragments_tested) << name;
        }
}

// Pieces whose edge values exceed 32 bits (screen-sized triangles at
// larger sizes) take the 64-bit path, blocked too: the same bits either way.
TEST(HierarchicalDepth, NeverChangesAPixelOfWidePieces) {
  for (const Scene& scene : {quad_stack(6, false), quad_stack(6, true), coincident(6, true), random_big_triangles(12, 3)})
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
      RenderSettings on = settings(mode, 2, 128), off = on;
      on.width = off.width = 1280, on.height = off.height = 640;
      off.hierarchical_depth = false;
      Renderer a(on), b(off);
      EXPECT_TRUE(same_bits(a.render(scene), b.render(scene))) << shading_name(mode);
      EXPECT_EQ(a.stats().fragments, b.stats().fragments);
    }
}

// The work counted: without the hierarchical test, a stack of n screen-
// filling quads tests every pixel n times; with it, front to back, the quads
// behind the first are skipped block by block, back to front nothing can be.
// At 200x100 the pieces are rasterized in 32-bit lanes, at 1280x640 in 64-bit
// integers: both paths skip.
class QuadStackWork : public ::testing::TestWithParam<int> {};

TEST_P(QuadStackWork, SkipsHiddenQuadsFrontToBack) {
  const int n = 12;
  RenderSettings on = settings(Shading::gouraud, 2, 64);
  on.width = GetParam(), on.height = GetParam() / 2;
  const std::uint64_t pixels = static_cast<std::uint64_t>(on.width) * static_cast<std::uint64_t>(on.height);
  RenderSettings off = on;
  off.hierarchical_depth = false;
  Renderer r_on(on), r_off(off);
  r_off.render(quad_stack(n, true));
  EXPECT_EQ(r_off.stats().fragments_tested, n * pixels);
  r_on.render(quad_stack(n, true));
  EXPECT_EQ(r_on.stats().fragments_tested, pixels) << "only the front quad should be tested";
  EXPECT_EQ(r_on.stats().fragments, pixels);
  r_on.render(quad_stack(n, false));
  EXPECT_EQ(r_on.stats().fragments_tested, n * pixels) << "back to front, every quad wins every pixel";
  EXPECT_EQ(r_on.stats().fragments, n * pixels);
}
INSTANTIATE_TEST_SUITE_P(Sizes, QuadStackWork, ::testing::Values(200, 1280));

// Copies of a triangle facing the camera have one constant depth: after the
// first, LESS rejects them all, and none is tested again: identical copies
// (an OBJ's repeated `f 1 2 3`) are known to cover what the first covered at
// its depths; copies whose vertices are listed in another order (so their
// records differ) are rejected block by block, inside their blocks on the
// depth bound and along their edges on the covered-centers mask. (Tiles of
// 64 and 128 pixels: every piece of this triangle is rasterized block by
// block there; smaller ones are not.)
TEST(HierarchicalDepth, TestsCoincidentCopiesOnce) {
  for (bool rotated : {false, true})
    for (int tile : {64, 128})
      for (int threads : {1, 2}) {
        RenderSettings rs = settings(Shading::gouraud, threads, tile);
        Renderer one(rs), many(rs);
        one.render(coincident(1, false));
        const std::uint64_t covered = one.stats().fragments_tested;
        Scene copies = coincident(500, false);
        if (rotated)
          for (std::size_t i = 1; i < copies.mesh.triangles.size(); i += 2) copies.mesh.triangles[i] = {1, 2, 0};
        many.render(copies);
        EXPECT_EQ(many.stats().fragments, covered);
        EXPECT_EQ(many.stats().fragments_tested, covered)
            << (rotated ? "rotated" : "identical") << " copies, tile " << tile << ", " << threads
            << " threads: only the first copy should be tested";
      }
}

TEST(WorkBudget, RendererStopsOverMaxFragments) {
  RenderSettings rs = settings(Shading::gouraud, 2, 64);
  rs.max_fragments = 5 * 200 * 100;  // five full layers
  Renderer r(rs);
  EXPECT_NO_THROW(r.render(quad_stack(5, false)));
  EXPECT_EQ(r.stats().fragments_tested, 5u * 200 * 100);
  try {
    r.render(quad_stack(6, false));
    FAIL() << "six layers are over a budget of five";
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-fragments"), std::string::npos) << e.what();
  }
  // The renderer is usable after a refused frame.
  EXPECT_NO_THROW(r.render(quad_stack(2, false)));
}

class WorkBudgetCli : public shadelab::testing::ScratchDirTest {};

TEST_F(WorkBudgetCli, OverTheBudgetIsAnInputErrorNamingTheFlag) {
  std::string obj = "v -2 -2 0\nv 2 -2 0\nv 0 2 0\n";
  for (int i = 0; i < 50; ++i) obj += "f 1 2 3\n";
  {
    std::ofstream(p("many.obj")) << obj;
  }
  const auto run = shadelab::testing::run_shell("render " + p("many.obj") + " --size 64x48 --max-fragments 100 -o " +
                                                p("out.png"));
  EXPECT_EQ(run.code, kExitInput) << run.out;
  EXPECT_NE(run.out.find("--max-fragments"), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(p("out.png"))) << "no output for a refused frame";
  const auto bad = shadelab::testing::run_shell("render " + p("many.obj") + " --max-fragments -5 -o " + p("out.png"));
  EXPECT_EQ(bad.code, kExitUsage) << bad.out;
  const auto pass = shadelab::testing::run_shell("render " + p("many.obj") + " --size 64x48 -o " + p("out.png"));
  EXPECT_EQ(pass.code, kExitOk) << pass.out;
}

// The tile loop (lanes of doubles for pieces beyond 32 bits, blocks for large
// pieces) against the one-piece path (64-bit integers, one pixel at a time):
// the same depth, ids and weights at every pixel, for triangles of thousands
// of pixels at random depths, drawn over each other.
TEST(HierarchicalDepth, TileLoopMatchesThePerPixelPathForWidePieces) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> xy(-1.3f, 1.3f), z(-0.9f, 0.9f), w(0.5f, 2.0f);
  Mesh mesh;
  // Clip-space positions (the stage's matrices are the identity, so w = 1
  // and the perspective weights are affine; the depth and edge values still
  // exercise every path).
  for (int i = 0; i < 40; ++i) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int k = 0; k < 3; ++k) {
      const float ww = w(rng);
      mesh.positions.push_back(glm::vec3(xy(rng), xy(rng), z(rng) * ww / 2.0f));
      mesh.normals.push_back(glm::vec3(0, 0, 1));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  const int W = 1500, H = 1000;
  VertexBuffers vb;
  const Viewport vp(W, H);
  VertexStageInput vin{&mesh, glm::mat4(1.0f), glm::mat4(1.0f), vp, &shading_mode(Shading::mask), nullptr, nullptr, nullptr};
  run_vertex_stage(vin, vb);
  TileGrid grid{std::max(W, H), 1, 1};
  SetupInput sin{&mesh, &vb, vp, false, &shading_mode(Shading::mask), nullptr, nullptr, nullptr, nullptr};
  std::vector<SetupChunk> chunks(1);
  setup_chunk(sin, 0, static_cast<std::uint32_t>(mesh.triangles.size()), chunks[0]);
  std::vector<TileBins> bins(1);
  bin_chunk(chunks[0], grid, bins[0]);
  int wide = 0;
  for (const TriSetup& t : chunks[0].tris) wide += t.wide;
  ASSERT_GT(wide, 10) << "the test needs pieces beyond 32 bits";
  for (bool persp : {true, false})
    for (bool hierarchical : {true, false}) {
      TileBuffers a, b;
      a.reset(0, 0, W, H, std::max(W, H));
      b.reset(0, 0, W, H, std::max(W, H));
      b.hierarchical = hierarchical;
      for (std::uint32_t i = 0; i < chunks[0].tris.size(); ++i) rasterize(chunks[0].tris[i], a, piece_id(0, i), persp);
      rasterize_tile(chunks, bins, 1, 0, b, persp);
      const std::size_t n = static_cast<std::size_t>(W) * H;
      EXPECT_EQ(a.fragments, b.fragments);
      EXPECT_EQ(0, std::memcmp(a.depth.data(), b.depth.data(), n * sizeof(float))) << "depth";
      EXPECT_EQ(0, std::memcmp(a.vis.data(), b.vis.data(), n * sizeof(std::uint32_t))) << "ids";
      bool weights_equal = true;
      for (std::size_t p = 0; p < n; ++p)
        if (a.vis[p] && (std::memcmp(&a.w0[p], &b.w0[p], 4) || std::memcmp(&a.w1[p], &b.w1[p], 4) ||
                         std::memcmp(&a.w2[p], &b.w2[p], 4)))
          weights_equal = false;
      EXPECT_TRUE(weights_equal) << "weights, perspective " << persp << ", hierarchical " << hierarchical;
    }
}
