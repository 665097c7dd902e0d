// `shadelab bench` and `shadelab compare`: the sweep's rows, CSV and JSON,
// the equal-error analysis, exit codes, and the contact sheets (captions,
// base64, PNG text chunks). Speed is measured by the sweep, never asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_shell.h"
#include "scratch.h"
#include "shadelab/lab/bench.h"
#include "shadelab/report/contact_sheet.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace fs = std::filesystem;
using namespace shadelab;

using shadelab::testing::run_shell;
using shadelab::testing::ShellRun;
using shadelab::testing::read_file;

namespace {



std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) f.push_back(cur), cur.clear();
    else cur += c;
  }
  f.push_back(cur);
  return f;
}

std::string model(const std::string& name) { return (fs::path(SHADELAB_SOURCE_DIR) / "models" / name).string(); }

using BenchCli = shadelab::testing::ScratchDirTest;
using CompareCli = shadelab::testing::ScratchDirTest;

BenchConfig tiny_config() {
  BenchConfig c;
  c.preset = "test";
  c.shapes = {bench_shape("sphere", {8, 16, 32})};
  c.sizes = {{64, 48}};
  c.rigs = {"reference"};
  c.warmup = 0, c.frames = 1, c.threads = 1;
  return c;
}

BenchRow row(Shading m, std::uint64_t tris, double rmse, double ms, int level) {
  BenchRow r;
  r.shape = "sphere", r.rig = "reference", r.width = 10, r.height = 10;
  r.mode = m, r.triangles = tris, r.rmse = rmse, r.ms_median = ms, r.level = level;
  return r;
}

}  // namespace

TEST(BenchPreset, QuickIsASmallGridOfSphereAndTorus) {
  const BenchConfig q = bench_preset("quick");
  ASSERT_EQ(q.shapes.size(), 2u);
  EXPECT_EQ(q.shapes[0].name, "sphere");
  EXPECT_EQ(q.shapes[1].name, "torus");
  EXPECT_LE(bench_point_count(q), 60u);
  EXPECT_EQ(q.modes.size(), 3u);
  // Default spans a few dozen to about a million triangles.
  const BenchConfig d = bench_preset("default");
  EXPECT_EQ(d.shapes[0].levels.front(), 8);
  EXPECT_EQ(d.shapes[0].levels.back(), 1024);
  EXPECT_THROW(bench_preset("nope"), UsageError);
  EXPECT_THROW(bench_shape("plane", {8}), UsageError);
  EXPECT_THROW(bench_rig("nope"), UsageError);
  for (const std::string& r : bench_rig_names()) EXPECT_FALSE(bench_rig(r).empty()) << r;
}

TEST(BenchSweep, RowsAreSaneAndPhongErrorFallsWithTessellation) {
  const BenchConfig c = tiny_config();
  std::size_t calls = 0;
  const std::vector<BenchRow> rows = run_bench(c, [&](const BenchProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 9u);
    EXPECT_EQ(p.done, calls);
  });
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(calls, 9u);
  for (const BenchRow& r : rows) {
    EXPECT_GT(r.triangles, 0u);
    EXPECT_GE(r.ms_median, r.ms_min);
    EXPECT_LE(r.ms_median, r.ms_max);
    EXPECT_GT(r.ms_min, 0.0);
    EXPECT_TRUE(std::isfinite(r.rmse));
    EXPECT_TRUE(std::isfinite(r.max_abs));
    EXPECT_TRUE(std::isfinite(r.psnr_db));
    EXPECT_TRUE(std::isfinite(r.highlight_rmse));
    EXPECT_GT(r.rmse, 0.0);
    EXPECT_LE(r.rmse, r.max_abs);
    EXPECT_GT(r.covered_pixels, 100u);
    EXPECT_EQ(r.pixels_shaded, r.covered_pixels);
    EXPECT_GT(r.highlight_pixels, 0u);
    EXPECT_LT(r.highlight_pixels, r.compared_pixels);
    EXPECT_EQ(r.lights, 2);
    EXPECT_EQ(r.threads, 1);
  }
  // Rows come level by level, flat, gouraud, phong within a level.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rows[3 * i].mode, Shading::flat);
    EXPECT_EQ(rows[3 * i + 2].mode, Shading::phong);
    EXPECT_LT(rows[3 * i + 2].rmse, rows[3 * i].rmse) << "Phong beats flat at level " << rows[3 * i].level;
    if (i) {
      EXPECT_LT(rows[3 * i + 2].rmse, rows[3 * (i - 1) + 2].rmse) << "Phong error falls with tessellation";
      EXPECT_GT(rows[3 * i].triangles, rows[3 * (i - 1)].triangles);
    }
  }
}

