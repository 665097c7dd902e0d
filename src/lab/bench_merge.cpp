// Sweeps over several machines: reading a `bench` output folder back and
// joining the shards of one sweep (`shadelab bench merge`). The shard rule
// and the canonical point order are bench_sweep.cpp's (BenchShard,
// bench_points); here a merge checks that the runs are one sweep, that no
// point is held twice, and lists the points no run holds.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "shadelab/lab/bench.h"
#include "shadelab/error.h"

namespace shadelab {
namespace {

using nlohmann::json;

glm::ivec2 size_from_text(const std::string& path, const std::string& text) {
  const std::size_t x = text.find('x');
  try {
    if (x != std::string::npos) return {std::stoi(text.substr(0, x)), std::stoi(text.substr(x + 1))};
  } catch (const std::exception&) {
  }
  throw InputError(path, 0, "config.sizes: '" + text + "' is not WxH");
}

Shading mode_from_text(const std::string& path, const std::string& text) {
  Shading m;
  if (!parse_shading(text, m) || m == Shading::mask) throw InputError(path, 0, "unknown shading mode '" + text + "'");
  return m;
}

BenchConfig config_from_json(const std::string& path, const json& j) {
  const json& c = j.at("config");
  BenchConfig out;
  out.preset = j.at("preset").get<std::string>();
  for (const json& s : c.at("shapes")) {
    BenchShape b;
    b.name = s.at("name").get<std::string>();
    b.spec = s.at("spec").get<std::string>();
    b.analytic = s.at("analytic").get<bool>();
    b.levels = s.at("levels").get<std::vector<int>>();
    if (b.analytic) {
      try {
        b.shape = parse_shape(b.spec);
      } catch (const std::exception& e) {
        throw InputError(path, 0, "config.shapes: '" + b.spec + "': " + e.what());
      }
    }
    out.shapes.push_back(b);
  }
  out.modes.clear();
  for (const json& m : c.at("modes")) out.modes.push_back(mode_from_text(path, m.get<std::string>()));
  for (const json& s : c.at("sizes")) out.sizes.push_back(size_from_text(path, s.get<std::string>()));
  out.rigs = c.at("rigs").get<std::vector<std::string>>();
  out.warmup = c.at("warmup_frames").get<int>();
  out.frames = c.at("timed_frames").get<int>();
  out.threads = c.at("threads_requested").get<int>();
  out.lighting = c.at("lighting").get<std::string>();
  out.highlight_threshold = c.at("highlight_threshold").get<double>();
  if (j.contains("shard")) {
    out.shard.index = j["shard"].at("index").get<int>();
    out.shard.count = j["shard"].at("count").get<int>();
    if (out.shard.count < 1 || out.shard.index < 1 || out.shard.index > out.shard.count)
      throw InputError(path, 0, "shard " + std::to_string(out.shard.index) + "/" + std::to_string(out.shard.count) + " is not K/N with 1 <= K <= N");
  }
  return out;
}

double number_or_nan(const json& v) { return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

BenchRow row_from_json(const std::string& path, const json& r) {
  if (!r.contains("point"))
    throw InputError(path, 0, "rows have no \"point\" index (written by a shadelab without --shard): run that sweep again");
  BenchRow o;
  o.point = r.at("point").get<std::size_t>();
  o.host = r.at("host").get<std::string>();
  o.cpu = r.at("cpu").get<std::string>();
  o.shape = r.at("shape").get<std::string>();
  o.shape_spec = r.at("shape_spec").get<std::string>();
  o.level = r.at("level").get<int>();
  o.mode = mode_from_text(path, r.at("mode").get<std::string>());
  o.triangles = r.at("triangles").get<std::uint64_t>();
  o.width = r.at("width").get<int>(), o.height = r.at("height").get<int>();
  o.rig = r.at("rig").get<std::string>();
  o.lights = r.at("lights").get<int>(), o.threads = r.at("threads").get<int>(), o.frames = r.at("frames").get<int>();
  o.ms_median = r.at("ms_median").get<double>(), o.ms_min = r.at("ms_min").get<double>(), o.ms_max = r.at("ms_max").get<double>();
  o.ms_vertex = r.at("ms_vertex").get<double>(), o.ms_setup = r.at("ms_setup").get<double>();
  o.ms_raster = r.at("ms_raster").get<double>(), o.ms_shade = r.at("ms_shade").get<double>();
  o.covered_pixels = r.at("covered_pixels").get<std::uint64_t>();
  o.pixels_shaded = r.at("pixels_shaded").get<std::uint64_t>();
  o.fragments = r.at("fragments").get<std::uint64_t>();
  o.triangles_setup = r.at("triangles_setup").get<std::uint64_t>();
  o.rmse = number_or_nan(r.at("rmse")), o.max_abs = number_or_nan(r.at("max_abs"));
  o.psnr_db = number_or_nan(r.at("psnr_db")), o.mae = number_or_nan(r.at("mae"));
  o.highlight_rmse = number_or_nan(r.at("highlight_rmse")), o.highlight_max_abs = number_or_nan(r.at("highlight_max_abs"));
  o.highlight_pixels = r.at("highlight_pixels").get<std::uint64_t>();
  o.compared_pixels = r.at("compared_pixels").get<std::uint64_t>();
  o.coverage_mismatch = r.at("coverage_mismatch").get<std::uint64_t>();
  return o;
}

MachineInfo machine_from_json(const json& m) {
  MachineInfo o;
  auto str = [&](const char* k) { return m.contains(k) && m[k].is_string() ? m[k].get<std::string>() : std::string(); };
  o.host = str("host"), o.cpu = str("cpu"), o.build_type = str("build_type"), o.compiler = str("compiler");
  o.isa = str("isa"), o.os = str("os"), o.loadavg = str("loadavg_at_start");
  o.cores = m.value("cores", 0), o.threads = m.value("threads", 0);
  return o;
}

// The first setting in which two configs differ, or "" if they are one sweep.
std::string first_difference(const BenchConfig& a, const BenchConfig& b) {
  if (a.shapes.size() != b.shapes.size()) return "the shapes";
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    const BenchShape &x = a.shapes[i], &y = b.shapes[i];
    if (x.name != y.name || x.spec != y.spec || x.analytic != y.analytic) return "the shapes ('" + x.spec + "' against '" + y.spec + "')";
    if (x.levels != y.levels) return "the levels of " + x.name;
  }
  if (a.modes != b.modes) return "the modes";
  if (a.sizes != b.sizes) return "the sizes";
  if (a.rigs != b.rigs) return "the light rigs";
  if (a.warmup != b.warmup) return "the warm-up frames";
  if (a.frames != b.frames) return "the timed frames";
  if (a.threads != b.threads) return "the threads requested";
  if (a.lighting != b.lighting) return "the lighting model ('" + a.lighting + "' against '" + b.lighting + "')";
  if (a.highlight_threshold != b.highlight_threshold) return "the highlight threshold";
  if (a.preset != b.preset) return "the preset ('" + a.preset + "' against '" + b.preset + "')";
  return "";
}

std::string point_text(const BenchPoint& p) {
  return p.shape + (p.level ? " L" + std::to_string(p.level) : "") + " " + shading_name(p.mode) + " " + std::to_string(p.width) + "x" +
         std::to_string(p.height) + " " + p.rig;
}

std::string shard_text(const BenchShard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

}  // namespace

BenchRun read_bench_run(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "results.json").string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot read it (is " + dir + " a `shadelab bench` output folder?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path, 0, std::string("not valid JSON: ") + e.what());
  }
  BenchRun run;
  run.dir = dir;
  try {
    if (j.value("tool", std::string()) != "shadelab bench") throw InputError(path, 0, "not the results of `shadelab bench` (no \"tool\": \"shadelab bench\")");
    run.config = config_from_json(path, j);
    run.shard = run.config.shard;
    run.machine = machine_from_json(j.at("machine"));
    for (const json& r : j.at("rows")) run.rows.push_back(row_from_json(path, r));
  } catch (const json::exception& e) {
    throw InputError(path, 0, std::string("malformed bench results: ") + e.what());
  }
  return run;
}

