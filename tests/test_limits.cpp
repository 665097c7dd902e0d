// Resource limits (include/shadelab/limits.h) through the real CLI: each has
// a documented default and a flag to raise it; a request over a limit fails
// fast, before the big allocation, naming the number it would need and the
// flag; at the limit it works. And a render killed mid-write leaves either
// no file or a complete one at the target path, never a truncated image.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "corpus/run_cli.h"
#include "scratch.h"
#include "shadelab/image_io.h"
#include "shadelab/generators.h"
#include "shadelab/limits.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace fs = std::filesystem;
using shadelab::testing::CliResult;
using shadelab::testing::run_cli;

namespace {

class CliLimits : public shadelab::testing::ScratchDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(p(name), std::ios::binary) << text;
    return p(name);
  }
  // n triangles, all the same three vertices: cheap to write, but every
  // triangle counts against the limits.
  std::string many_triangles(const std::string& name, int n) const {
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    text.reserve(text.size() + static_cast<std::size_t>(n) * 8);
    for (int i = 0; i < n; ++i) text += "f 1 2 3\n";
    return write(name, text);
  }
};

#define EXPECT_HAS(out, fragment) EXPECT_NE((out).find(fragment), std::string::npos) << "missing: " << (fragment)

// The defaults are what the docs and --help say.
TEST_F(CliLimits, DefaultsMatchTheDocumentation) {
  const shadelab::Limits l;
  EXPECT_EQ(l.max_file_bytes, 1ull << 30);
  EXPECT_EQ(l.max_line_bytes, 1ull << 20);
  EXPECT_EQ(l.max_polygon_corners, 1024u);
  EXPECT_EQ(l.max_triangles, 50'000'000u);
  EXPECT_EQ(l.max_memory_bytes, 8ull << 30);
  EXPECT_EQ(l.max_image_side, 16384);
  const CliResult help = run_cli({"render", "--help"});
  ASSERT_EQ(help.exit_code, 0) << help.describe();
  for (const char* flag : {"--max-size", "--max-triangles", "--max-file-mb", "--max-memory-mb", "--max-line", "--max-corners"})
    EXPECT_HAS(help.output, flag);
  for (const char* text : {"default 16384", "default 50000000", "default 1024)", "default 8192", "default 1048576",
                           "Exit codes: 0 success, 1 render/compare failure, 2 usage error, 3 input error, 4 output error"})
    EXPECT_HAS(help.output, text);
}