TEST(BenchSweep, ObjModelsAreTimedWithoutError) {
  BenchConfig c = tiny_config();
  c.shapes.clear();
  BenchShape b;
  b.analytic = false, b.spec = model("cube.obj"), b.name = "cube.obj";
  c.shapes.push_back(b);
  c.modes = {Shading::phong};
  const auto rows = run_bench(c);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].triangles, 12u);
  EXPECT_TRUE(std::isnan(rows[0].rmse));
  EXPECT_TRUE(std::isnan(rows[0].psnr_db));
  EXPECT_GT(rows[0].covered_pixels, 0u);
  const std::string csv = bench_csv(rows);
  const std::string line = csv.substr(csv.find('\n') + 1);
  const auto f = split_csv_line(line.substr(0, line.find('\n')));
  EXPECT_EQ(f[0], "cube.obj");
  EXPECT_EQ(f[8], "");  // rmse empty
  EXPECT_EQ(f[10], "");  // psnr empty
}

TEST(BenchSweep, RejectsAnEmptyGridAndBadCounts) {
  BenchConfig c = tiny_config();
  c.modes.clear();
  EXPECT_THROW(run_bench(c), UsageError);
  c = tiny_config();
  c.frames = 0;
  EXPECT_THROW(run_bench(c), UsageError);
  c = tiny_config();
  c.modes = {Shading::mask};
  EXPECT_THROW(run_bench(c), UsageError);
}

TEST(BenchEqualError, InterpolatesInLogLogBetweenTheLevelsAroundTheTarget) {
  const std::vector<BenchRow> rows = {row(Shading::gouraud, 100, 1e-2, 1.0, 10), row(Shading::gouraud, 10000, 1e-4, 100.0, 100),
                                      row(Shading::phong, 100, 1e-3, 2.0, 10), row(Shading::phong, 10000, 1e-5, 8.0, 100),
                                      row(Shading::flat, 100, 0.1, 1.0, 10), row(Shading::flat, 10000, 0.05, 3.0, 100)};
  const auto eq = equal_error(rows, {1e-3});
  ASSERT_EQ(eq.size(), 1u);
  const EqualErrorMode* g = eq[0].find(Shading::gouraud);
  const EqualErrorMode* p = eq[0].find(Shading::phong);
  const EqualErrorMode* f = eq[0].find(Shading::flat);
  ASSERT_TRUE(g && p && f);
  EXPECT_TRUE(g->reached);
  EXPECT_FALSE(g->at_coarsest);
  EXPECT_NEAR(g->triangles, 1000.0, 1e-6);
  EXPECT_NEAR(g->ms, 10.0, 1e-9);
  EXPECT_NEAR(g->level, std::sqrt(1000.0), 1e-9);
  EXPECT_TRUE(p->reached);
  EXPECT_TRUE(p->at_coarsest);
  EXPECT_EQ(p->triangles, 100.0);
  EXPECT_FALSE(f->reached);
  EXPECT_DOUBLE_EQ(f->best_rmse, 0.05);
}

