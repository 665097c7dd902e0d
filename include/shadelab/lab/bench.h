// Speed against accuracy: the sweep behind `shadelab bench`. Every point of a
// grid (shape x tessellation level x mode x resolution x light rig) is timed
// over steady-state frames and, where an analytic truth exists, measured
// against it; the rows become CSV, JSON and charts.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "shadelab/analytic.h"
#include "shadelab/light.h"
#include "shadelab/material.h"
#include "shadelab/render.h"
#include "shadelab/report/svg_chart.h"

namespace shadelab {

// One shape of the sweep: an analytic surface tessellated at each level, or an
// OBJ file (no truth: timing only, error columns NaN).
struct BenchShape {
  std::string name;          // "sphere", "torus", or the OBJ file's name
  std::string spec;          // "sphere:0,0,0,1", or the OBJ path
  bool analytic = true;
  AnalyticShape shape;       // analytic only
  std::vector<int> levels;   // analytic only: tessellate(shape, level)
};

// "sphere" (sphere:0,0,0,1), "torus" (torus:0,0,0,1,0.35), or a full
// analytic spec as parse_shape reads it. Throws UsageError.
BenchShape bench_shape(const std::string& text, const std::vector<int>& levels);

// One shard of a sweep, "K/N". The sweep's points (bench_points) are dealt
// out by tessellation level: unit u is every mode of the u-th (shape, size,
// rig, level) in the canonical order, and shard K holds the units with
// u mod N = K-1. The modes of one level are so timed side by side on one
// machine (a plain point stripe would put every Phong point on one machine
// whenever N is a multiple of the mode count), and the costly fine levels
// spread over all shards. 1/1 is the whole sweep.
struct BenchShard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
  bool contains_unit(std::size_t unit) const { return unit % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1); }
  bool whole() const { return count == 1; }
};
// "K/N" with 1 <= K <= N; throws UsageError naming what is wrong.
BenchShard parse_bench_shard(const std::string& text);

struct BenchConfig {
  std::string preset;
  std::vector<BenchShape> shapes;
  std::vector<Shading> modes{Shading::flat, Shading::gouraud, Shading::phong};
  std::vector<glm::ivec2> sizes;
  std::vector<std::string> rigs;
  int warmup = 1;   // untimed frames per point
  int frames = 5;   // timed frames per point: median, min, max
  int threads = 0;  // 0 = all hardware threads
  std::string lighting = "blinn-phong";
  std::vector<MaterialParam> params;  // the model's own parameters (--param), on every material
  // The specular highlight region: pixels where the truth rendered with the
  // specular term alone exceeds this in some channel.
  double highlight_threshold = 0.1;
  BenchShard shard;  // run only these points (the outputs hold only them)
};

// quick (CI: ~10 s on 2 cores), default, full, docs (the figures of docs/).
// Throws UsageError naming the presets.
BenchConfig bench_preset(const std::string& name);
std::vector<std::string> bench_preset_names();

// Light rigs, given for a unit object at the origin seen from +Z and scaled
// to an object's bounding sphere: reference (the convergence scene's key
// point light + blue directional fill), three (three coloured point lights),
// area (a 4x4-sample area key light + the fill). Throws UsageError.
std::vector<Light> bench_rig(const std::string& name, glm::vec3 center = glm::vec3(0.0f), float radius = 1.0f);
std::vector<std::string> bench_rig_names();

struct BenchRow {
  std::size_t point = 0;  // index in the canonical order of the whole sweep (bench_points)
  std::string host, cpu;  // the machine that timed it (gethostname, /proc/cpuinfo "model name")
  std::string shape, shape_spec, rig;
  int level = 0;  // 0 for OBJ models
  Shading mode = Shading::phong;
  std::uint64_t triangles = 0;
  int width = 0, height = 0, lights = 0, threads = 0, frames = 0;
  double ms_median = 0, ms_min = 0, ms_max = 0;
  // Where the time goes: median over the timed frames of each stage.
  double ms_vertex = 0, ms_setup = 0, ms_raster = 0, ms_shade = 0;
  std::uint64_t covered_pixels = 0, pixels_shaded = 0, fragments = 0, triangles_setup = 0;
  // Against the analytic truth over the pixels both cover (NaN without truth).
  double rmse = 0, max_abs = 0, psnr_db = 0, mae = 0;
  // The same restricted to the highlight region.
  double highlight_rmse = 0, highlight_max_abs = 0;
  std::uint64_t highlight_pixels = 0, compared_pixels = 0, coverage_mismatch = 0;
};

struct BenchProgress {
  std::size_t done = 0, total = 0;
  const BenchRow* row = nullptr;  // the point just measured
};
using BenchProgressFn = std::function<void(const BenchProgress&)>;

// One grid point, in the canonical order run_bench measures them: shape,
// size, rig, level, mode (the last varies fastest). The order depends only on
// the config, so every machine numbers the points alike.
struct BenchPoint {
  std::size_t index = 0;
  std::string shape, rig;
  int level = 0;  // 0 for OBJ models
  Shading mode = Shading::phong;
  int width = 0, height = 0;
};
std::vector<BenchPoint> bench_points(const BenchConfig& config);
// "sphere L16 phong 400x300 reference".
std::string bench_point_text(const BenchPoint& point);