TEST_F(CliLimits, ImageSide) {
  CliResult r = run_cli({"render", "--size", "300x200", "--max-size", "256", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_HAS(r.output, "the image size 300x200 is out of range: each side must be in [1, 256] (raise the limit with --max-size)");
  r = run_cli({"render", "--size", "300x200", "--max-size", "300", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  // Above the default, raised.
  r = run_cli({"render", "--size", "16385x2", "-o", p("b.png")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_HAS(r.output, "[1, 16384] (raise the limit with --max-size)");
  r = run_cli({"render", "--size", "16385x2", "--max-size", "16385", "-o", p("b.png")});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
}

// Over the memory limit, an image is refused before its buffers exist: a
// 16384x16384 frame needs 4.25 GiB, the refusal a few MB.
TEST_F(CliLimits, FrameMemoryIsCheckedBeforeAllocating) {
  const CliResult r = run_cli({"render", "--size", "16384x16384", "--max-memory-mb", "512", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_HAS(r.output, "this render needs about 4352 MiB; the limit is 512 MiB (raise it with --max-memory-mb)");
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_LT(r.max_rss_kb, 512 * 1024) << "allocated before checking";
}

// Triangles and the loader's memory estimate are checked from a pre-scan of
// the file, before tinyobjloader builds anything: the refusal costs about
// the file buffer, the load many times that.
TEST_F(CliLimits, TrianglesAndLoadMemoryFailBeforeParsing) {
  const std::string obj = many_triangles("many.obj", 400000);  // 3.2 MB
  const CliResult over = run_cli({"render", obj, "--size", "8x8", "--max-triangles", "1000", "-o", p("a.png")});
  EXPECT_EQ(over.exit_code, 3) << over.describe();
  EXPECT_HAS(over.output, obj + ": needs 400,000 triangles after triangulation, over the limit of 1,000 (raise it with --max-triangles)");
  const CliResult mem = run_cli({"render", obj, "--size", "8x8", "--max-memory-mb", "16", "-o", p("a.png")});
  EXPECT_EQ(mem.exit_code, 3) << mem.describe();
  EXPECT_HAS(mem.output, obj + ": loading 400,000 triangles needs about 77 MiB, over the limit of 16 MiB (raise it with --max-memory-mb)");
  const CliResult ok = run_cli({"render", obj, "--size", "8x8", "--max-triangles", "400000", "-o", p("a.png")}, 60.0);
  EXPECT_EQ(ok.exit_code, 0) << ok.describe();
  EXPECT_LT(over.max_rss_kb * 2, ok.max_rss_kb) << "the refusal used as much memory as the load";
  EXPECT_LT(mem.max_rss_kb * 2, ok.max_rss_kb);
  EXPECT_LT(over.seconds, ok.seconds);
}

// A file over --max-file-mb is refused from stat(), never read.
TEST_F(CliLimits, FileSizeIsCheckedBeforeReading) {
  const std::string obj = many_triangles("big.obj", 300000);  // 2,400,024 bytes
  CliResult r = run_cli({"render", obj, "--size", "8x8", "--max-file-mb", "1", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_HAS(r.output, obj + ": is 2,400,024 bytes, over the limit of 1,048,576 bytes (raise it with --max-file-mb)");
  r = run_cli({"render", obj, "--size", "8x8", "--max-file-mb", "2.3", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
}

TEST_F(CliLimits, LineLength) {
  const std::string obj = write("line.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n# " + std::string(4998, 'x') + "\nf 1 2 3\n");
  CliResult r = run_cli({"render", obj, "--size", "8x8", "--max-line", "4096", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_HAS(r.output, obj + ":4: line is 5,000 bytes long, over the limit of 4,096 bytes (raise it with --max-line)");
  r = run_cli({"render", obj, "--size", "8x8", "--max-line", "5000", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
}

TEST_F(CliLimits, CornersPerFace) {
  std::string text, face = "f";
  for (int i = 0; i < 2000; ++i) {
    const double a = 6.283185307179586 * i / 2000;
    text.append("v ").append(std::to_string(std::cos(a))).append(" ").append(std::to_string(std::sin(a))).append(" 0\n");
    face.append(" ").append(std::to_string(i + 1));  // (appends: GCC 12 -Wrestrict misfires on " " + string)
  }
  const std::string obj = write("wide.obj", text + face + "\n");
  CliResult r = run_cli({"render", obj, "--size", "8x8", "-o", p("a.png")});  // default 1024
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_HAS(r.output, obj + ":2001: face has 2,000 corners, over the limit of 1,024 (raise it with --max-corners)");
  r = run_cli({"render", obj, "--size", "8x8", "--max-corners", "2000", "-o", p("a.png")});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
}

// A limit flag that would switch its limit off or overflow is a usage error.
TEST_F(CliLimits, LimitFlagsAreParsedStrictly) {
  const std::vector<std::vector<std::string>> bad = {
      {"--max-size", "0"},         {"--max-size", "-1"},         {"--max-size", "40000"},
      {"--max-triangles", "-1"},   {"--max-triangles", "1e9"},   {"--max-triangles", "0"},
      {"--max-file-mb", "0"},      {"--max-file-mb", "nan"},     {"--max-file-mb", "-5"},
      {"--max-memory-mb", "inf"},  {"--max-memory-mb", "1e300"}, {"--max-line", "0x10"},
      {"--max-corners", "2"},      {"--max-corners", "1,5"},     {"--threads", "99999"},
  };
  for (const auto& flag : bad) {
    const CliResult r = run_cli({"render", flag[0], flag[1], "-o", p("a.png")});
    EXPECT_EQ(r.exit_code, 2) << flag[0] << " " << flag[1] << ": " << r.describe();
    EXPECT_HAS(r.output, flag[0] + ":");
    EXPECT_FALSE(fs::exists(p("a.png")));
  }
}

// SIGKILL at many points of a big render: the target is either absent or a
// complete image of the right size, never a truncated one. Without an older
// image no other file is ever left (the writer fills an unnamed O_TMPFILE
// and links it in as the target only when complete). With an older image it
// is either the old one or the new one; replacing needs a rename from a
// temporary name, and a kill after linking that name and before the rename
// has taken effect leaves it beside the untouched old image, holding the
// complete new one (no system call can replace a file with an unnamed one):
// that case is accepted only in that form, and counted.
TEST_F(CliLimits, KilledRenderLeavesNoTruncatedImage) {
  const std::string target = p("big.pfm"), old = p("old-keep.pfm");
  const std::vector<std::string> args = {"render", "--size", "1600x1600", "--threads", "2", "-o", target};
  // How long a full run takes here (sanitizers make it much slower).
  const CliResult full = run_cli(args, 120.0);
  ASSERT_EQ(full.exit_code, 0) << full.describe();
  const auto read_bytes = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string new_bytes = read_bytes(target);  // every run renders the same bytes
  ASSERT_GT(new_bytes.size(), 1600u * 1600u * 12u);
  // The older image differs from the new one (its last sample is 0.5), so
  // "the old one" and "the new one" can be told apart.
  std::string old_bytes = new_bytes;
  const float half = 0.5f;
  std::memcpy(&old_bytes[old_bytes.size() - 4], &half, 4);  // PFM: little-endian floats (scale -1)
  ASSERT_NE(old_bytes, new_bytes);
  fs::remove(target);
  { std::ofstream(old, std::ios::binary) << old_bytes; }
  ASSERT_EQ(shadelab::read_image(old).width, 1600);
  int leftovers = 0;
  auto check = [&](double at, bool had_old) {
    SCOPED_TRACE("killed at " + std::to_string(at) + " s of " + std::to_string(full.seconds));
    std::vector<std::string> entries;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path() != old && e.path() != target) entries.push_back(e.path().filename().string());
    if (!fs::exists(target)) {
      EXPECT_FALSE(had_old) << "the old image was removed";
      EXPECT_TRUE(entries.empty()) << "left behind: " << entries.front();
      return;
    }
    const std::string now = read_bytes(target);
    const bool is_new = now == new_bytes, is_old = now == old_bytes;
    EXPECT_TRUE(is_new || (had_old && is_old)) << "the target is neither the old nor the complete new image ("
                                               << now.size() << " bytes)";
    if (entries.empty()) return;
    // Only the window between linkat and rename, replacing an older image.
    ASSERT_TRUE(had_old) << "left behind with no older image: " << entries.front();
    ASSERT_EQ(entries.size(), 1u) << "more than one file left behind";
    EXPECT_EQ(entries.front().rfind(".big.pfm.", 0), 0u) << "unexpected file " << entries.front();
    EXPECT_TRUE(is_old) << "a temporary file beside a target that was already replaced";
    EXPECT_TRUE(read_bytes(p(entries.front())) == new_bytes) << "the temporary file left behind is not the complete new image";
    ++leftovers;
    fs::remove(p(entries.front()));
  };
  for (double f : {0.2, 0.5, 0.8, 0.9, 0.95, 0.99}) {
    const double at = f * full.seconds;
    fs::remove(target);
    run_cli(args, 120.0, at);
    check(at, false);
    fs::copy_file(old, target, fs::copy_options::overwrite_existing);  // a complete older image in place
    run_cli(args, 120.0, at);
    check(at, true);
  }
  // The window is a few milliseconds at the end of a run of a third of a
  // second (about one kill in 36 lands in it here): more than two of the
  // six replacing kills in it would mean a wider one.
  EXPECT_LE(leftovers, 2);
  if (leftovers > 0)
    std::printf("  NOTE: %d of 6 kills of a replacing render landed between linkat and rename (complete file left)\n",
                leftovers);
}

}  // namespace

// The library refuses a thread count OpenMP cannot start (the CLI flags check
// it first; this is for API users).
TEST(Limits, RendererRefusesThreadCountsOutOfRange) {
  shadelab::Scene scene;
  scene.mesh = shadelab::make_uv_sphere(glm::vec3(0.0f), 1.0f, 8, 4);
  scene.camera.eye = glm::vec3(0.0f, 0.0f, 3.0f);
  for (const int threads : {-1, shadelab::kMaxThreads + 1, 100000}) {
    shadelab::RenderSettings s;
    s.width = 8, s.height = 8, s.threads = threads;
    EXPECT_THROW(shadelab::render(scene, s), std::invalid_argument) << threads;
  }
  shadelab::RenderSettings ok;
  ok.width = 8, ok.height = 8, ok.threads = 3;
  EXPECT_NO_THROW(shadelab::render(scene, ok));
}
