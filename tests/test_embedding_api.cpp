// The library calls an embedding (the Python module) uses instead of the
// CLI's files: resolve_scene with a mesh in memory, encode_png, diff_passes.
// Each must agree with the file-based path the CLI takes.
#include <gtest/gtest.h>

#include <limits>

#include "scratch.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/image_io.h"
#include "shadelab/obj_writer.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab {
namespace {

using testing::ScratchDirTest;

class EmbeddingApi : public ScratchDirTest {};

TEST_F(EmbeddingApi, MeshInMemoryResolvesLikeTheSameMeshFromAFile) {
  const Mesh mesh = make_torus(glm::vec3(0.3f, 0.0f, 0.0f), 1.0f, 0.3f, 12, 6);
  write_obj(p("torus.obj"), mesh, "test");
  SceneSpec from_file;
  from_file.model = p("torus.obj");
  from_file.width = 40, from_file.height = 30;
  const ResolvedScene a = resolve_scene(from_file, RenderSettings{}, Limits{});
  SceneSpec in_memory = from_file;
  in_memory.model = p("does-not-exist.obj");  // the given mesh wins; the model is not loaded
  const ResolvedScene b = resolve_scene(in_memory, RenderSettings{}, Limits{}, a.scene.mesh);
  EXPECT_EQ(a.scene.camera.eye, b.scene.camera.eye);
  EXPECT_EQ(a.scene.camera.target, b.scene.camera.target);
  EXPECT_EQ(a.scene.camera.near, b.scene.camera.near);
  EXPECT_EQ(a.scene.camera.far, b.scene.camera.far);
  ASSERT_EQ(a.scene.lights.size(), b.scene.lights.size());
  const Frame fa = render(a.scene, a.settings), fb = render(b.scene, b.settings);
  EXPECT_EQ(fa.color, fb.color);
  EXPECT_EQ(fa.depth, fb.depth);
}

TEST_F(EmbeddingApi, MeshInMemoryObeysTheTriangleLimit) {
  Limits limits;
  limits.max_triangles = 10;
  try {
    resolve_scene(SceneSpec{}, RenderSettings{}, limits, make_uv_sphere(glm::vec3(0.0f), 1.0f, 8, 4));
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("the limit is 10"), std::string::npos) << e.what();
  }
}

TEST_F(EmbeddingApi, EncodePngIsTheFileWriteColorWrites) {
  std::vector<glm::vec3> rgb(6 * 4);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = glm::vec3(float(i) / 24.0f, 0.5f, i % 2 ? 2.0f : -1.0f);
  write_color(p("x.png"), 6, 4, rgb);
  const std::vector<std::uint8_t> png = encode_png(6, 4, rgb);
  EXPECT_EQ(testing::read_file(p("x.png")), std::string(png.begin(), png.end()));
  EXPECT_THROW(encode_png(6, 5, rgb), OutputError);
}

TEST(EmbeddingApiGates, EachGateFailsOnlyPastItsLimit) {
  DiffResult d;
  d.max_abs = 0.1;
  d.over_threshold_fraction = 0.02;
  d.coverage_mismatch = 5;
  EXPECT_TRUE(diff_passes(d, DiffGates{}));
  EXPECT_TRUE(diff_passes(d, DiffGates{0.1, std::nullopt, std::nullopt}));
  EXPECT_FALSE(diff_passes(d, DiffGates{0.09, std::nullopt, std::nullopt}));
  EXPECT_TRUE(diff_passes(d, DiffGates{std::nullopt, 2.0, std::nullopt}));
  EXPECT_FALSE(diff_passes(d, DiffGates{std::nullopt, 1.9, std::nullopt}));
  EXPECT_TRUE(diff_passes(d, DiffGates{std::nullopt, std::nullopt, 5}));
  EXPECT_FALSE(diff_passes(d, DiffGates{std::nullopt, std::nullopt, 4}));
  d.max_abs = std::numeric_limits<double>::infinity();  // a NaN/Inf sample fails any max-error gate
  EXPECT_FALSE(diff_passes(d, DiffGates{1e300, std::nullopt, std::nullopt}));
}

}  // namespace
}  // namespace shadelab
