// The speed/accuracy sweep: presets, light rigs, timing and error per grid
// point, the equal-error analysis, CSV/JSON and the charts.
#include "shadelab/lab/bench.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <cctype>

#include <nlohmann/json.hpp>

#include "shadelab/lab/convergence.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/generators.h"
#include "shadelab/image_io.h"
#include "shadelab/scene_file.h"

#if __has_include("pipeline/build_info.h")
#include "pipeline/build_info.h"
#define SHADELAB_HAVE_BUILD_INFO 1
#endif

namespace shadelab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const char* mode_color(Shading m) {
  switch (m) {
    case Shading::flat: return "#2ca02c";
    case Shading::gouraud: return "#1f77b4";
    case Shading::phong: return "#d62728";
    default: return "#7f7f7f";
  }
}
const char* mode_marker(Shading m) {
  switch (m) {
    case Shading::flat: return "square";
    case Shading::gouraud: return "triangle";
    default: return "circle";
  }
}

std::string short_count(double n) {
  char buf[32];
  if (n < 1000) std::snprintf(buf, sizeof buf, "%.0f", n);
  else if (n < 1e6) std::snprintf(buf, sizeof buf, "%.3gk", n / 1e3);
  else std::snprintf(buf, sizeof buf, "%.3gM", n / 1e6);
  return buf;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string size_text(glm::ivec2 s) { return std::to_string(s.x) + "x" + std::to_string(s.y); }

// The scene of a sweep point: the convergence reference scene (material,
// ambient, camera at (0,0,3)) with the rig's lights; the torus is seen from
// above so that its inner and outer halves both show.
Scene analytic_scene(const AnalyticShape& shape, const std::string& rig) {
  Scene s = reference_scene();
  if (shape.kind == AnalyticShape::Kind::torus) {
    const float e = 2.2f * (shape.radius + shape.minor_radius);
    s.camera.eye = shape.center + glm::vec3(0.0f, 0.52f * e, 0.85f * e);
    s.camera.target = shape.center;
  } else {
    s.camera.eye = shape.center + (s.camera.eye - s.camera.target) * shape.radius;
    s.camera.target = shape.center;
  }
  const float r = shape.kind == AnalyticShape::Kind::torus ? shape.radius + shape.minor_radius
                  : shape.kind == AnalyticShape::Kind::plane ? 0.5f * shape.size
                                                            : shape.radius;
  s.lights = bench_rig(rig, shape.center, r);
  return s;
}

std::string read_first_line_with(const char* path, const char* key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) return "";
      std::string v = line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  return "";
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string cpu_model() {
  const std::string cpu = read_first_line_with("/proc/cpuinfo", "model name");
  return cpu.empty() ? "unknown" : cpu;
}

Image to_image(const Frame& f) {
  Image im;
  im.width = f.width, im.height = f.height, im.rgb = f.color;
  return im;
}

}  // namespace

// ---------------------------------------------------------------------------
// Presets and rigs

BenchShape bench_shape(const std::string& text, const std::vector<int>& levels) {
  BenchShape b;
  b.analytic = true;
  b.levels = levels;
  if (text == "sphere") b.spec = "sphere:0,0,0,1";
  else if (text == "torus") b.spec = "torus:0,0,0,1,0.35";
  else b.spec = text;
  b.shape = parse_shape(b.spec);
  if (b.shape.kind == AnalyticShape::Kind::plane) throw UsageError("bench: the plane is flat in every mode; use sphere or torus");
  b.name = text.find(':') == std::string::npos ? text : b.spec;
  return b;
}

std::vector<std::string> bench_preset_names() { return {"quick", "default", "full", "docs"}; }

BenchConfig bench_preset(const std::string& name) {
  BenchConfig c;
  c.preset = name;
  const std::vector<int> to1024 = {8, 16, 32, 64, 128, 256, 512, 1024};
  if (name == "quick") {
    const std::vector<int> lv = {8, 16, 32, 64, 128, 256, 512};
    c.shapes = {bench_shape("sphere", lv), bench_shape("torus", lv)};
    c.sizes = {{320, 240}};
    c.rigs = {"reference"};
    c.warmup = 1, c.frames = 5;
  } else if (name == "default") {
    c.shapes = {bench_shape("sphere", to1024), bench_shape("torus", to1024)};
    c.sizes = {{400, 300}, {800, 600}};
    c.rigs = {"reference", "three"};
    c.warmup = 2, c.frames = 7;
  } else if (name == "full") {
    c.shapes = {bench_shape("sphere", to1024), bench_shape("torus", to1024)};
    c.sizes = {{400, 300}, {800, 600}, {1920, 1080}};
    c.rigs = {"reference", "three", "area"};
    c.warmup = 2, c.frames = 11;
  } else if (name == "docs") {
    // Half-octave steps for the interpolated equal-error point, at the size
    // and scene of docs/accuracy.md.
    c.shapes = {bench_shape("sphere", {8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024})};
    c.sizes = {{400, 300}};
    c.rigs = {"reference"};
    c.warmup = 3, c.frames = 15;
  } else {
    throw UsageError("unknown --preset '" + name + "' (" + join(bench_preset_names(), ", ") + ")");
  }
  return c;
}

