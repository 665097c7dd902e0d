// The material policy (docs/scene-format.md): MTL values as viewers show
// them by default, the literal values with --mtl raw, and values the user
// states always used as given.
#include <gtest/gtest.h>

#include <string>

#include "scratch.h"
#include "shadelab/obj_loader.h"
#include "shadelab/scene_file.h"

using namespace shadelab;

namespace {

constexpr const char* kQuad = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

void expect_vec(glm::vec3 a, glm::vec3 b) {
  EXPECT_NEAR(a.x, b.x, 1e-6f);
  EXPECT_NEAR(a.y, b.y, 1e-6f);
  EXPECT_NEAR(a.z, b.z, 1e-6f);
}

class MtlPolicy : public shadelab::testing::ScratchDirTest {
 protected:
  std::string model(const std::string& mtl, const std::string& faces) {
    std::ofstream(p("m.mtl")) << mtl;
    std::ofstream(p("m.obj")) << kQuad << faces;
    return p("m.obj");
  }
};

}  // namespace

TEST_F(MtlPolicy, ExporterDefaultsBecomeShadedMaterials) {
  const std::string obj = model(
      "newmtl teapot\nKa 1 1 1\nKd 1 1 1\nKs 0.2 0.2 0.2\nNs 10\nillum 2\n"
      "newmtl house\nKa 0.8 0.6 0.4\nKd 0.8 0.6 0.4\nKs 0.9 0.9 0.9\nNs 0\nillum 2\n"
      "newmtl matte\nKd 0.5 0.5 0.5\nKs 1 1 1\nNs 50\nillum 1\n"
      "newmtl lamp\nKd 0 0 0\nKe 2 1 0.5\n",
      "usemtl teapot\nf 1 2 3\nusemtl house\nf 1 3 4\nusemtl matte\nf 2 3 4\nusemtl lamp\nf 1 2 4\n");
  const ObjLoadResult r = load_obj(obj);
  ASSERT_EQ(r.mesh.materials.size(), 4u);
  const auto& m = r.mesh.materials;
  // Kd shared: 0.2 of it (and of k_s) ambient, the rest diffuse after the highlight's share.
  expect_vec(m[0].ka, glm::vec3(0.2f * (1.0f + 0.2f)));  // the surround, through the diffuse and the highlight layers
  expect_vec(m[0].kd, glm::vec3(0.8f * 0.8f));
  expect_vec(m[0].ks, glm::vec3(0.2f));
  EXPECT_EQ(m[0].shininess, 10.0f);
  // Ns 0: no highlight instead of k_s everywhere; Ka is not read.
  expect_vec(m[1].ks, glm::vec3(0.0f));
  expect_vec(m[1].ka, 0.2f * glm::vec3(0.8f, 0.6f, 0.4f));
  expect_vec(m[1].kd, 0.8f * glm::vec3(0.8f, 0.6f, 0.4f));
  // illum 1: highlights off.
  expect_vec(m[2].ks, glm::vec3(0.0f));
  expect_vec(m[2].kd, glm::vec3(0.4f));
  // Ke: the constant term.
  expect_vec(m[3].ka, glm::vec3(2.0f, 1.0f, 0.5f));
}

TEST_F(MtlPolicy, RawKeepsTheFileValuesAndWarnsOnceWhenTheyBlowOut) {
  const std::string obj = model("newmtl a\nKa 1 1 1\nKd 1 1 1\nKs 0.9 0.9 0.9\nNs 0\nnewmtl b\nKa 1 1 1\nKd 1 1 1\n",
                                "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
  SceneSpec spec;
  spec.model = obj;
  spec.mtl = MtlMapping::raw;
  const ResolvedScene rs = resolve_scene(spec, RenderSettings{}, Limits{});
  const auto& m = rs.scene.mesh.materials;
  ASSERT_EQ(m.size(), 2u);
  expect_vec(m[0].ka, glm::vec3(1.0f));
  expect_vec(m[0].kd, glm::vec3(1.0f));
  expect_vec(m[0].ks, glm::vec3(0.9f));
  EXPECT_EQ(m[0].shininess, 0.0f);
  int white = 0, everywhere = 0;
  for (const auto& w : rs.warnings) {
    white += w.find("the ambient term alone is white") != std::string::npos;
    everywhere += w.find("k_s is added at every lit point") != std::string::npos;
  }
  EXPECT_EQ(white, 1);  // two such materials, one warning
  EXPECT_EQ(everywhere, 1);
  // The policy does not warn: nothing blows out.
  spec.mtl = MtlMapping::policy;
  for (const auto& w : resolve_scene(spec, RenderSettings{}, Limits{}).warnings)
    EXPECT_EQ(w.find("ambient term alone"), std::string::npos) << w;
}

TEST_F(MtlPolicy, ValuesTheUserGivesAreUsedAsGiven) {
  const std::string obj = model("newmtl a\nKa 1 1 1\nKd 1 1 1\nKs 0.9 0.9 0.9\nNs 0\n", "usemtl a\nf 1 2 3\n");
  SceneSpec spec;
  spec.model = obj;
  spec.material.has_ka = spec.material.has_ks = spec.material.has_shininess = true;
  spec.material.ka = glm::vec3(1.0f);
  spec.material.ks = glm::vec3(0.9f);
  spec.material.shininess = 0.0f;
  spec.ambient = glm::vec3(1.0f);
  const ResolvedScene rs = resolve_scene(spec, RenderSettings{}, Limits{});
  const Material& m = rs.scene.mesh.materials.at(0);
  expect_vec(m.ka, glm::vec3(1.0f));
  expect_vec(m.ks, glm::vec3(0.9f));
  EXPECT_EQ(m.shininess, 0.0f);
  expect_vec(rs.scene.ambient, glm::vec3(1.0f));
}
