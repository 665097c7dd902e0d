// The adversarial corpus (tests/corpus/cases.json) through the real CLI,
// one CTest per case: exit code, message fragments naming the file (and
// line), no crash, at most 10 s each, no partial or stray output file, and
// finite pixels in every image a successful run writes. Plus every real
// model in ../shared/models in every mode through the CLI, with only the
// documented warnings.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "black_png.h"
#include "corpus/run_cli.h"
#include "scratch.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"
#include "shadelab/obj_loader.h"

namespace fs = std::filesystem;
using nlohmann::json;
using shadelab::testing::CliResult;
using shadelab::testing::run_cli;
using shadelab::testing::read_file;

namespace {

const fs::path kCorpus = fs::path(SHADELAB_SOURCE_DIR) / "tests" / "corpus";

struct Case {
  std::string name;
  json spec;
};

// gtest prints a parameter when a test fails; the name is enough.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> load_cases() {
  std::ifstream in(kCorpus / "cases.json");
  if (!in) return {};
  const json doc = json::parse(in);
  std::vector<Case> out;
  for (const json& c : doc.at("cases")) out.push_back({c.at("name").get<std::string>(), c});
  return out;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}


// Everything under `dir` (names relative to it) with its bytes; symlinks by target.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path rel = fs::relative(it->path(), dir);
    if (it->is_symlink()) {
      out[rel.string()] = "symlink:" + fs::read_symlink(it->path()).string();
    } else if (it->is_regular_file()) {
      out[rel.string()] = read_file(it->path());
    } else {
      out[rel.string()] = "(special)";
    }
  }
  return out;
}

// A successful run's file must be complete and sane.
void check_output_file(const std::string& path) {
  SCOPED_TRACE(path);
  ASSERT_TRUE(fs::is_regular_file(path)) << "missing output";
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".obj") {
    const shadelab::ObjLoadResult r = shadelab::load_obj(path);
    EXPECT_GT(r.mesh.triangle_count(), 0u);
    EXPECT_TRUE(r.warnings.empty());
    return;
  }
  if (ext == ".hdr") {
    EXPECT_EQ(read_file(path).rfind("#?RADIANCE", 0), 0u);
    return;
  }
  shadelab::Image img;
  ASSERT_NO_THROW(img = shadelab::read_image(path));
  ASSERT_GT(img.width, 0);
  const bool depth = path.find("depth") != std::string::npos || fs::path(path).filename() == "d.pfm";
  std::size_t bad = 0;
  for (const glm::vec3& px : img.rgb)
    for (int c = 0; c < 3; ++c) {
      const float v = px[c];
      if (!std::isfinite(v) || (depth && (v < 0.0f || v > 1.0f))) ++bad;
    }
  EXPECT_EQ(bad, 0u) << "NaN/Inf pixels" << (depth ? " or depth outside [0,1]" : "");
}

class CorpusCase : public ::testing::TestWithParam<Case> {
 protected:
  fs::path work;
  void TearDown() override {
    if (work.empty()) return;
    std::error_code ec;
    // Undo chmod 000 so the copy can be removed.
    for (auto it = fs::recursive_directory_iterator(work, ec); it != fs::recursive_directory_iterator(); it.increment(ec))
      if (!it->is_symlink()) fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(work, ec);
  }
};