std::vector<std::string> bench_rig_names() { return {"reference", "three", "area"}; }

std::vector<Light> bench_rig(const std::string& name, glm::vec3 c, float r) {
  const DirectionalLight fill{glm::vec3(-1, -0.2f, 0.3f), glm::vec3(0.2f, 0.2f, 0.4f)};
  if (name == "reference") return {PointLight{c + r * glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)}, fill};
  if (name == "three")
    return {PointLight{c + r * glm::vec3(3, 4, 5), glm::vec3(0.85f), glm::vec3(1, 0, 0)},
            PointLight{c + r * glm::vec3(-4, 1, 3), glm::vec3(0.35f, 0.45f, 0.8f), glm::vec3(1, 0, 0)},
            PointLight{c + r * glm::vec3(0.5f, 5, -4), glm::vec3(0.7f, 0.65f, 0.5f), glm::vec3(1, 0, 0)}};
  if (name == "area") {
    AreaLight a;
    a.center = c + r * glm::vec3(3, 4, 5);
    a.u = r * glm::vec3(1.5f, 0, -0.9f);
    a.v = r * glm::vec3(0, 1.5f, 0);
    a.color = glm::vec3(1);
    a.samples_u = a.samples_v = 4;
    return {a, fill};
  }
  throw UsageError("unknown light rig '" + name + "' (" + join(bench_rig_names(), ", ") + ")");
}

// ---------------------------------------------------------------------------
// The sweep

BenchShard parse_bench_shard(const std::string& text) {
  const std::string usage = "--shard '" + text + "': expected K/N with whole numbers 1 <= K <= N (e.g. 2/4)";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw UsageError(usage);
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos) throw UsageError(usage);
    return std::stoi(part);
  };
  BenchShard s;
  s.index = number(text.substr(0, slash));
  s.count = number(text.substr(slash + 1));
  if (s.count < 1) throw UsageError("--shard '" + text + "': N must be at least 1");
  if (s.index < 1 || s.index > s.count)
    throw UsageError("--shard '" + text + "': K must be in 1.." + std::to_string(s.count) + " (shards are numbered from 1)");
  return s;
}

std::vector<BenchPoint> bench_points(const BenchConfig& c) {
  std::vector<BenchPoint> out;
  for (const BenchShape& shape : c.shapes)
    for (glm::ivec2 size : c.sizes)
      for (const std::string& rig : c.rigs)
        for (int level : shape.analytic ? shape.levels : std::vector<int>{0})
          for (Shading mode : c.modes) out.push_back(BenchPoint{out.size(), shape.name, rig, level, mode, size.x, size.y});
  return out;
}

std::size_t bench_point_count(const BenchConfig& c) {
  std::size_t levels = 0;
  for (const BenchShape& s : c.shapes) levels += s.analytic ? s.levels.size() : 1;
  return levels * c.modes.size() * c.sizes.size() * c.rigs.size();
}

bool bench_in_shard(const BenchConfig& c, std::size_t index) {
  return !c.modes.empty() && c.shard.contains_unit(index / c.modes.size());
}

std::size_t bench_shard_point_count(const BenchConfig& c) {
  const std::size_t all = bench_point_count(c);
  std::size_t n = 0;
  for (std::size_t i = 0; i < all; ++i) n += bench_in_shard(c, i);
  return n;
}