BenchMerged merge_bench_runs(const std::vector<BenchRun>& runs) {
  if (runs.empty()) throw UsageError("bench merge: no folders to merge");
  BenchMerged m;
  m.config = runs.front().config;
  m.config.shard = BenchShard{};
  const std::vector<BenchPoint> points = bench_points(m.config);
  std::vector<int> holder(points.size(), -1);  // which run holds each point
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const BenchRun& run = runs[k];
    const std::string path = (std::filesystem::path(run.dir) / "results.json").string();
    const std::string diff = first_difference(m.config, run.config);
    if (!diff.empty())
      throw InputError(path, 0, "not the same sweep as " + runs.front().dir + ": " + diff + " differ (merge only shards of one bench command)");
    m.info.sources.push_back(run.dir);
    m.info.shards.push_back(run.shard);
    m.info.machines.push_back(run.machine);
    for (const BenchRow& r : run.rows) {
      if (r.point >= points.size())
        throw InputError(path, 0, "point " + std::to_string(r.point) + " is outside the sweep's " + std::to_string(points.size()) + " points");
      const BenchPoint& p = points[r.point];
      if (p.shape != r.shape || p.level != r.level || p.mode != r.mode || p.width != r.width || p.height != r.height || p.rig != r.rig)
        throw InputError(path, 0, "point " + std::to_string(r.point) + " of the sweep is " + point_text(p) + ", but its row is " +
                                      point_text(BenchPoint{r.point, r.shape, r.rig, r.level, r.mode, r.width, r.height}));
      if (holder[r.point] >= 0) {
        const BenchRun& other = runs[static_cast<std::size_t>(holder[r.point])];
        throw InputError(path, 0, "point " + std::to_string(r.point) + " (" + point_text(p) + ") is also in " + other.dir + " (shard " +
                                      shard_text(other.shard) + " and " + shard_text(run.shard) +
                                      " overlap): merge each shard once");
      }
      holder[r.point] = static_cast<int>(k);
      m.rows.push_back(r);
    }
  }
  std::sort(m.rows.begin(), m.rows.end(), [](const BenchRow& a, const BenchRow& b) { return a.point < b.point; });
  for (std::size_t i = 0; i < points.size(); ++i)
    if (holder[i] < 0) m.info.missing.push_back(i);
  return m;
}

std::string bench_point_text(const BenchPoint& p) { return point_text(p); }

}  // namespace shadelab
