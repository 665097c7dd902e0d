// The library's layers (docs/architecture.md): every #include in src/ and
// include/ names a file of its own layer or of a lower one. The order is
// the real dependency order of the code:
//
//   core < illumination < pipeline < analytic < gen < io < report < lab < serve < cli
//
// A file's layer is its folder under src/ (src/lab/studies/ is lab), or for
// a public header its folder under include/shadelab/ (lab/, report/) or, for
// the flat headers, the table below. A new flat public header must be given
// a layer here; the test fails until it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, 10> kLayers = {"core", "illumination", "pipeline", "analytic", "gen",
                                                 "io",   "report",       "lab",      "serve",    "cli"};

// The public headers in include/shadelab/ itself: what an embedder uses.
const std::map<std::string, std::string> kFlatHeaderLayer = {
    {"camera.h", "core"},       {"cpu_dispatch.h", "core"},  {"error.h", "core"},
    {"frame.h", "core"},        {"light.h", "core"},         {"limits.h", "core"},
    {"material.h", "core"},     {"mesh.h", "core"},          {"scene.h", "core"},
    {"texture.h", "core"},      {"version.h", "core"},       {"illumination.h", "illumination"},
    {"illumination_model.h", "illumination"},                {"model_math.h", "illumination"},
    {"shade_kernel.h", "illumination"},                      {"render.h", "pipeline"},
    {"analytic.h", "analytic"}, {"generators.h", "gen"},     {"lod.h", "gen"},
    {"image_io.h", "io"},       {"obj_loader.h", "io"},      {"obj_writer.h", "io"},
    {"scene_file.h", "io"},     {"texture_file.h", "io"},    {"diff.h", "lab"},
};

int rank_of(const std::string& layer) {
  for (std::size_t i = 0; i < kLayers.size(); ++i)
    if (layer == kLayers[i]) return static_cast<int>(i);
  return -1;
}

// The layer of a path below include/shadelab/ ("lab/bench.h", "render.h").
std::optional<std::string> public_header_layer(const std::string& rel) {
  const std::size_t slash = rel.find('/');
  if (slash != std::string::npos) {
    const std::string dir = rel.substr(0, slash);
    if (rank_of(dir) >= 0) return dir;
    return std::nullopt;
  }
  const auto it = kFlatHeaderLayer.find(rel);
  if (it == kFlatHeaderLayer.end()) return std::nullopt;
  return it->second;
}

// The layer of a path below src/ ("pipeline/rasterizer.h").
std::optional<std::string> source_layer(const std::string& rel) {
  const std::size_t slash = rel.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string dir = rel.substr(0, slash);
  if (rank_of(dir) >= 0) return dir;
  return std::nullopt;
}

struct Include {
  int line = 0;
  std::string target;
};

std::vector<Include> project_includes(const fs::path& file) {
  static const std::regex kInclude(R"re(^\s*#\s*include\s*[<"]([^>"]+)[>"])re");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    std::smatch m;
    if (std::regex_search(text, m, kInclude)) out.push_back({n, m[1].str()});
  }
  return out;
}

bool is_code(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".h" || e == ".hpp" || e == ".cpp";
}

struct Violation {
  std::string where, what;
};

// Every include of every code file below `root` (src/ or include/shadelab/)
// checked against the layer order; a file or included header with no layer
// is reported too, so the table cannot silently fall behind.
std::vector<Violation> check_tree(const fs::path& root, bool public_tree, const fs::path& src_root) {
  std::vector<Violation> bad;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file() || !is_code(entry.path())) continue;
    const std::string rel = fs::relative(entry.path(), root).generic_string();
    const std::optional<std::string> own = public_tree ? public_header_layer(rel) : source_layer(rel);
    if (!own) {
      bad.push_back({rel, "has no layer (give it one in test_layers.cpp's table or move it to a layer folder)"});
      continue;
    }
    const fs::path dir = entry.path().parent_path();
    for (const Include& inc : project_includes(entry.path())) {
      std::optional<std::string> theirs;
      if (inc.target.starts_with("shadelab/")) {
        theirs = public_header_layer(inc.target.substr(9));
        if (!theirs) {
          bad.push_back({rel + ":" + std::to_string(inc.line), "includes " + inc.target + ", a public header with no layer"});
          continue;
        }
      } else if (fs::exists(src_root / inc.target) && source_layer(inc.target)) {
        theirs = source_layer(inc.target);
      } else if (fs::exists(dir / inc.target)) {
        theirs = own;  // a file beside this one, or a generated one: the same folder
      } else {
        continue;  // a system or third-party header
      }
      if (rank_of(*theirs) > rank_of(*own))
        bad.push_back({rel + ":" + std::to_string(inc.line),
                       "(" + *own + ") includes " + inc.target + " (" + *theirs + "), a higher layer"});
    }
  }
  return bad;
}

TEST(Layers, IncludesRunDown) {
  const fs::path source = SHADELAB_SOURCE_DIR;
  if (!fs::is_directory(source / "src") || !fs::is_directory(source / "include" / "shadelab"))
    GTEST_SKIP() << "SKIPPED: the source tree is not at " << source;
  std::vector<Violation> bad = check_tree(source / "src", false, source / "src");
  for (Violation& v : check_tree(source / "include" / "shadelab", true, source / "src")) {
    v.where = "include/shadelab/" + v.where;
    bad.push_back(std::move(v));
  }
  std::ostringstream report;
  for (const Violation& v : bad) report << "  " << v.where << ": " << v.what << "\n";
  EXPECT_TRUE(bad.empty()) << "includes that run up a layer (order: core < illumination < pipeline < analytic"
                              " < gen < io < report < lab < serve < cli):\n"
                           << report.str();
}

// The checker itself, on a scratch tree: an include running up a layer, a
// file outside every layer and an unknown public header are each reported;
// includes running down or sideways within a layer are not.
TEST(Layers, CheckerReportsAnIncludeRunningUp) {
  const fs::path root = fs::temp_directory_path() / ("shadelab_layers_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(root);
  const auto write = [&](const std::string& rel, const std::string& text) {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  };
  write("src/core/a.cpp", "#include \"lab/b.h\"\n#include \"core/c.h\"\n#include <vector>\n");
  write("src/lab/b.h", "#include \"shadelab/render.h\"\n#include \"shadelab/report/chart.h\"\n");
  write("src/core/c.h", "#include \"shadelab/lab/bench.h\"\n");
  write("src/misc/d.cpp", "");
  write("include/shadelab/e.h", "#include \"shadelab/nowhere.h\"\n");
  const std::vector<Violation> src = check_tree(root / "src", false, root / "src");
  const std::vector<Violation> pub = check_tree(root / "include" / "shadelab", true, root / "src");
  fs::remove_all(root);
  std::vector<std::string> where;
  for (const Violation& v : src) where.push_back(v.where);
  std::sort(where.begin(), where.end());
  EXPECT_EQ(where, (std::vector<std::string>{"core/a.cpp:1", "core/c.h:1", "misc/d.cpp"}));
  ASSERT_EQ(pub.size(), 1u);  // e.h itself has no layer; its include is not looked at
  EXPECT_EQ(pub[0].where, "e.h");
}

}  // namespace