std::vector<BenchRow> run_bench(const BenchConfig& c, const BenchProgressFn& progress) {
  if (c.shard.count < 1 || c.shard.index < 1 || c.shard.index > c.shard.count)
    throw UsageError("bench: the shard must be K/N with 1 <= K <= N");
  if (bench_point_count(c) == 0) throw UsageError("bench: the grid is empty (no shape, level, mode, size or rig)");
  const std::size_t total = bench_shard_point_count(c);
  if (total == 0)
    throw UsageError("bench: shard " + std::to_string(c.shard.index) + "/" + std::to_string(c.shard.count) +
                     " holds no point: this sweep has " + std::to_string(bench_point_count(c) / c.modes.size()) +
                     " tessellation levels to deal out, so at most that many shards");
  if (c.frames < 1 || c.frames > 1000) throw UsageError("bench: --frames must be in [1, 1000]");
  if (c.warmup < 0 || c.warmup > 100) throw UsageError("bench: --warmup must be in [0, 100]");
  for (const std::string& rig : c.rigs) (void)bench_rig(rig);
  for (Shading m : c.modes)
    if (m == Shading::mask) throw UsageError("bench: mask mode has no shading to compare");
  for (glm::ivec2 s : c.sizes)
    if (s.x < 1 || s.y < 1 || s.x > 16384 || s.y > 16384) throw UsageError("bench: image size out of range: " + size_text(s));
  for (const BenchShape& s : c.shapes)
    for (int l : s.levels)
      if (s.analytic && (l < 3 || l > 4096)) throw UsageError("bench: each level is an integer in [3, 4096]");

  if (const IlluminationModel* model = find_illumination_model(c.lighting)) {
    try {
      model_param_values(*model, c.params);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("bench: ") + e.what());
    }
  }

  std::vector<BenchRow> rows;
  rows.reserve(total);
  RenderSettings base;
  base.lighting = c.lighting;
  base.threads = c.threads;
  Renderer renderer(base);
  Frame truth, spec_truth;
  const std::string host = host_name(), cpu = cpu_model();
  // Points are numbered in bench_points' order; a shard skips the others, and
  // the truth or the mesh of a group none of its points needs.
  const std::size_t per_level = c.modes.size();
  std::size_t point = 0;

  for (const BenchShape& shape : c.shapes)
    for (glm::ivec2 size : c.sizes)
      for (const std::string& rig : c.rigs) {
        const std::size_t group = (shape.analytic ? shape.levels.size() : 1) * per_level;
        bool needed = false;
        for (std::size_t i = point; i < point + group; ++i) needed |= bench_in_shard(c, i);
        if (!needed) {
          point += group;
          continue;
        }
        RenderSettings rs = base;
        rs.width = size.x, rs.height = size.y;
        Scene scene;
        Image truth_img;
        Coverage truth_cov, highlight;
        if (shape.analytic) {
          scene = analytic_scene(shape.shape, rig);
          render_analytic(shape.shape, scene, rs, truth);
          truth_img = to_image(truth);
          truth_cov.assign(truth.coverage.begin(), truth.coverage.end());
          RenderSettings spec_only = rs;
          spec_only.terms = Terms{false, false, true};
          render_analytic(shape.shape, scene, spec_only, spec_truth);
          highlight.assign(spec_truth.color.size(), 0);
          for (std::size_t i = 0; i < highlight.size(); ++i) {
            const glm::vec3 v = spec_truth.color[i];
            highlight[i] = spec_truth.coverage[i] && std::max({v.r, v.g, v.b}) > c.highlight_threshold;
          }
        } else {
          SceneSpec spec;
          spec.model = shape.spec;
          spec.width = size.x, spec.height = size.y;
          ResolvedScene resolved = resolve_scene(spec, rs, Limits{});
          scene = std::move(resolved.scene);
          const Bounds b = mesh_bounds(scene.mesh);
          const glm::vec3 center = 0.5f * (b.min + b.max);
          const float radius = std::max(0.5f * glm::length(b.max - b.min), 1e-6f);
          scene.lights = bench_rig(rig, center, radius);
        }
        if (!c.params.empty()) {  // --param: the model's own parameters, on every material
          if (scene.mesh.materials.empty()) scene.mesh.materials.push_back(Material{});
          for (Material& m : scene.mesh.materials)
            for (const MaterialParam& p : c.params) set_material_param(m.params, p);
        }
        const std::vector<int> levels = shape.analytic ? shape.levels : std::vector<int>{0};
        for (int level : levels) {
          if (!bench_in_shard(c, point)) {
            point += per_level;
            continue;
          }
          if (shape.analytic) {
            std::vector<Material> materials = scene.mesh.materials;
            scene.mesh = tessellate(shape.shape, level);
            scene.mesh.materials = std::move(materials);
          }
          for (Shading mode : c.modes) {
            const std::size_t this_point = point++;
            RenderSettings ps = rs;
            ps.shading = mode;
            renderer.set_settings(ps);
            for (int i = 0; i < c.warmup; ++i) renderer.render(scene);
            std::vector<double> ms, vtx, setup, raster, shade;
            const Frame* frame = nullptr;
            for (int i = 0; i < c.frames; ++i) {
              const auto t0 = std::chrono::steady_clock::now();
              frame = &renderer.render(scene);
              const auto t1 = std::chrono::steady_clock::now();
              ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
              const RenderStats& st = renderer.stats();
              vtx.push_back(st.ms_vertex), setup.push_back(st.ms_setup), raster.push_back(st.ms_raster), shade.push_back(st.ms_shade);
            }
            const RenderStats& st = renderer.stats();
            BenchRow r;
            r.point = this_point, r.host = host, r.cpu = cpu;
            r.shape = shape.name, r.shape_spec = shape.spec, r.rig = rig, r.level = level, r.mode = mode;
            r.triangles = scene.mesh.triangle_count();
            r.width = size.x, r.height = size.y;
            r.lights = static_cast<int>(scene.lights.size());
            r.threads = st.threads, r.frames = c.frames;
            r.ms_median = median_of(ms);
            r.ms_min = *std::min_element(ms.begin(), ms.end());
            r.ms_max = *std::max_element(ms.begin(), ms.end());
            r.ms_vertex = median_of(vtx), r.ms_setup = median_of(setup), r.ms_raster = median_of(raster), r.ms_shade = median_of(shade);
            r.covered_pixels = static_cast<std::uint64_t>(std::count(frame->coverage.begin(), frame->coverage.end(), std::uint8_t(1)));
            r.pixels_shaded = st.pixels_shaded, r.fragments = st.fragments, r.triangles_setup = st.triangles_setup;
            if (shape.analytic) {
              const Image fi = to_image(*frame);
              const Coverage fc(frame->coverage.begin(), frame->coverage.end());
              const DiffResult d = diff_images(fi, truth_img, fc, truth_cov);
              r.rmse = d.rmse, r.max_abs = d.max_abs, r.psnr_db = d.psnr_db, r.mae = d.mae;
              r.compared_pixels = d.compared_pixels, r.coverage_mismatch = d.coverage_mismatch;
              Coverage hc = fc;
              for (std::size_t i = 0; i < hc.size(); ++i) hc[i] = hc[i] && highlight[i];
              const DiffResult h = diff_images(fi, truth_img, hc, truth_cov);
              r.highlight_pixels = h.compared_pixels;
              r.highlight_rmse = h.compared_pixels ? h.rmse : kNaN;
              r.highlight_max_abs = h.compared_pixels ? h.max_abs : kNaN;
            } else {
              r.rmse = r.max_abs = r.psnr_db = r.mae = r.highlight_rmse = r.highlight_max_abs = kNaN;
            }
            rows.push_back(r);
            if (progress) progress(BenchProgress{rows.size(), total, &rows.back()});
          }
        }
      }
  return rows;
}