// Number of grid points `config` describes (the whole sweep, every shard).
std::size_t bench_point_count(const BenchConfig& config);
// Whether point `index` belongs to config.shard (see BenchShard).
bool bench_in_shard(const BenchConfig& config, std::size_t index);
// Number of them in config.shard.
std::size_t bench_shard_point_count(const BenchConfig& config);
// Runs the sweep. One Renderer is reused for every frame. Throws UsageError
// for an empty grid or bad settings, InputError for an unreadable OBJ.
std::vector<BenchRow> run_bench(const BenchConfig& config, const BenchProgressFn& progress = {});

struct MachineInfo {
  std::string host;        // gethostname()
  std::string cpu;         // /proc/cpuinfo "model name"
  int cores = 0;           // hardware threads
  int threads = 0;         // threads the renderer used
  std::string build_type;  // from NDEBUG / __OPTIMIZE__
  std::string compiler;
  std::string isa;         // build and run-time ISA, where the pipeline reports it
  std::string os;
  std::string loadavg;     // /proc/loadavg when the sweep started
};
MachineInfo machine_info();

// Where each mode's RMSE curve (against triangles, per shape, size and rig)
// crosses `target_rmse`, interpolated linearly in log-log between the two
// levels around the crossing; triangles and time at that point.
struct EqualErrorMode {
  Shading mode = Shading::phong;
  bool reached = false;         // false: even the finest level is above target
  bool at_coarsest = false;     // already at or below target at the coarsest level
  double level = 0, triangles = 0, ms = 0;
  double best_rmse = 0;         // the mode's smallest RMSE in the sweep
};
struct EqualError {
  std::string shape, rig;
  int width = 0, height = 0;
  double target_rmse = 0;
  std::vector<EqualErrorMode> modes;
  const EqualErrorMode* find(Shading m) const;
};
std::vector<EqualError> equal_error(const std::vector<BenchRow>& rows, const std::vector<double>& targets);

inline constexpr const char* kBenchCsvHeader =
    "shape,mode,triangles,width,height,ms_median,ms_min,ms_max,rmse,max_abs,psnr_db,"
    "level,rig,lights,threads,frames,ms_vertex,ms_setup,ms_raster,ms_shade,covered_pixels,pixels_shaded,fragments,"
    "triangles_setup,mae,highlight_rmse,highlight_max_abs,highlight_pixels,compared_pixels,coverage_mismatch,shape_spec,"
    "point,host,cpu";
std::string bench_csv(const std::vector<BenchRow>& rows);

// Where merged results came from (bench_json's "merge" section).
struct BenchMergeInfo {
  std::vector<std::string> sources;     // the shard folders, in the order given
  std::vector<BenchShard> shards;       // the shard each one ran
  std::vector<MachineInfo> machines;    // the machine each one ran on
  std::vector<std::size_t> missing;     // points of the sweep no shard holds
};
std::string bench_json(const BenchConfig& config, const std::vector<BenchRow>& rows, const MachineInfo& machine,
                       const std::vector<EqualError>& equal, const std::string& command,
                       const BenchMergeInfo* merge = nullptr);

// The charts of one (shape, size, rig): RMSE against median frame time (with
// the Pareto front), RMSE against triangles, time against triangles, and the
// highlight-region RMSE against triangles. `target_rmse` draws the
// equal-error guide and call-outs.
enum class BenchChartKind { error_vs_time, error_vs_triangles, time_vs_triangles, highlight_vs_triangles };
Chart bench_chart(BenchChartKind kind, const std::vector<BenchRow>& rows, const std::string& shape, glm::ivec2 size,
                  const std::string& rig, double target_rmse, const MachineInfo& machine);

// Writes DIR/results.csv, DIR/results.json and the charts (SVG and PNG) of
// the first analytic shape, size and rig as DIR/error_vs_time.svg etc., and
// of every other combination under DIR/charts/. Returns the files written.
std::vector<std::string> write_bench_outputs(const std::string& dir, const BenchConfig& config,
                                             const std::vector<BenchRow>& rows, const MachineInfo& machine,
                                             double target_rmse, const std::string& command,
                                             const BenchMergeInfo* merge = nullptr);

// ---------------------------------------------------------------------------
// Sweeps over several machines: each runs `bench --shard K/N`, then `bench
// merge` joins their folders (src/lab/bench_merge.cpp).

// One finished run, read back from DIR/results.json.
struct BenchRun {
  std::string dir;
  BenchConfig config;
  BenchShard shard;
  MachineInfo machine;
  std::vector<BenchRow> rows;
};
// Throws InputError (file, what is wrong) for a missing or malformed file.
BenchRun read_bench_run(const std::string& dir);

struct BenchMerged {
  BenchConfig config;          // the shared config, shard 1/1
  std::vector<BenchRow> rows;  // in point order
  BenchMergeInfo info;
};
// Joins runs of one sweep. Throws InputError when their configs differ (the
// first differing setting named) or when two runs hold the same point;
// points no run holds are listed in info.missing.
BenchMerged merge_bench_runs(const std::vector<BenchRun>& runs);

}  // namespace shadelab
