// `shadelab budget`: the cheapest configuration of a scene that meets an
// error target (src/lab/budget.cpp). This file parses flags, builds the
// scene through the scene-request path `render` uses, and writes the
// summary, JSON, charts and mesh.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "cli/limit_flags.h"
#include "cli/scene_flags.h"
#include "cli/scene_request.h"
#include "shadelab/lab/budget.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/image_io.h"
#include "shadelab/obj_writer.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct Args {
  std::string model, modes = "flat,gouraud,phong", region = "union";
  std::string target_rmse, target_max, target_over;
  std::string json, chart, write_mesh, out, lod_normals = "carried";
  SceneFlags scene;   // the scene flag group (shared with render and compare)
  LimitFlags limits;  // --max-* as render
  ThreadsFlag threads;
  int steps = 16, min_level = 0, max_level = 1024, reference_samples = 16, max_ssaa = 1, frames = 5;
  bool quiet = false;
};

// A plain decimal number, in double (a target of 0.01 stays 0.01 in the JSON);
// as strict as parse_float_strict: no locale, no nan/inf, nothing after it.
double parse_double_strict(const std::string& text, const std::string& flag) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    throw UsageError(flag + ": '" + text + "' is not a number");
  return v;
}

// "0.004" or "1/255".
double number_or_fraction(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return parse_double_strict(text, flag);
  const double num = parse_double_strict(text.substr(0, slash), flag);
  const double den = parse_double_strict(text.substr(slash + 1), flag);
  if (!(den > 0)) throw UsageError(flag + ": the denominator of '" + text + "' must be > 0");
  return num / den;
}

BudgetTarget parse_target(const Args& a) {
  const int given = !a.target_rmse.empty() + !a.target_max.empty() + !a.target_over.empty();
  if (given == 0) throw UsageError("budget: give a target: --target-rmse E, --target-max E or --target-over T:P");
  if (given > 1) throw UsageError("budget: --target-rmse, --target-max and --target-over conflict; give exactly one");
  BudgetTarget t;
  if (!a.target_rmse.empty()) t.metric = BudgetTarget::Metric::rmse, t.value = number_or_fraction(a.target_rmse, "--target-rmse");
  if (!a.target_max.empty()) t.metric = BudgetTarget::Metric::max, t.value = number_or_fraction(a.target_max, "--target-max");
  if (!a.target_over.empty()) {
    const auto colon = a.target_over.find(':');
    if (colon == std::string::npos) throw UsageError("--target-over: expected T:P (e.g. 1/255:0.5), got '" + a.target_over + "'");
    t.metric = BudgetTarget::Metric::over;
    t.threshold = number_or_fraction(a.target_over.substr(0, colon), "--target-over T");
    t.value = number_or_fraction(a.target_over.substr(colon + 1), "--target-over P");
  }
  if (a.region == "union") t.region = BudgetTarget::Region::union_;
  else if (a.region == "common") t.region = BudgetTarget::Region::common;
  else throw UsageError("--region must be 'union' or 'common', got '" + a.region + "'");
  return t;
}

// F.svg -> F_time.svg: the second chart (error against time) beside the first.
std::string time_chart_path(const std::string& chart) {
  const std::filesystem::path p(chart);
  return (p.parent_path() / (p.stem().string() + "_time" + p.extension().string())).string();
}