TEST(BenchCsvJson, RequiredColumnsComeFirstAndJsonHasTheMachine) {
  const auto rows = run_bench(tiny_config());
  const std::string csv = bench_csv(rows);
  EXPECT_EQ(csv.rfind("shape,mode,triangles,width,height,ms_median,ms_min,ms_max,rmse,max_abs,psnr_db,", 0), 0u);
  const auto header = split_csv_line(csv.substr(0, csv.find('\n')));
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int n = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(split_csv_line(line).size(), header.size()) << line;
    ++n;
  }
  EXPECT_EQ(n, 9);
  const MachineInfo m = machine_info();
  const auto j = nlohmann::json::parse(bench_json(tiny_config(), rows, m, equal_error(rows, {0.01}), "shadelab bench --test"));
  EXPECT_EQ(j["command"], "shadelab bench --test");
  EXPECT_FALSE(j["machine"]["cpu"].get<std::string>().empty());
  EXPECT_GT(j["machine"]["cores"].get<int>(), 0);
  EXPECT_FALSE(j["machine"]["build_type"].get<std::string>().empty());
  EXPECT_FALSE(j["machine"]["compiler"].get<std::string>().empty());
  EXPECT_EQ(j["rows"].size(), 9u);
  EXPECT_TRUE(j["rows"][0]["rmse"].is_number());
  EXPECT_EQ(j["equal_error"].size(), 1u);
}