TEST_P(CorpusCase, BehavesAsListed) {
  const Case& tc = GetParam();
  const json& spec = tc.spec;
  if (spec.value("skip_if_root", false) && ::geteuid() == 0)
    GTEST_SKIP() << "running as root: file permissions do not apply";

  work = fs::temp_directory_path() / ("shadelab-corpus-" + std::to_string(::getpid()) + "-" + tc.name);
  fs::remove_all(work);
  const fs::path c = work / "c", outdir = work / "out";
  fs::create_directories(outdir);
  fs::copy(kCorpus, c, fs::copy_options::recursive);
  const std::string out = (outdir / (tc.name + ".pfm")).string();
  auto expand = [&](std::string s) {
    s = replace_all(s, "{c}", c.string());
    s = replace_all(s, "{outdir}", outdir.string());
    s = replace_all(s, "{out}", out);
    return s;
  };
  // A setup path is relative to the corpus copy unless it names {outdir}.
  auto place = [&](const std::string& p) {
    const std::string e = expand(p);
    return fs::path(e).is_absolute() ? fs::path(e) : c / e;
  };

  for (const json& step : spec.value("setup", json::array())) {
    if (step.contains("mkdir")) {
      fs::create_directories(place(step["mkdir"]));
    } else if (step.contains("fifo")) {
      ASSERT_EQ(::mkfifo(place(step["fifo"]).c_str(), 0644), 0) << step;
    } else if (step.contains("symlink")) {
      fs::create_symlink(step["symlink"][0].get<std::string>(), place(step["symlink"][1]));
    } else if (step.contains("chmod")) {
      ASSERT_EQ(::chmod(place(step["chmod"][0]).c_str(), std::stoi(step["chmod"][1].get<std::string>(), nullptr, 8)), 0);
    } else if (step.contains("copy")) {
      fs::copy_file(place(step["copy"][0]), place(step["copy"][1]));
    } else if (step.contains("black_png")) {  // [path, width, height, channels]: a decompression bomb, made here
      const json& b = step["black_png"];
      ASSERT_TRUE(shadelab::testing::write_black_png(place(b[0]).string(), b[1].get<std::uint32_t>(), b[2].get<std::uint32_t>(),
                                                     b[3].get<int>()))
          << step;
    } else if (step.contains("write")) {
      std::ofstream f(place(step["write"]), std::ios::binary);
      for (const json& part : step["parts"])
        for (int i = 0; i < part[1].get<int>(); ++i) f << part[0].get<std::string>();
    } else {
      FAIL() << "unknown setup step " << step;
    }
  }

  std::vector<std::string> args;
  for (const json& a : spec.at("args")) args.push_back(expand(a.get<std::string>()));
  const auto before = snapshot(outdir);
  const double max_seconds = spec.value("max_seconds", 10.0);
  const CliResult r = run_cli(args, std::max(10.0, max_seconds));
  std::string cmdline = "shadelab";
  for (const auto& a : args) cmdline += " " + a;
  SCOPED_TRACE(cmdline + "\n" + r.describe());

  ASSERT_FALSE(r.timed_out) << "hung (> " << std::max(10.0, max_seconds) << " s)";
  ASSERT_EQ(r.signal, 0) << "crashed";
  EXPECT_EQ(r.exit_code, spec.at("exit").get<int>());
  EXPECT_LE(r.seconds, max_seconds);
  if (spec.contains("max_rss_mb")) {
    EXPECT_LE(r.max_rss_kb / 1024, spec["max_rss_mb"].get<long>());
  }
  for (const json& f : spec.at("expect")) {
    const std::string frag = expand(f.get<std::string>());
    EXPECT_NE(r.output.find(frag), std::string::npos) << "expected in the output: " << frag;
  }
  // Sanitizer reports go to stderr: any is a failure, whatever the exit code.
  for (const char* marker : {"runtime error:", "AddressSanitizer", "LeakSanitizer"})
    EXPECT_EQ(r.output.find(marker), std::string::npos) << marker;

  std::size_t warnings = 0;
  for (std::size_t p = 0; (p = r.output.find("shadelab: warning:", p)) != std::string::npos; ++p) ++warnings;
  if (spec.contains("warnings") || r.exit_code == 0) {
    EXPECT_EQ(warnings, spec.value("warnings", 0u));
  }

  const auto after = snapshot(outdir);
  if (r.exit_code == 0 || (r.exit_code == 1 && args[0] == "diff")) {
    std::vector<std::string> outputs;
    if (spec.contains("outputs")) {
      for (const json& o : spec["outputs"]) outputs.push_back(expand(o.get<std::string>()));
    } else if (args[0] == "render") {
      outputs.push_back(out);
    }
    std::set<std::string> expected_names;
    for (const auto& [name, bytes] : before) expected_names.insert(name);
    for (const std::string& o : outputs) {
      check_output_file(o);
      expected_names.insert(fs::relative(o, outdir).string());
    }
    std::set<std::string> names;
    for (const auto& [name, bytes] : after) names.insert(name);
    EXPECT_EQ(names, expected_names) << "stray files (temporaries?) in the output folder";
  } else {
    // Failed: nothing written, nothing replaced, no temporary left behind.
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(after == before) << "the output folder changed although the run failed";
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusCase, ::testing::ValuesIn(load_cases()), case_name);

// The table is complete: every file in the corpus is used by some case, so
// nothing there is dead weight or untested.
TEST(CorpusTable, EveryCorpusFileIsUsed) {
  const std::string table = read_file(kCorpus / "cases.json");
  ASSERT_FALSE(table.empty()) << "tests/corpus/cases.json missing";
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kCorpus).string();
    if (rel == "cases.json" || rel == "README.md" || rel == "run_cli.h" || rel.rfind("clipping/", 0) == 0) continue;
    // Files of an MTL case folder are reached through its model.obj.
    const bool used = table.find("{c}/" + rel) != std::string::npos || table.find("\"" + rel + "\"") != std::string::npos ||
                      (rel.rfind("mtl/", 0) == 0 &&
                       table.find("{c}/" + fs::path(rel).parent_path().string() + "/model.obj") != std::string::npos) ||
                      (rel == "mtl/outside.mtl" && table.find("../outside.mtl") != std::string::npos) ||
                      (rel == "mtl/outside.png" && table.find("../outside.png") != std::string::npos);
    EXPECT_TRUE(used) << rel << " is in no case of cases.json";
  }
}