MachineInfo machine_info() {
  MachineInfo m;
  m.host = host_name();
  m.cpu = cpu_model();
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
#if defined(NDEBUG) && defined(__OPTIMIZE__)
  m.build_type = "Release (optimized, NDEBUG)";
#elif defined(__OPTIMIZE__)
  m.build_type = "optimized with assertions (RelWithDebInfo-like)";
#else
  m.build_type = "Debug (not optimized)";
#endif
#if defined(__clang__)
  m.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("gcc ") + __VERSION__;
#else
  m.compiler = "unknown";
#endif
#ifdef SHADELAB_HAVE_BUILD_INFO
  m.isa = build_info::isa_summary();
#else
#if defined(__AVX2__)
  m.isa = "compiled with AVX2";
#else
  m.isa = "baseline x86-64 (SSE2)";
#endif
#endif
  utsname u{};
  if (uname(&u) == 0) m.os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  std::ifstream la("/proc/loadavg");
  std::getline(la, m.loadavg);
  return m;
}

// ---------------------------------------------------------------------------
// Equal error

const EqualErrorMode* EqualError::find(Shading m) const {
  for (const EqualErrorMode& e : modes)
    if (e.mode == m) return &e;
  return nullptr;
}

namespace {

using GroupKey = std::tuple<std::string, int, int, std::string>;

std::map<GroupKey, std::map<Shading, std::vector<const BenchRow*>>> group_rows(const std::vector<BenchRow>& rows) {
  std::map<GroupKey, std::map<Shading, std::vector<const BenchRow*>>> g;
  for (const BenchRow& r : rows)
    if (std::isfinite(r.rmse) && r.rmse > 0) g[{r.shape, r.width, r.height, r.rig}][r.mode].push_back(&r);
  for (auto& [k, modes] : g)
    for (auto& [m, v] : modes)
      std::sort(v.begin(), v.end(), [](const BenchRow* a, const BenchRow* b) { return a->triangles < b->triangles; });
  return g;
}

EqualErrorMode crossing(Shading mode, const std::vector<const BenchRow*>& v, double target) {
  EqualErrorMode e;
  e.mode = mode;
  e.best_rmse = kNaN;
  e.level = e.triangles = e.ms = kNaN;
  for (const BenchRow* r : v) e.best_rmse = std::isnan(e.best_rmse) ? r->rmse : std::min(e.best_rmse, r->rmse);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i]->rmse > target) continue;
    e.reached = true;
    if (i == 0) {
      e.at_coarsest = true;
      e.level = v[0]->level, e.triangles = double(v[0]->triangles), e.ms = v[0]->ms_median;
      return e;
    }
    const BenchRow& a = *v[i - 1];
    const BenchRow& b = *v[i];
    const double f = (std::log(a.rmse) - std::log(target)) / (std::log(a.rmse) - std::log(b.rmse));
    auto lerp_log = [f](double x, double y) { return std::exp(std::log(x) + f * (std::log(y) - std::log(x))); };
    e.level = lerp_log(a.level, b.level);
    e.triangles = lerp_log(double(a.triangles), double(b.triangles));
    e.ms = lerp_log(a.ms_median, b.ms_median);
    return e;
  }
  return e;
}

}  // namespace

