// `shadelab bench`: the speed/accuracy sweep -> DIR/results.csv,
// DIR/results.json and the charts. The sweep itself is the library's
// (src/lab/bench_sweep.cpp); this file parses flags and reports progress.
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <filesystem>
#include <set>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "core/strict_parse.h"
#include "shadelab/lab/bench.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct Args {
  std::string preset, out, chart, shapes, levels, modes, sizes, rigs, lighting, shard;
  std::vector<std::string> models, params;
  ThreadsFlag threads;
  bool quick = false, quiet = false;
  std::optional<int> frames, warmup;
  double target_rmse = 0.001;
  std::optional<double> highlight_threshold;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') out.push_back(cur), cur.clear();
    else cur += c;
  }
  out.push_back(cur);
  for (const std::string& x : out)
    if (x.empty()) throw UsageError("empty item in the list '" + s + "'");
  return out;
}

// Shape specs contain commas themselves ("torus:0,0,0,1,0.35"): split on
// commas that start a new shape name instead.
std::vector<std::string> split_shapes(const std::string& s) {
  std::vector<std::string> out;
  for (const std::string& item : split(s)) {
    const bool starts_name = !item.empty() && std::isalpha(static_cast<unsigned char>(item[0]));
    if (starts_name || out.empty()) out.push_back(item);
    else out.back() += "," + item;
  }
  return out;
}

int run(const Args& a) {
  if (a.quick && !a.preset.empty() && a.preset != "quick")
    throw UsageError("--quick is --preset quick; it cannot be combined with --preset " + a.preset);
  BenchConfig c = bench_preset(a.quick ? "quick" : a.preset.empty() ? "default" : a.preset);
  c.threads = a.threads.parse();
  const std::vector<int> levels = a.levels.empty() ? std::vector<int>{} : parse_levels(a.levels);
  if (!a.shapes.empty()) {
    c.shapes.clear();
    if (a.shapes != "none") {
      const std::vector<int> lv = levels.empty() ? bench_preset(c.preset).shapes.front().levels : levels;
      for (const std::string& s : split_shapes(a.shapes)) c.shapes.push_back(bench_shape(s, lv));
    }
  } else if (!levels.empty()) {
    for (BenchShape& s : c.shapes) s.levels = levels;
  }
  for (const std::string& m : a.models) {
    if (!std::filesystem::exists(m)) throw InputError(m, 0, "no such file");
    BenchShape b;
    b.analytic = false;
    b.spec = m;
    b.name = std::filesystem::path(m).filename().string();
    c.shapes.push_back(b);
  }
  if (!a.modes.empty()) c.modes = parse_modes(a.modes, "--modes");
  if (!a.sizes.empty()) {
    c.sizes.clear();
    for (const std::string& s : split(a.sizes)) c.sizes.push_back(parse_size(s));
  }
  if (!a.rigs.empty()) {
    c.rigs.clear();
    for (const std::string& r : split(a.rigs)) {
      (void)bench_rig(r);
      c.rigs.push_back(r);
    }
  }
  if (!a.lighting.empty()) {
    check_lighting(a.lighting);
    c.lighting = a.lighting;
  }
  apply_param_flags(a.params, c.lighting, c.params);
  if (!a.shard.empty()) c.shard = parse_bench_shard(a.shard);
  if (a.frames) c.frames = *a.frames;
  if (a.warmup) c.warmup = *a.warmup;
  if (a.highlight_threshold) c.highlight_threshold = *a.highlight_threshold;
  if (!(c.highlight_threshold >= 0 && c.highlight_threshold < 1))
    throw UsageError("--highlight-threshold must be in [0, 1)");
  if (!(a.target_rmse > 0) || !std::isfinite(a.target_rmse)) throw UsageError("--target-rmse must be > 0");
  check_output_file(a.chart, "--chart", {".svg", ".png"});
  if (a.out.empty()) throw UsageError("bench: --out DIR is required");  // not CLI11's: `bench merge` has its own

  const MachineInfo machine = machine_info();
  const bool tty = isatty(STDERR_FILENO);
  const std::size_t total = bench_shard_point_count(c);
  if (!a.quiet)
    std::cerr << "shadelab bench: " << total << " points"
              << (c.shard.whole() ? std::string() : " (shard " + a.shard + " of " + std::to_string(bench_point_count(c)) + ")") << " (" << c.warmup << " warm-up + " << c.frames << " timed frames each), preset "
              << c.preset << "\n";
  auto progress = [&](const BenchProgress& p) {
    if (a.quiet) return;
    const BenchRow& r = *p.row;
    char line[256];
    std::snprintf(line, sizeof line, "[%3zu/%zu] %s L%d %s %dx%d %s: %zu tris, %.3g ms", p.done, p.total, r.shape.c_str(), r.level,
                  shading_name(r.mode), r.width, r.height, r.rig.c_str(), static_cast<std::size_t>(r.triangles), r.ms_median);
    std::string s = line;
    if (std::isfinite(r.rmse)) s += ", RMSE " + std::to_string(r.rmse).substr(0, 8);
    if (tty) std::cerr << "\r\033[K" << s << (p.done == p.total ? "\n" : "") << std::flush;
    else std::cerr << s << "\n";
  };
  const std::vector<BenchRow> rows = run_bench(c, progress);
  const std::string cmd = command_line("shadelab bench");
  const std::vector<std::string> files = write_bench_outputs(a.out, c, rows, machine, a.target_rmse, cmd);

  if (!a.chart.empty()) {
    const BenchShape* first = nullptr;
    for (const BenchShape& s : c.shapes)
      if (s.analytic && !first) first = &s;
    if (first) {
      MachineInfo m = machine;
      m.threads = rows.front().threads;
      write_chart(a.chart, bench_chart(BenchChartKind::error_vs_time, rows, first->name, c.sizes.front(), c.rigs.front(), a.target_rmse, m));
      const std::filesystem::path p(a.chart);
      const std::string second = (p.parent_path() / (p.stem().string() + "_triangles" + p.extension().string())).string();
      write_chart(second, bench_chart(BenchChartKind::error_vs_triangles, rows, first->name, c.sizes.front(), c.rigs.front(), a.target_rmse, m));
    } else {
      warn("--chart: no analytic shape in the sweep, so there is no error to chart");
    }
  }

  // Summary on stdout: where Gouraud meets Phong.
  for (const EqualError& e : equal_error(rows, {a.target_rmse})) {
    const EqualErrorMode* p = e.find(Shading::phong);
    const EqualErrorMode* g = e.find(Shading::gouraud);
    std::printf("%s %dx%d %s, RMSE %.3g:", e.shape.c_str(), e.width, e.height, e.rig.c_str(), e.target_rmse);
    for (const EqualErrorMode& x : e.modes) {
      if (x.reached) std::printf("  %s %s%.0f triangles (level %.0f) %.3g ms", shading_name(x.mode), x.at_coarsest ? "<=" : "", x.triangles, x.level, x.ms);
      else std::printf("  %s not reached (best %.3g)", shading_name(x.mode), x.best_rmse);
    }
    if (p && g && p->reached && g->reached && !p->at_coarsest)
      std::printf("  => Gouraud needs %.3gx the triangles, %.3gx the time", g->triangles / p->triangles, g->ms / p->ms);
    std::printf("\n");
  }
  std::printf("wrote %s/results.csv, results.json and %zu charts\n", a.out.c_str(), files.size() - 2);
  return kExitOk;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  double target_rmse = 0.001;
  bool allow_missing = false;
};