// ---------------------------------------------------------------------------
// Near-plane clipping of a triangle whose far vertex is many orders of
// magnitude beyond the near distance (fuzz_raster's first finding: in float
// the clipped vertex landed at w = 0 and to_screen cast NaN to int; in a
// release build the triangle vanished). Fixed by clipping in double and
// dropping rounding-level pieces (src/pipeline, d16dbe0 and before).

// Pixels covered when rendering tests/corpus/clipping/<obj> (or `text`)
// looking down -Z from the origin, near 0.1.
std::size_t covered_pixels(const std::string& obj_text, const std::string& far, std::string* output) {
  const fs::path dir = fs::temp_directory_path() / ("shadelab-clip-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string obj = (dir / "t.obj").string(), cov = (dir / "cov.png").string();
  std::ofstream(obj) << obj_text;
  const CliResult r = run_cli({"render", obj, "--eye", "0,0,0", "--target", "0,0,-1", "--near", "0.1", "--far", far,
                               "--size", "64x48", "-o", (dir / "c.pfm").string(), "--coverage", cov});
  *output = r.describe();
  std::size_t covered = 0;
  if (r.exit_code == 0)
    for (const glm::vec3& px : shadelab::read_image(cov).rgb) covered += px.r > 0.5f;
  fs::remove_all(dir);
  return covered;
}

// The triangle covers the bottom third of the 64x48 image (rows 32..47)
// wherever its far vertex is, up to the loader's 1e15.
TEST(NearClipping, TriangleWithAFarVertexIsDrawnWhateverTheDistance) {
  const std::string control = read_file(kCorpus / "clipping" / "clip_far_vertex_control.obj");
  const std::string far = read_file(kCorpus / "clipping" / "clip_far_vertex.obj");
  ASSERT_NE(far.find("v 0 0 -1e7"), std::string::npos);
  std::string out;
  EXPECT_EQ(covered_pixels(control, "2e5", &out), 1024u) << out;
  EXPECT_EQ(out.find("runtime error"), std::string::npos) << out;
  EXPECT_EQ(covered_pixels(far, "2e7", &out), 1024u) << out;
  EXPECT_EQ(out.find("runtime error"), std::string::npos) << out;
  for (const char* e : {"1e10", "1e13", "1e15"}) {
    SCOPED_TRACE(e);
    const std::string text = "v 0 0 -" + std::string(e) + "\nv -1 0.5 1\nv 1 0.5 1\nf 1 2 3\n";
    EXPECT_EQ(covered_pixels(text, "2" + std::string(e), &out), 1024u) << out;
    EXPECT_EQ(out.find("runtime error"), std::string::npos) << out;
  }
}

// ---------------------------------------------------------------------------
// Thread counts: libgomp keeps per-thread start data on the stack and
// segfaulted from ~100,000 threads (`convergence --threads 100000`, found
// by probing). Every command with the flag refuses it as a usage error, and
// the Renderer itself refuses it (RenderSettings::threads <= kMaxThreads).
TEST(Threads, HugeThreadCountIsAUsageErrorInEveryCommand) {
  const fs::path dir = fs::temp_directory_path() / ("shadelab-threads-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "x").string();
  const std::vector<std::vector<std::string>> commands = {
      {"render", "--size", "8x8", "-o", out + ".png", "--threads", "100000"},
      {"convergence", "--levels", "8", "--size", "8x8", "--threads", "100000"},
      {"study", "grazing", "--out", out, "--threads", "100000"},
      {"bench", "--quick", "--out", out, "--threads", "100000"},
      {"compare", "--shape", "sphere:0,0,0,1", "-o", out + ".svg", "--threads", "100000"},
  };
  for (const auto& args : commands) {
    SCOPED_TRACE(args[0]);
    const CliResult r = run_cli(args, 30.0);
    EXPECT_EQ(r.signal, 0) << r.describe();
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_NE(r.output.find("--threads: must be in [0, 1024], got 100000"), std::string::npos) << r.describe();
  }
  EXPECT_FALSE(fs::exists(out + ".png"));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// The real models, through the CLI, in every mode.

// The warnings the real models are known to produce (docs/robustness.md):
// each (file, fragment, how many lines have it). The shared models' texture
// files are absent on purpose, so their map_Kd lines dangle.
struct ExpectedWarning {
  const char* file;
  const char* fragment;
  std::size_t lines;
};
const ExpectedWarning kExpectedWarnings[] = {
    {"sportsCar.obj", "sportsCar.mtl:336: material 'Winker_Mat': Ka '0.0000c' is not a number", 1},
    {"spider.obj", "spider.obj:1560: normal (vn) has zero length", 1},
    {"spider.obj", ": No such file or directory; using Kd", 5},
    {"teapot.obj", "material 'default': map_Kd 'default.png': ", 1},
};

// (model, mode) pairs, one test each (a big model under ASan takes ~20 s a mode).
using ModelMode = std::pair<std::string, std::string>;

std::vector<ModelMode> shared_models() {
  std::vector<std::string> models;
  std::error_code ec;
  const fs::path root(SHADELAB_SHARED_MODELS);
  if (fs::is_directory(root, ec))
    for (const auto& e : fs::recursive_directory_iterator(root, ec))
      if (e.path().extension() == ".obj") models.push_back(e.path().string());
  std::sort(models.begin(), models.end());
  std::vector<ModelMode> out;
  for (const auto& m : models)
    for (const char* mode : {"mask", "flat", "gouraud", "phong"}) out.emplace_back(m, mode);
  if (out.empty()) out.emplace_back("", "");  // one test that skips loudly
  return out;
}

class RealModelCli : public ::testing::TestWithParam<ModelMode> {};

TEST_P(RealModelCli, RendersWithOnlyExpectedWarnings) {
  const auto& [model, mode] = GetParam();
  if (model.empty()) GTEST_SKIP() << "SKIPPED: " << SHADELAB_SHARED_MODELS << " not found; real models not tested";
  const fs::path dir = fs::temp_directory_path() / ("shadelab-realcli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string name = fs::path(model).filename().string();
  const std::string color = (dir / "c.pfm").string(), depth = (dir / "depth.pfm").string(), cov = (dir / "cov.png").string();
  const CliResult r =
      run_cli({"render", model, "--mode", mode, "--size", "96x72", "-o", color, "--depth", depth, "--coverage", cov}, 100.0);
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  std::vector<const ExpectedWarning*> expected;
  for (const ExpectedWarning& w : kExpectedWarnings)
    if (name == w.file) expected.push_back(&w);
  std::vector<std::size_t> seen(expected.size(), 0);
  std::size_t pos = 0;
  while ((pos = r.output.find("shadelab: warning:", pos)) != std::string::npos) {
    const std::string line = r.output.substr(pos, r.output.find('\n', pos) - pos);
    bool known = false;
    for (std::size_t k = 0; k < expected.size() && !known; ++k)
      if (line.find(expected[k]->fragment) != std::string::npos) ++seen[k], known = true;
    EXPECT_TRUE(known) << "unexpected: " << line;
    ++pos;
  }
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(seen[k], expected[k]->lines) << "the documented warning is gone or repeated: " << expected[k]->fragment;
  for (const char* marker : {"runtime error:", "AddressSanitizer", "LeakSanitizer"})
    EXPECT_EQ(r.output.find(marker), std::string::npos) << marker;
  check_output_file(color);
  check_output_file(depth);
  const shadelab::Image c = shadelab::read_image(cov);
  std::size_t covered = 0;
  for (const glm::vec3& px : c.rgb) covered += px.r > 0.5f;
  EXPECT_GT(covered, c.rgb.size() / 50) << "the framed model covers almost nothing";
  fs::remove_all(dir);
}

std::string model_name(const ::testing::TestParamInfo<ModelMode>& info) {
  if (info.param.first.empty()) return "absent";
  std::string n = fs::path(info.param.first).stem().string() + "_" + info.param.second;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Shared, RealModelCli, ::testing::ValuesIn(shared_models()), model_name);

}  // namespace