std::vector<EqualError> equal_error(const std::vector<BenchRow>& rows, const std::vector<double>& targets) {
  std::vector<EqualError> out;
  for (const auto& [key, modes] : group_rows(rows))
    for (double t : targets) {
      EqualError e;
      std::tie(e.shape, e.width, e.height, e.rig) = key;
      e.target_rmse = t;
      for (const auto& [m, v] : modes) e.modes.push_back(crossing(m, v, t));
      out.push_back(e);
    }
  return out;
}

// ---------------------------------------------------------------------------
// CSV and JSON

std::string bench_csv(const std::vector<BenchRow>& rows) {
  std::ostringstream o;
  o << kBenchCsvHeader << "\n";
  auto d = [](double v) -> std::string {
    if (std::isnan(v)) return "";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  };
  auto q = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  for (const BenchRow& r : rows)
    o << q(r.shape) << "," << shading_name(r.mode) << "," << r.triangles << "," << r.width << "," << r.height << "," << d(r.ms_median)
      << "," << d(r.ms_min) << "," << d(r.ms_max) << "," << d(r.rmse) << "," << d(r.max_abs) << "," << d(r.psnr_db) << "," << r.level
      << "," << r.rig << "," << r.lights << "," << r.threads << "," << r.frames << "," << d(r.ms_vertex) << "," << d(r.ms_setup) << ","
      << d(r.ms_raster) << "," << d(r.ms_shade) << "," << r.covered_pixels << "," << r.pixels_shaded << "," << r.fragments << ","
      << r.triangles_setup << "," << d(r.mae) << "," << d(r.highlight_rmse) << "," << d(r.highlight_max_abs) << ","
      << r.highlight_pixels << "," << r.compared_pixels << "," << r.coverage_mismatch << "," << q(r.shape_spec)
      << "," << r.point << "," << q(r.host) << "," << q(r.cpu) << "\n";
  return o.str();
}

namespace {
nlohmann::json num_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json machine_json(const MachineInfo& m) {
  return {{"host", m.host},         {"cpu", m.cpu}, {"cores", m.cores}, {"threads", m.threads}, {"build_type", m.build_type},
          {"compiler", m.compiler}, {"isa", m.isa}, {"os", m.os},       {"loadavg_at_start", m.loadavg}};
}
}  // namespace

std::string bench_json(const BenchConfig& c, const std::vector<BenchRow>& rows, const MachineInfo& m,
                       const std::vector<EqualError>& equal, const std::string& command, const BenchMergeInfo* merge) {
  using nlohmann::json;
  json j;
  j["tool"] = "shadelab bench";
  j["command"] = command;
  j["preset"] = c.preset;
  j["machine"] = machine_json(m);
  j["shard"] = {{"index", c.shard.index}, {"count", c.shard.count}, {"points_total", bench_point_count(c)},
                {"points", rows.size()}, {"rule", "every mode of the u-th (shape, size, rig, level) of the sweep's canonical order, for u = index-1 modulo count"}};
  if (merge) {
    json sources = json::array();
    for (std::size_t i = 0; i < merge->sources.size(); ++i)
      sources.push_back({{"dir", merge->sources[i]},
                         {"shard", std::to_string(merge->shards[i].index) + "/" + std::to_string(merge->shards[i].count)},
                         {"machine", machine_json(merge->machines[i])}});
    j["merge"] = {{"sources", sources}, {"missing_points", merge->missing}};
  }
  json shapes = json::array();
  for (const BenchShape& s : c.shapes)
    shapes.push_back({{"name", s.name}, {"spec", s.spec}, {"analytic", s.analytic}, {"levels", s.levels}});
  json modes = json::array(), sizes = json::array();
  for (Shading md : c.modes) modes.push_back(shading_name(md));
  for (glm::ivec2 s : c.sizes) sizes.push_back(size_text(s));
  j["config"] = {{"shapes", shapes},
                 {"modes", modes},
                 {"sizes", sizes},
                 {"rigs", c.rigs},
                 {"warmup_frames", c.warmup},
                 {"timed_frames", c.frames},
                 {"threads_requested", c.threads},
                 {"lighting", c.lighting},
                 {"highlight_threshold", c.highlight_threshold},
                 {"highlight_region",
                  "pixels where the analytic truth rendered with the specular term alone exceeds highlight_threshold in some "
                  "channel (and the mesh covers them)"},
                 {"error", "against the ray-cast analytic shape over the pixels both cover; channel values in [0,1]"},
                 {"time", "wall-clock milliseconds of Renderer::render, median/min/max over timed_frames after warmup_frames"}};
  json eq = json::array();
  for (const EqualError& e : equal) {
    json em = json::object();
    for (const EqualErrorMode& x : e.modes)
      em[shading_name(x.mode)] = {{"reached", x.reached}, {"at_coarsest_level", x.at_coarsest}, {"level", num_or_null(x.level)},
                                  {"triangles", num_or_null(x.triangles)}, {"ms", num_or_null(x.ms)},
                                  {"best_rmse", num_or_null(x.best_rmse)}};
    eq.push_back({{"shape", e.shape}, {"width", e.width}, {"height", e.height}, {"rig", e.rig}, {"target_rmse", e.target_rmse},
                  {"modes", em}});
  }
  j["equal_error"] = eq;
  json jr = json::array();
  for (const BenchRow& r : rows)
    jr.push_back({{"point", r.point},
                  {"host", r.host},
                  {"cpu", r.cpu},
                  {"shape", r.shape},
                  {"shape_spec", r.shape_spec},
                  {"level", r.level},
                  {"mode", shading_name(r.mode)},
                  {"triangles", r.triangles},
                  {"width", r.width},
                  {"height", r.height},
                  {"rig", r.rig},
                  {"lights", r.lights},
                  {"threads", r.threads},
                  {"frames", r.frames},
                  {"ms_median", r.ms_median},
                  {"ms_min", r.ms_min},
                  {"ms_max", r.ms_max},
                  {"ms_vertex", r.ms_vertex},
                  {"ms_setup", r.ms_setup},
                  {"ms_raster", r.ms_raster},
                  {"ms_shade", r.ms_shade},
                  {"covered_pixels", r.covered_pixels},
                  {"pixels_shaded", r.pixels_shaded},
                  {"fragments", r.fragments},
                  {"triangles_setup", r.triangles_setup},
                  {"rmse", num_or_null(r.rmse)},
                  {"max_abs", num_or_null(r.max_abs)},
                  {"psnr_db", num_or_null(r.psnr_db)},
                  {"mae", num_or_null(r.mae)},
                  {"highlight_rmse", num_or_null(r.highlight_rmse)},
                  {"highlight_max_abs", num_or_null(r.highlight_max_abs)},
                  {"highlight_pixels", r.highlight_pixels},
                  {"compared_pixels", r.compared_pixels},
                  {"coverage_mismatch", r.coverage_mismatch}});
  j["rows"] = jr;
  return j.dump(1) + "\n";
}