TEST_F(BenchCli, QuickSweepWritesCsvJsonAndCharts) {
  // The quick preset, shrunk further so the test stays fast.
  const ShellRun r = run_shell("bench --quick --sizes 64x48 --levels 8,16,32 --frames 1 --warmup 0 --threads 1 --model " +
                           model("cube.obj") + " --out " + p("out") + " --chart " + p("chart.svg"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("[ 21/21]"), std::string::npos) << "one progress line per point when stderr is not a terminal";
  const std::string csv = read_file(dir / "out" / "results.csv");
  const auto header = split_csv_line(csv.substr(0, csv.find('\n')));
  for (const char* col : {"shape", "mode", "triangles", "width", "height", "ms_median", "ms_min", "ms_max", "rmse", "max_abs", "psnr_db",
                          "ms_vertex", "ms_setup", "ms_raster", "ms_shade", "covered_pixels", "pixels_shaded", "highlight_rmse"})
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
  const auto col = [&](const char* name) { return std::find(header.begin(), header.end(), name) - header.begin(); };
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int rows = 0, model_rows = 0;
  while (std::getline(lines, line)) {
    const auto f = split_csv_line(line);
    ++rows;
    if (f[0] == "cube.obj") {
      ++model_rows;
      EXPECT_EQ(f[col("rmse")], "");
    } else {
      EXPECT_FALSE(f[col("rmse")].empty()) << line;
      EXPECT_EQ(f[col("rmse")].find("nan"), std::string::npos) << line;
      EXPECT_GT(std::stod(f[col("rmse")]), 0.0);
    }
    EXPECT_GT(std::stod(f[col("ms_median")]), 0.0);
    EXPECT_EQ(f[col("width")], "64");
  }
  EXPECT_EQ(rows, 2 * 3 * 3 + 3);
  EXPECT_EQ(model_rows, 3);

  const auto j = nlohmann::json::parse(read_file(dir / "out" / "results.json"));
  EXPECT_EQ(j["preset"], "quick");
  EXPECT_EQ(j["machine"]["threads"], 1);
  EXPECT_NE(j["command"].get<std::string>().find("bench --quick"), std::string::npos);
  EXPECT_EQ(j["rows"].size(), 21u);
  for (const auto& row : j["rows"])
    if (row["shape"] == "cube.obj") {
      EXPECT_TRUE(row["rmse"].is_null());
    }
  for (const char* f : {"error_vs_time.svg", "error_vs_time.png", "error_vs_triangles.svg", "error_vs_triangles.png",
                        "time_vs_triangles.svg", "highlight_error_vs_triangles.svg"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "out" / "charts")) << "two shapes: per-combination charts";
  EXPECT_TRUE(fs::exists(p("chart.svg")));
  EXPECT_TRUE(fs::exists(p("chart_triangles.svg")));
  EXPECT_NE(read_file(p("chart.svg")).find("Pareto front"), std::string::npos);
}

TEST_F(BenchCli, UsageErrorsExitTwoAndMissingModelsThree) {
  EXPECT_EQ(run_shell("bench --quick").code, 2) << "--out is required";
  for (const char* bad : {"--preset nope", "--quick --preset default", "--quick --modes mask", "--quick --levels 2",
                          "--quick --rigs nope", "--quick --sizes 0x5", "--quick --frames 0",
                          "--quick --bogus", "--quick --threads 100000", "--quick --target-rmse nan",
                          "--quick --highlight-threshold nan"})
    EXPECT_EQ(run_shell(std::string("bench ") + bad + " --out " + p("o")).code, 2) << bad;
  // An output type no writer takes is an output error (exit 4), as for every command's outputs.
  EXPECT_EQ(run_shell("bench --quick --chart c.pdf --out " + p("o")).code, 4);
  EXPECT_EQ(run_shell("bench --quick --model " + p("missing.obj") + " --out " + p("o")).code, 3);
  EXPECT_FALSE(fs::exists(p("o")));
}

// ---------------------------------------------------------------------------
// Contact sheets

TEST(CompareBase64, KnownVectorsAndRoundTrip) {
  auto enc = [](const std::string& s) { return base64_encode(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foob"), "Zm9vYg==");
  EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
  std::mt19937 rng(7);
  for (std::size_t n = 0; n < 70; ++n) {
    std::vector<std::uint8_t> data(n);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    const std::string e = base64_encode(data);
    EXPECT_EQ(e.size() % 4, 0u);
    EXPECT_EQ(base64_decode(e), data) << n;
  }
  EXPECT_EQ(base64_decode("Zm9v\nYmFy"), (std::vector<std::uint8_t>{'f', 'o', 'o', 'b', 'a', 'r'}));
  EXPECT_THROW(base64_decode("Zm9"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Zm9v!"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Zg==Zg=="), std::invalid_argument);
}

TEST(CompareSheet, PngTextChunksAndBoxFilter) {
  Image im;
  im.width = 3, im.height = 2;
  im.rgb.assign(6, glm::vec3(0.5f));
  const auto png = encode_png(im, {{"Title", "a sheet"}, {"Caption", "Phong\nL16"}});
  const auto text = png_text_chunks(png);
  ASSERT_EQ(text.size(), 2u);
  EXPECT_EQ(text[0].first, "Title");
  EXPECT_EQ(text[1].second, "Phong\nL16");
  // The PNG still decodes (the chunk CRCs are right).
  const fs::path tmp = fs::temp_directory_path() / ("shadelab_png_text_" + std::to_string(::getpid()) + ".png");
  write_file_atomic(tmp.string(), png.data(), png.size());
  const Image back = read_image(tmp.string());
  fs::remove(tmp);
  EXPECT_EQ(back.width, 3);
  EXPECT_NEAR(back.rgb[0].r, 128.0f / 255.0f, 1e-6f);

  Frame f;
  f.resize(4, 2);
  for (int x = 0; x < 4; ++x) f.color[f.index(x, 0)] = glm::vec3(float(x)), f.color[f.index(x, 1)] = glm::vec3(1.0f);
  const Image d = box_downsample(f, 2);
  ASSERT_EQ(d.width, 2);
  ASSERT_EQ(d.height, 1);
  EXPECT_FLOAT_EQ(d.rgb[0].r, (0 + 1 + 1 + 1) / 4.0f);
  EXPECT_FLOAT_EQ(d.rgb[1].r, (2 + 3 + 1 + 1) / 4.0f);
}

TEST(CompareSheet, SvgEmbedsEveryPanelAndEveryCaption) {
  ContactSheet s;
  s.title = "modes <&> terms";
  Image im;
  im.width = 8, im.height = 6;
  im.rgb.assign(48, glm::vec3(0.2f, 0.4f, 0.6f));
  s.rows = {{{im, "flat\n48 triangles"}, {im, "Gouraud"}}, {{}, {im, "|Phong - exact|\nRMSE 0.0100"}}};
  s.notes = {"a note"};
  const std::string svg = sheet_to_svg(s);
  for (const char* t : {"flat", "48 triangles", "Gouraud", "|Phong - exact|", "RMSE 0.0100", "a note", "modes &lt;&amp;&gt; terms"})
    EXPECT_NE(svg.find(std::string(">") + t + "</text>"), std::string::npos) << t;
  std::size_t images = 0, at = 0;
  while ((at = svg.find("data:image/png;base64,", at)) != std::string::npos) ++images, ++at;
  EXPECT_EQ(images, 3u);
  // The embedded PNG decodes to the panel's size.
  const std::size_t b = svg.find("base64,") + 7;
  const auto png = base64_decode(svg.substr(b, svg.find('"', b) - b));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ((png[16] << 24 | png[17] << 16 | png[18] << 8 | png[19]), 8);
  EXPECT_EQ((png[20] << 24 | png[21] << 16 | png[22] << 8 | png[23]), 6);
  const Image raster = sheet_to_image(s);
  EXPECT_GT(raster.width, 2 * 8);
  EXPECT_GT(raster.height, 2 * 6);
}

TEST_F(CompareCli, ShapeSheetHasModesExactAndHeatmapCaptions) {
  const ShellRun r = run_shell("compare --shape sphere:0,0,0,1 --levels 8 --size 48x36 --threads 1 -o " + p("s.svg"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string svg = read_file(p("s.svg"));
  for (const char* t : {"flat", "Gouraud", "Phong", "L8: 48 triangles", "exact (ray cast)", "|flat - exact|", "|Gouraud - exact|",
                        "|Phong - exact|"})
    EXPECT_NE(svg.find(std::string(">") + t + "</text>"), std::string::npos) << t;
  std::size_t images = 0, at = 0;
  while ((at = svg.find("<image ", at)) != std::string::npos) ++images, ++at;
  EXPECT_EQ(images, 4u + 3u) << "three modes + exact, three heatmaps";
}

TEST_F(CompareCli, PngSheetWithSsaaAndTermsSequence) {
  ASSERT_EQ(run_shell("compare " + model("sphere_16x8.obj") + " --terms-sequence --modes phong --ssaa 2 --size 40x30 --threads 1 -o " +
                    p("t.png")).code, 0);
  std::ifstream in(p("t.png"), std::ios::binary);
  const std::vector<std::uint8_t> png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> captions;
  for (const auto& [k, v] : png_text_chunks(png))
    if (k == "Caption") captions.push_back(v.substr(0, v.find('\n')));
  EXPECT_EQ(captions, (std::vector<std::string>{"unlit mask", "ambient", "+ diffuse", "+ specular"}));
  const Image im = read_image(p("t.png"));
  EXPECT_GT(im.width, 4 * 40);
  // Same scene via the SVG writer: panels are at --size, not the super-sampled size.
  ASSERT_EQ(run_shell("compare " + model("sphere_16x8.obj") + " --modes gouraud --ssaa 3 --size 40x30 -o " + p("t.svg")).code, 0);
  EXPECT_NE(read_file(p("t.svg")).find("width=\"40\" height=\"30\""), std::string::npos);
}

TEST_F(CompareCli, UsageErrorsExitTwoAndMissingInputThree) {
  EXPECT_EQ(run_shell("compare -o " + p("a.svg")).code, 2) << "neither model nor shape";
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --shape sphere:0,0,0,1 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --levels 8 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " -o " + p("a.jpg")).code, 4) << "an unsupported output type, as render";
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --modes flat,bogus -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --ssaa 0 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare --shape cone:1 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --eye 1,2 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --shininess nan -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --heatmap-scale nan -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj") + " --threads -3 -o " + p("a.svg")).code, 2);
  EXPECT_EQ(run_shell("compare " + model("cube.obj")).code, 2) << "-o is required";
  EXPECT_EQ(run_shell("compare " + p("missing.obj") + " -o " + p("a.svg")).code, 3);
  EXPECT_FALSE(fs::exists(p("a.svg")));
}