int run_merge(const MergeArgs& a) {
  std::vector<BenchRun> runs;
  for (const std::string& d : a.dirs) runs.push_back(read_bench_run(d));
  const BenchMerged m = merge_bench_runs(runs);
  if (!(a.target_rmse > 0) || !std::isfinite(a.target_rmse)) throw UsageError("--target-rmse must be > 0");
  if (!m.info.missing.empty()) {
    const std::vector<BenchPoint> points = bench_points(m.config);
    std::string list;
    for (std::size_t i = 0; i < m.info.missing.size() && i < 10; ++i)
      list += "\n  point " + std::to_string(m.info.missing[i]) + ": " + bench_point_text(points[m.info.missing[i]]);
    if (m.info.missing.size() > 10) list += "\n  ... and " + std::to_string(m.info.missing.size() - 10) + " more";
    const std::string text = std::to_string(m.info.missing.size()) + " of the sweep's " + std::to_string(points.size()) +
                             " points are in none of the folders (a shard missing or unfinished?):" + list;
    if (!a.allow_missing) {
      std::cerr << "shadelab: error: " << text << "\nnothing written; --allow-missing merges what there is\n";
      return kExitFailure;
    }
    warn(text);
  }
  std::set<std::string> machines;
  for (const BenchRow& r : m.rows) machines.insert(r.host + " (" + r.cpu + ")");
  const std::vector<std::string> files =
      write_bench_outputs(a.out, m.config, m.rows, m.info.machines.front(), a.target_rmse, command_line("shadelab bench merge"), &m.info);
  std::printf("merged %zu folders: %zu of %zu points, timed on %zu machine%s\n", a.dirs.size(), m.rows.size(),
              bench_point_count(m.config), machines.size(), machines.size() == 1 ? "" : "s");
  for (const std::string& name : machines) std::printf("  %s\n", name.c_str());
  std::printf("wrote %s/results.csv, results.json and %zu charts\n", a.out.c_str(), files.size() - 2);
  return kExitOk;
}