int run(const Args& a) {
  SceneRequest req = build_scene_request(a.scene, a.limits, a.threads, a.model, glm::ivec2(400, 300));
  // Outputs are checked before the search, so a typo fails in milliseconds
  // rather than after a minute of renders.
  check_output_file(a.chart, "--chart", {".svg", ".png"});
  check_output_file(a.write_mesh, "--write-mesh", {".obj"}, "model");
  check_output_file(a.json, "--json", {".json"}, "report");
  for (const std::string& out : {a.chart, a.write_mesh, a.json}) refuse_overwriting_inputs(out, a.scene, req);

  BudgetConfig c;
  c.target = parse_target(a);
  c.modes = parse_modes(a.modes, "--modes");
  c.steps = a.steps, c.min_level = a.min_level, c.max_level = a.max_level;
  c.reference_area_samples = a.reference_samples, c.max_ssaa = a.max_ssaa, c.frames = a.frames;
  if (a.lod_normals == "carried") c.lod.normals = LodNormals::carried;
  else if (a.lod_normals == "recomputed") c.lod.normals = LodNormals::recomputed;
  else if (a.lod_normals == "creased") c.lod.normals = LodNormals::creased;
  else throw UsageError("--lod-normals must be 'carried', 'recomputed' or 'creased', got '" + a.lod_normals + "'");

  if (req.shape) c.shape = req.shape;
  else if (!req.spec.model) throw UsageError("budget: give a MODEL.obj or --shape sphere:...|torus:...|plane:...");
  if (a.min_level == 0 && c.shape) c.min_level = c.shape->kind == AnalyticShape::Kind::plane ? 1 : 3;  // not given
  ResolvedScene rs = resolve_request(req);
  c.scene = std::move(rs.scene);
  c.settings = rs.settings;

  const MachineInfo machine = machine_info();
  const bool tty = isatty(STDERR_FILENO);
  auto progress = [&](const BudgetProgress& p) {
    if (a.quiet) return;
    char line[200];
    std::snprintf(line, sizeof line, "budget: %s #%d: %zu triangles%s, error %.4g %s", shading_name(p.mode), p.renders,
                  p.point->triangles, p.point->area_samples ? (", " + std::to_string(p.point->area_samples) + "^2 samples").c_str() : "",
                  p.point->error, p.point->meets ? "meets" : "fails");
    if (tty) std::cerr << "\r\033[K" << line << std::flush;
    else std::cerr << line << "\n";
  };
  BudgetResult r;
  try {
    r = run_budget(c, progress);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (tty && !a.quiet) std::cerr << "\r\033[K";

  const std::string summary = budget_summary(c, r);
  std::cout << summary;
  MachineInfo m = machine;
  m.threads = req.base.threads;
  const std::string json = budget_json(c, r, m, command_line("shadelab budget"));
  auto write_text = [](const std::string& path, const std::string& text) { write_file_atomic(path, text.data(), text.size()); };
  auto write_mesh = [&](const std::string& path) {
    const BudgetModeResult& w = r.modes[std::size_t(r.recommended)];
    write_obj(path, r.recommended_mesh,
              "shadelab budget: recommended mesh for " + std::string(shading_name(w.mode)) + " mode, " +
                  std::to_string(r.recommended_mesh.triangle_count()) + " triangles\n" + command_line("shadelab budget"),
              true);
  };
  if (!a.json.empty()) write_text(a.json, json);
  if (!a.chart.empty()) {
    write_chart(a.chart, budget_chart(c, r, false, m));
    write_chart(time_chart_path(a.chart), budget_chart(c, r, true, m));
  }
  if (!a.write_mesh.empty()) {
    if (r.recommended >= 0) write_mesh(a.write_mesh);
    else warn("--write-mesh: nothing meets the target, so no mesh is written");
  }
  if (!a.out.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (!fs::is_directory(a.out)) throw OutputError(a.out + ": cannot create the output directory");
    write_text((fs::path(a.out) / "budget.json").string(), json);
    write_text((fs::path(a.out) / "summary.txt").string(), summary);
    write_chart((fs::path(a.out) / "error_vs_triangles.svg").string(), budget_chart(c, r, false, m));
    write_chart((fs::path(a.out) / "error_vs_time.svg").string(), budget_chart(c, r, true, m));
    if (r.recommended >= 0) write_mesh((fs::path(a.out) / "recommended.obj").string());
  }
  return r.recommended >= 0 ? kExitOk : kExitFailure;
}

}  // namespace

void add_budget_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      add_command(app, "budget",
                  "The cheapest configuration (mode, triangles, area-light samples, super-sampling) "
                  "whose image meets an error target against the best truth available",
                  "Per mode: the least geometry meeting the target (exponential search + bisection, the next smaller\n"
                  "verified to fail), at every area-light sample count 1..N (when the scene has area lights) and\n"
                  "super-sampling factor 1..K (--max-ssaa K > 1); each candidate timed; the fastest recommended.\n"
                  "Reference: --shape: the ray-cast surface; MODEL: the original mesh in Phong. Area lights at\n"
                  "--reference-samples^2, super-sampled K x K. Exit 1 (with the best error) when nothing meets the target.\n"
                  "--chart F.svg also writes F_time.svg (error against frame time). Scene flags as for render.\n");
  cmd->add_option("model", a->model, "OBJ model (levels of detail are searched)");
  add_scene_flags(*cmd, a->scene, {"WxH (default 400x300)", "an analytic surface (tessellation levels are searched)"});
  cmd->add_option("--target-rmse", a->target_rmse, "target: RMSE at most E (E > 0; 1/255 form accepted)");
  cmd->add_option("--target-max", a->target_max, "target: largest channel error at most E");
  cmd->add_option("--target-over", a->target_over, "target: at most P percent of pixels differ by more than T, as T:P (e.g. 1/255:0.5)");
  cmd->add_option("--region", a->region, "union (every pixel either image covers; default) | common (pixels both cover)")->capture_default_str();
  add_modes_flag(*cmd, a->modes);
  cmd->add_option("--steps", a->steps, "MODEL: budgets in the level-of-detail ladder, 2..256")->capture_default_str();
  cmd->add_option("--min-level", a->min_level, "--shape: smallest tessellation level searched (default 3; plane 1)");
  cmd->add_option("--max-level", a->max_level, "--shape: largest tessellation level searched, <= 4096")->capture_default_str();
  cmd->add_option("--reference-samples", a->reference_samples, "area lights: samples per side in the reference, searched from 1 (1..64)")
      ->capture_default_str();
  cmd->add_option("--max-ssaa", a->max_ssaa, "super-sample the reference K x K and search factors 1..K (1..8)")->capture_default_str();
  cmd->add_option("--frames", a->frames, "timed frames per candidate, after one untimed frame")->capture_default_str();
  cmd->add_option("--lod-normals", a->lod_normals, "MODEL: carried (original normals, creases kept) | recomputed (area-weighted smooth) | creased (area-weighted, split above 60 degrees)")
      ->capture_default_str();
  cmd->add_option("--json", a->json, "write every measured point, the choices and the machine as JSON");
  cmd->add_option("--chart", a->chart, "error against triangles (.svg or .png), and F_time.svg against time");
  cmd->add_option("--write-mesh", a->write_mesh, "write the recommended mesh (with normals) as OBJ");
  add_output_dir_flag(*cmd, a->out, "folder for budget.json, summary.txt, the charts and recommended.obj");
  add_threads_flag(*cmd, a->threads);
  add_limit_flags(*cmd, a->limits, LimitSet::renders);
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  on_run(*cmd, exit_code, [a] { return run(*a); });
}

}  // namespace shadelab::cli
