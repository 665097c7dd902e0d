// `shadelab budget`: the cheapest configuration of a scene whose image meets
// an error target against the best truth available. Per shading mode it finds
// the least geometry (tessellation level of an analytic shape, or level of
// detail of an OBJ model), and, where the scene has them, the fewest
// area-light samples and the smallest super-sampling factor, that meet the
// target; times each candidate; and recommends the fastest.
//
// Reference: for an analytic shape the ray-cast surface; for an OBJ model the
// original mesh in Phong mode. Both with every area light at
// `reference_area_samples`^2 samples and at `max_ssaa`^2 samples per pixel.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shadelab/analytic.h"
#include "shadelab/lab/bench.h"
#include "shadelab/diff.h"
#include "shadelab/lod.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"
#include "shadelab/report/svg_chart.h"

namespace shadelab {

struct BudgetTarget {
  enum class Metric { rmse, max, over };
  enum class Region {
    union_,  // every pixel covered in either image (the background where one is uncovered)
    common,  // only the pixels both cover (shading error, as the convergence tables)
  };
  Metric metric = Metric::rmse;
  double value = 0.01;    // rmse / max: the bound; over: P, percent of the region's pixels
  double threshold = 0;   // over: T, a pixel counts when its largest channel error exceeds T
  Region region = Region::union_;
};
const char* budget_metric_name(BudgetTarget::Metric m);  // "rmse", "max", "over"
const char* budget_region_name(BudgetTarget::Region r);  // "union", "common"

// The error of one image against the reference, over one region.
struct BudgetError {
  double rmse = 0, max_abs = 0, over_percent = 0;
  std::uint64_t pixels = 0;  // pixels in the region
};

// One measured configuration.
struct BudgetPoint {
  Shading mode = Shading::phong;
  int level = 0;             // analytic shapes: tessellation level; OBJ: 0
  int lod = -1;              // OBJ: index into the ladder (0 = the original); shapes: -1
  std::size_t triangles = 0;
  int area_samples = 0;      // per side, for every area light (n x n); 0 = the scene has none
  int ssaa = 1;              // super-sampling factor per side
  BudgetError on_union, on_common;
  double error = 0;          // the target's metric over the target's region
  bool meets = false;
  double ms_median = 0;      // NaN until timed
  int frames = 0;            // timed frames behind ms_median
};

struct BudgetConfig {
  Scene scene;              // camera, lights, materials; for an OBJ model, its original mesh
  RenderSettings settings;  // size, lighting, terms, threads (shading is set per mode)
  std::optional<AnalyticShape> shape;  // set: the analytic reference and its tessellations
  std::vector<Shading> modes{Shading::flat, Shading::gouraud, Shading::phong};
  BudgetTarget target;
  int min_level = 3, max_level = 1024;  // analytic shapes: every level in between
  int steps = 16;                       // OBJ models: budgets in the LOD ladder
  LodOptions lod;
  int reference_area_samples = 16;      // per side; searched from 1 to this
  int max_ssaa = 1;                     // > 1: the reference is super-sampled and 1..max_ssaa searched
  int frames = 5;                       // timed frames per candidate, after one untimed frame
};

struct BudgetModeResult {
  Shading mode = Shading::phong;
  std::optional<BudgetPoint> chosen;        // the fastest configuration meeting the target
  std::optional<BudgetPoint> next_smaller;  // the chosen one's next smaller geometry (fails the target)
  std::optional<BudgetPoint> fewer_samples; // the chosen one with one area-light sample less per side (when searched)
  std::optional<BudgetPoint> lower_ssaa;    // the chosen one at ssaa - 1 (when searched)
  std::vector<BudgetPoint> points;          // every configuration measured, in the order measured
  std::vector<BudgetPoint> candidates;      // per sampling setting, its least geometry meeting the target
  int renders = 0;                          // candidate renders the search took (timing frames not counted)
  double best_error = 0;                    // smallest error measured
  std::string verdict;                      // why it is not recommended (empty for the recommendation)
};

struct BudgetResult {
  std::vector<BudgetModeResult> modes;
  int recommended = -1;           // index into modes; -1: nothing meets the target
  std::string reference;          // what the reference is, in words
  std::string limited_by;         // what limits the recommended budget (silhouette or shading), in words
  std::vector<std::size_t> ladder_triangles;  // OBJ: the ladder, original first
  std::vector<int> area_samples_searched, ssaa_searched;  // empty = not searched
  int reference_area_samples = 0;
  int levels_lo = 0, levels_hi = 0;  // analytic: levels searched
  Mesh recommended_mesh;          // with normals and materials
};

struct BudgetProgress {
  Shading mode;
  const BudgetPoint* point;  // just measured
  int renders;               // renders so far for this mode
};
using BudgetProgressFn = std::function<void(const BudgetProgress&)>;

// Checks the config (UsageError: a non-positive target, modes, ranges; an OBJ
// model whose LOD cannot get smaller) and runs the search.
BudgetResult run_budget(const BudgetConfig& config, const BudgetProgressFn& progress = {});

// The same metric as the search, for re-rendering a chosen point independently.
BudgetError budget_error(const Image& image, const Coverage& coverage, const Image& reference, const Coverage& reference_coverage,
                         BudgetTarget::Region region, double threshold);

std::string budget_summary(const BudgetConfig& config, const BudgetResult& result);
std::string budget_json(const BudgetConfig& config, const BudgetResult& result, const MachineInfo& machine,
                        const std::string& command);
// Error against triangles (x_is_time false) or against median frame time,
// one series per mode, the target as a guide line, the chosen points marked.
Chart budget_chart(const BudgetConfig& config, const BudgetResult& result, bool x_is_time, const MachineInfo& machine);

}  // namespace shadelab