// ---------------------------------------------------------------------------
// Charts

namespace {

// Who timed a row: "host (CPU model)".
std::string machine_label(const BenchRow& r) {
  return (r.host.empty() ? std::string("unknown host") : r.host) + " (" + (r.cpu.empty() ? std::string("unknown CPU") : r.cpu) + ")";
}
constexpr const char* kMachineColors[] = {"#000000", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr const char* kMachineMarkers[] = {"diamond", "square", "triangle", "circle"};

std::string equal_error_sentence(const EqualError& e) {
  const EqualErrorMode* p = e.find(Shading::phong);
  const EqualErrorMode* g = e.find(Shading::gouraud);
  std::string s = "At RMSE " + fmt("%.3g", e.target_rmse) + ": ";
  auto part = [](const char* name, const EqualErrorMode* x) -> std::string {
    if (!x) return "";
    if (!x->reached) return std::string(name) + " does not reach it (best " + fmt("%.3g", x->best_rmse) + ")";
    return std::string(name) + (x->at_coarsest ? " <= " : " ") + short_count(x->triangles) + " triangles, " + fmt("%.3g", x->ms) + " ms";
  };
  s += part("Phong", p);
  if (g) s += "; " + part("Gouraud", g);
  if (p && g && p->reached && g->reached && !p->at_coarsest)
    s += " (" + fmt("%.3g", g->triangles / p->triangles) + "x the triangles, " + fmt("%.3g", g->ms / p->ms) + "x the time)";
  if (const EqualErrorMode* f = e.find(Shading::flat)) s += "; " + part("flat", f);
  return s + ".";
}

}  // namespace

Chart bench_chart(BenchChartKind kind, const std::vector<BenchRow>& rows, const std::string& shape, glm::ivec2 size,
                  const std::string& rig, double target, const MachineInfo& machine) {
  Chart ch;
  std::vector<const BenchRow*> sel;
  for (const BenchRow& r : rows)
    if (r.shape == shape && r.width == size.x && r.height == size.y && r.rig == rig) sel.push_back(&r);
  std::sort(sel.begin(), sel.end(), [](const BenchRow* a, const BenchRow* b) { return a->triangles < b->triangles; });
  int frames = sel.empty() ? 0 : sel.front()->frames, threads = sel.empty() ? 0 : sel.front()->threads;
  std::set<Shading> present;
  for (const BenchRow* r : sel) present.insert(r->mode);

  // Points timed on different machines (merged shards) get a marker per
  // machine on top of the mode's curve, and a legend entry each.
  std::vector<std::string> machines;
  for (const BenchRow* r : sel)
    if (std::find(machines.begin(), machines.end(), machine_label(*r)) == machines.end()) machines.push_back(machine_label(*r));
  const bool several = machines.size() > 1;

  const std::string where = shape + ", " + size_text(size) + ", " + rig + " lights";
  const std::string timing = "median of " + std::to_string(frames) + " frames, " + std::to_string(threads) +
                             (threads == 1 ? " thread" : " threads") + ", " +
                             (several ? std::to_string(machines.size()) + " machines (marked)" : machine.cpu) + ", " +
                             (machine.build_type.rfind("Release", 0) == 0 ? "Release" : machine.build_type) +
                             (machine.loadavg.empty() || several ? "" : ", load average " + machine.loadavg.substr(0, machine.loadavg.find(' ')));
  const EqualError* eq = nullptr;
  std::vector<EqualError> eqs;
  if (std::isfinite(target) && target > 0) {
    std::vector<BenchRow> subset;
    for (const BenchRow* r : sel) subset.push_back(*r);
    eqs = equal_error(subset, {target});
    if (!eqs.empty()) eq = &eqs.front();
  }

  auto add_series = [&](auto xf, auto yf, bool label) {
    for (Shading m : {Shading::flat, Shading::gouraud, Shading::phong}) {
      if (!present.count(m)) continue;
      ChartSeries s;
      s.name = shading_title(m), s.color = mode_color(m), s.marker = mode_marker(m), s.label_points = label;
      for (const BenchRow* r : sel)
        if (r->mode == m) s.points.push_back(ChartPoint{xf(*r), yf(*r), short_count(double(r->triangles))});
      ch.series.push_back(s);
    }
    if (!several) return;
    for (std::size_t i = 0; i < machines.size(); ++i) {
      ChartSeries s;
      s.name = "timed on " + machines[i];
      s.color = kMachineColors[i % std::size(kMachineColors)];
      s.marker = kMachineMarkers[i % std::size(kMachineMarkers)];
      s.line = false;
      for (const BenchRow* r : sel)
        if (machine_label(*r) == machines[i]) s.points.push_back(ChartPoint{xf(*r), yf(*r), ""});
      ch.series.push_back(s);
    }
  };
  auto add_callouts = [&](bool x_is_time) {
    if (!eq) return;
    ch.guides.push_back(ChartGuide{true, target, "equal error: RMSE " + fmt("%.3g", target)});
    for (Shading m : {Shading::gouraud, Shading::phong}) {
      const EqualErrorMode* x = eq->find(m);
      if (!x || !x->reached || x->at_coarsest) continue;
      const std::string text = std::string(shading_title(m)) + ": " +
                               (x_is_time ? fmt("%.3g ms", x->ms) : short_count(x->triangles) + " triangles");
      ch.callouts.push_back(ChartCallout{x_is_time ? x->ms : x->triangles, target, text, mode_color(m)});
    }
    ch.notes.push_back(equal_error_sentence(*eq));
  };

  switch (kind) {
    case BenchChartKind::error_vs_time: {
      ch.title = "Error against frame time: " + where;
      ch.subtitle = "RMSE vs the ray-cast " + shape + " (lower is better); time: " + timing;
      ch.x_label = "frame time, ms (median, log scale)";
      ch.y_label = "RMSE vs analytic truth (log scale)";
      add_series([](const BenchRow& r) { return r.ms_median; }, [](const BenchRow& r) { return r.rmse; }, false);
      std::vector<ChartPoint> all;
      for (const BenchRow* r : sel)
        all.push_back(ChartPoint{r->ms_median, r->rmse, std::string(shading_title(r->mode)) + " " + short_count(double(r->triangles))});
      ch.pareto = pareto_front(all);
      ch.label_pareto = true;
      add_callouts(true);
      std::map<std::string, int> on_front;
      for (const ChartPoint& p : ch.pareto) on_front[p.label.substr(0, p.label.find(' '))]++;
      std::vector<std::string> parts;
      for (const auto& [name, n] : on_front) parts.push_back(std::to_string(n) + " " + name);
      if (!parts.empty())
        ch.notes.push_back("Ringed: the Pareto front (no other point is both faster and more accurate): " + join(parts, ", ") +
                           " points. Labels: mode and triangles.");
      break;
    }
    case BenchChartKind::error_vs_triangles:
      ch.title = "Error against triangle count: " + where;
      ch.subtitle = "RMSE vs the ray-cast " + shape + " over the pixels both cover; UV tessellation level L gives about L^2 triangles";
      ch.x_label = "triangles (log scale)";
      ch.y_label = "RMSE vs analytic truth (log scale)";
      add_series([](const BenchRow& r) { return double(r.triangles); }, [](const BenchRow& r) { return r.rmse; }, false);
      add_callouts(false);
      break;
    case BenchChartKind::time_vs_triangles:
      ch.title = "Frame time against triangle count: " + where;
      ch.subtitle = "time: " + timing;
      ch.x_label = "triangles (log scale)";
      ch.y_label = "frame time, ms (median, log scale)";
      add_series([](const BenchRow& r) { return double(r.triangles); }, [](const BenchRow& r) { return r.ms_median; }, false);
      for (Shading m : {Shading::flat, Shading::gouraud, Shading::phong}) {
        ChartSeries s;
        s.name = std::string(shading_title(m)) + " (OBJ models)", s.color = mode_color(m), s.marker = "diamond", s.line = false;
        s.label_points = true;
        for (const BenchRow& r : rows)
          if (r.mode == m && !std::isfinite(r.rmse) && r.width == size.x && r.height == size.y && r.rig == rig)
            s.points.push_back(ChartPoint{double(r.triangles), r.ms_median, r.shape});
        if (!s.points.empty()) ch.series.push_back(s);
      }
      if (!sel.empty()) {
        const BenchRow* big = sel.back();
        for (const BenchRow* r : sel)
          if (r->triangles == sel.back()->triangles && r->mode == Shading::phong) big = r;
        ch.notes.push_back("At " + short_count(double(big->triangles)) + " triangles (" + shading_title(big->mode) + "): vertex " +
                           fmt("%.3g", big->ms_vertex) + " ms, setup " + fmt("%.3g", big->ms_setup) + " ms, raster " +
                           fmt("%.3g", big->ms_raster) + " ms, shade " + fmt("%.3g", big->ms_shade) + " ms (per-stage medians).");
      }
      break;
    case BenchChartKind::highlight_vs_triangles:
      ch.title = "Error in the specular highlight: " + where;
      ch.subtitle = "RMSE over the pixels where the truth's specular term alone exceeds 0.1 (where the modes differ most)";
      ch.x_label = "triangles (log scale)";
      ch.y_label = "highlight-region RMSE (log scale)";
      add_series([](const BenchRow& r) { return double(r.triangles); }, [](const BenchRow& r) { return r.highlight_rmse; }, false);
      break;
  }
  if (several)
    ch.notes.push_back("Timed on " + std::to_string(machines.size()) +
                       " machines (merged shards): each point's marker says which; times from different machines are not "
                       "directly comparable, errors are.");
  return ch;
}

std::vector<std::string> write_bench_outputs(const std::string& dir, const BenchConfig& config, const std::vector<BenchRow>& rows,
                                             const MachineInfo& machine_in, double target, const std::string& command,
                                             const BenchMergeInfo* merge) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw OutputError(dir + ": cannot create the output directory" + (ec ? " (" + ec.message() + ")" : ""));
  MachineInfo machine = machine_in;
  if (!rows.empty()) machine.threads = rows.front().threads;
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(dir) / name).string();
    write_file_atomic(path, text.data(), text.size());
    written.push_back(path);
  };
  std::vector<double> targets = {0.01, 1.0 / 255.0, 0.001, 0.0003};
  if (std::isfinite(target) && target > 0 && std::find(targets.begin(), targets.end(), target) == targets.end())
    targets.push_back(target);
  std::sort(targets.begin(), targets.end(), std::greater<>());
  put("results.csv", bench_csv(rows));
  put("results.json", bench_json(config, rows, machine, equal_error(rows, targets), command, merge));

  struct Kind {
    BenchChartKind kind;
    const char* file;
  };
  const Kind kinds[] = {{BenchChartKind::error_vs_time, "error_vs_time"},
                        {BenchChartKind::error_vs_triangles, "error_vs_triangles"},
                        {BenchChartKind::time_vs_triangles, "time_vs_triangles"},
                        {BenchChartKind::highlight_vs_triangles, "highlight_error_vs_triangles"}};
  std::vector<const BenchShape*> analytic;
  for (const BenchShape& s : config.shapes)
    if (s.analytic) analytic.push_back(&s);
  const std::size_t combos = analytic.size() * config.sizes.size() * config.rigs.size();
  bool first = true;
  for (const BenchShape* s : analytic)
    for (glm::ivec2 size : config.sizes)
      for (const std::string& rig : config.rigs) {
        for (const Kind& k : kinds) {
          const Chart ch = bench_chart(k.kind, rows, s->name, size, rig, target, machine);
          if (first) {
            for (const char* ext : {".svg", ".png"}) {
              const std::string path = (fs::path(dir) / (std::string(k.file) + ext)).string();
              write_chart(path, ch);
              written.push_back(path);
            }
          }
          if (combos > 1) {
            fs::create_directories(fs::path(dir) / "charts", ec);
            std::string stem = s->name + "_" + size_text(size) + "_" + rig + "_" + k.file;
            for (char& ch2 : stem)
              if (!std::isalnum(static_cast<unsigned char>(ch2)) && ch2 != '_' && ch2 != '.' && ch2 != '-') ch2 = '_';
            const std::string path = (fs::path(dir) / "charts" / (stem + ".svg")).string();
            write_chart(path, ch);
            written.push_back(path);
          }
        }
        first = false;
      }
  if (analytic.empty() && !config.sizes.empty() && !config.rigs.empty()) {
    // Models only: the time chart of the OBJ rows.
    const Chart ch = bench_chart(BenchChartKind::time_vs_triangles, rows, "", config.sizes.front(), config.rigs.front(), kNaN, machine);
    for (const char* ext : {".svg", ".png"}) {
      const std::string path = (fs::path(dir) / (std::string("time_vs_triangles") + ext)).string();
      write_chart(path, ch);
      written.push_back(path);
    }
  }
  return written;
}

}  // namespace shadelab