void add_merge_command(CLI::App& bench, int& exit_code) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd =
      add_command(bench, "merge", "Join the output folders of `bench --shard K/N` runs into one sweep: CSV, JSON, charts",
                  "Reads DIR/results.json of each folder (results.csv is a flat copy of it). The folders must be shards of one\n"
                  "sweep (the same grid, frames, threads and lighting) and hold each point once: otherwise exit 3 naming the\n"
                  "folder and the point. Points no folder holds are listed and the merge fails (exit 1, nothing written)\n"
                  "unless --allow-missing. Charts mark the points timed on each machine (host name and CPU model).\n"
                  "docs/sweeps.md fans a sweep out with GNU parallel and with a Slurm job array.\n");
  cmd->add_option("dirs", a->dirs, "output folders of bench --shard runs")->required();
  add_output_dir_flag(*cmd, a->out, "output directory of the merged sweep")->required();
  cmd->add_option("--target-rmse", a->target_rmse, "the equal-error level the charts use")->capture_default_str();
  cmd->add_flag("--allow-missing", a->allow_missing, "merge even if some points are in no folder (listed in results.json)");
  on_run(*cmd, exit_code, [a] { return run_merge(*a); });
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("bench", "Speed against accuracy: time and error of every mode over a grid of shapes, "
                                              "tessellations, sizes and light rigs -> CSV, JSON, charts");
  std::string presets;
  for (const auto& p : bench_preset_names()) presets += (presets.empty() ? "" : " | ") + p;
  std::string rigs;
  for (const auto& r : bench_rig_names()) rigs += (rigs.empty() ? "" : ",") + r;
  cmd->footer(std::string("Writes DIR/results.csv, DIR/results.json, DIR/error_vs_time.svg|png, error_vs_triangles, time_vs_triangles,\n"
                          "highlight_error_vs_triangles (and DIR/charts/ for every other shape, size and rig). Error is against the\n"
                          "ray-cast analytic shape (OBJ models: time only). Progress goes to stderr (one line per point, or one\n"
                          "updating line on a terminal). Presets: quick (sphere+torus, levels 8..512, 320x240, ~10 s), default\n"
                          "(levels 8..1024, 400x300+800x600, rigs reference+three), full (+1920x1080, +area rig), docs.\n"
                          "Over several machines: each runs --shard K/N (rows record host and CPU), then\n"
                          "`shadelab bench merge DIR... --out DIR` joins them (docs/sweeps.md).\n") +
              kExitCodesHelp);
  cmd->add_option("--preset", a->preset, "grid: " + presets + " (default: default)");
  cmd->add_flag("--quick", a->quick, "the small grid (--preset quick): under a minute, for CI and smoke tests");
  add_output_dir_flag(*cmd, a->out, "output directory (required)");
  cmd->add_option("--shard", a->shard, "run only shard K of N (K/N, 1 <= K <= N): the tessellation levels (each with all its modes) "
                                       "whose index is K-1 mod N; join the folders with `bench merge`");
  cmd->add_option("--chart", a->chart, "also write the error-vs-time chart here (.svg or .png) and FILE_triangles.EXT");
  cmd->add_option("--model", a->models, "also time an OBJ model (repeatable; no analytic truth, so no error)");
  cmd->add_option("--shapes", a->shapes, "analytic shapes: sphere,torus or specs like sphere:0,0,0,1 ('none': models only)");
  add_levels_flag(*cmd, a->levels, "tessellation levels, e.g. 8,16,32 (sphere: L x L/2, about L^2 triangles)");
  add_modes_flag(*cmd, a->modes);
  cmd->add_option("--sizes,--size", a->sizes, "image sizes WxH,WxH");
  cmd->add_option("--rigs", a->rigs, "light rigs: " + rigs);
  add_lighting_flag(*cmd, a->lighting);
  add_param_flag(*cmd, a->params);
  cmd->add_option("--frames", a->frames, "timed frames per point (median, min, max)");
  cmd->add_option("--warmup", a->warmup, "untimed frames before them");
  add_threads_flag(*cmd, a->threads);
  cmd->add_option("--target-rmse", a->target_rmse, "the equal-error level the charts and summary use")->capture_default_str();
  cmd->add_option("--highlight-threshold", a->highlight_threshold,
                  "highlight region: truth's specular-only value above this (default 0.1)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  add_merge_command(*cmd, exit_code);
  cmd->callback([a, cmd, &exit_code] {
    for (const CLI::App* sub : cmd->get_subcommands())
      if (sub->parsed()) return;  // `bench merge`: its own callback ran
    exit_code = guarded([&] { return run(*a); });
  });
}

}  // namespace shadelab::cli
