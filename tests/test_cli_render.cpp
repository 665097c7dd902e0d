// `shadelab render` as users and scripts call it: outputs, flags, scene
// files, exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "cli_shell.h"
#include "scratch.h"
#include "shadelab/image_io.h"

namespace fs = std::filesystem;

using shadelab::testing::run_shell;
using shadelab::testing::ShellRun;

namespace {


class CliRender : public shadelab::testing::ScratchDirTest {
 protected:
  std::string model(const std::string& name) const { return (fs::path(SHADELAB_SOURCE_DIR) / "models" / name).string(); }
};

}  // namespace

TEST_F(CliRender, DefaultSceneWritesAPng) {
  const ShellRun r = run_shell("render -o " + p("a.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  const shadelab::Image im = shadelab::read_image(p("a.png"));
  EXPECT_EQ(im.width, 800);
  EXPECT_EQ(im.height, 600);
}

TEST_F(CliRender, WritesPfmHdrDepthAndCoverage) {
  const std::string m = model("sphere_16x8.obj");
  ASSERT_EQ(run_shell("render " + m + " --size 40x30 -o " + p("c.pfm") + " --depth " + p("d.pfm") + " --coverage " + p("m.png")).code, 0);
  ASSERT_EQ(run_shell("render " + m + " --size 40x30 -o " + p("c.hdr")).code, 0);
  const shadelab::Image c = shadelab::read_image(p("c.pfm"));
  const shadelab::Image cov = shadelab::read_image(p("m.png"));
  EXPECT_EQ(c.width, 40);
  EXPECT_EQ(cov.rgb[cov.rgb.size() / 2 + 20].r, 1.0f);  // image center is on the sphere
  EXPECT_EQ(cov.rgb[0].r, 0.0f);                       // corner is background
  EXPECT_TRUE(fs::file_size(p("c.hdr")) > 0);
  EXPECT_TRUE(fs::file_size(p("d.pfm")) > 40 * 30 * 4);
}

TEST_F(CliRender, AmbientOnlyTermGivesKaTimesIa) {
  const ShellRun r = run_shell("render " + model("sphere_16x8.obj") + " --size 32x24 --terms ambient --ka 0.25,0.5,1 --ia 1,0.5,0.25 -o " + p("a.pfm") +
                    " --coverage " + p("m.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  const shadelab::Image c = shadelab::read_image(p("a.pfm")), m = shadelab::read_image(p("m.png"));
  int covered = 0;
  for (std::size_t i = 0; i < c.rgb.size(); ++i) {
    if (m.rgb[i].r == 0.0f) continue;
    ++covered;
    EXPECT_FLOAT_EQ(c.rgb[i].r, 0.25f);
    EXPECT_FLOAT_EQ(c.rgb[i].g, 0.25f);
    EXPECT_FLOAT_EQ(c.rgb[i].b, 0.25f);
  }
  EXPECT_GT(covered, 50);
}

TEST_F(CliRender, EveryModeLightAndModelRuns) {
  const std::string m = model("torus_32x16.obj");
  for (const char* mode : {"mask", "flat", "gouraud", "phong"})
    for (const char* lighting : {"blinn-phong", "phong", "lambert"}) {
      const ShellRun r = run_shell("render " + m + " --size 48x36 --mode " + mode + " --lighting " + lighting +
                        " --light point:2,3,4:1,1,1:1,0.1,0.01 --light dir:0,1,0:0.2,0.2,0.2"
                        " --light spot:0,3,0:0,-1,0:1,0.5,0.5:40:2 --light area:0,2,2:1,0,0:0,1,0:0.5,0.5,0.5:3,2 -o " + p("x.png"));
      EXPECT_EQ(r.code, 0) << mode << " " << lighting << ": " << r.out;
    }
}

TEST_F(CliRender, FramesPrintsOneJsonLine) {
  const ShellRun r = run_shell("render " + model("sphere_32x16.obj") + " --size 64x48 --frames 3 --threads 2 -o " + p("f.png") + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"mode\"", "\"triangles\":960", "\"width\":64", "\"height\":48", "\"frames\":3", "\"ms_median\"",
                          "\"ms_min\"", "\"threads\":2"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
}

TEST_F(CliRender, FlagsOverrideTheSceneFile) {
  std::ofstream(p("s.json")) << R"({"model": ")" << model("sphere_16x8.obj")
                             << R"(", "image": {"width": 30, "height": 20}, "shading": {"mode": "gouraud"}})";
  ASSERT_EQ(run_shell("render --scene " + p("s.json") + " -o " + p("a.png")).code, 0);
  EXPECT_EQ(shadelab::read_image(p("a.png")).width, 30);
  ASSERT_EQ(run_shell("render --scene " + p("s.json") + " --size 50x20 -o " + p("b.png")).code, 0);
  EXPECT_EQ(shadelab::read_image(p("b.png")).width, 50);
}

TEST_F(CliRender, AnalyticShapeRenders) {
  const ShellRun r = run_shell("render --shape torus:0,0,0,1,0.3 --size 40x30 -o " + p("t.png"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(run_shell("render " + model("cube.obj") + " --shape sphere:0,0,0,1 -o " + p("t.png")).code, 2);
}

TEST_F(CliRender, UsageErrorsExitTwoWithAReason) {
  ShellRun r = run_shell("render --shinyness 3 -o " + p("a.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("did you mean --shininess"), std::string::npos) << r.out;
  r = run_shell("render --mode gouraudd -o " + p("a.png"));
  EXPECT_EQ(r.code, 2);
  r = run_shell("render --lighting blin-phong -o " + p("a.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("blinn-phong"), std::string::npos) << r.out;
  EXPECT_EQ(run_shell("render --size 0x10 -o " + p("a.png")).code, 2);
  EXPECT_EQ(run_shell("render --fov 180 -o " + p("a.png")).code, 2);
  EXPECT_EQ(run_shell("render --near 5 --far 1 -o " + p("a.png")).code, 2);
  EXPECT_EQ(run_shell("render --light point:1,2:1,1,1 -o " + p("a.png")).code, 2);
  EXPECT_EQ(run_shell("render").code, 2);  // -o is required
  EXPECT_FALSE(fs::exists(p("a.png")));
}

TEST_F(CliRender, InputAndOutputErrors) {
  ShellRun r = run_shell("render " + p("missing.obj") + " -o " + p("a.png"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("missing.obj"), std::string::npos);
  EXPECT_EQ(run_shell("render -o " + p("nodir/a.png")).code, 4);
  EXPECT_EQ(run_shell("render -o " + p("a.tiff")).code, 4);
  // never overwrite an input
  fs::copy_file(model("cube.obj"), p("cube.obj"));
  r = run_shell("render " + p("cube.obj") + " -o " + p("cube.obj"));
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_EQ(fs::file_size(p("cube.obj")), fs::file_size(model("cube.obj")));
}
