// The budget search: per mode and per sampling setting (area-light samples,
// super-sampling), the least geometry meeting the target, found by an
// exponential search up the geometry ladder and a bisection back, with the
// neighbour below the answer verified; then every candidate is timed and the
// fastest wins.
#include "shadelab/lab/budget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>
#include <variant>

#include "lab/budget_text.h"
#include "shadelab/report/contact_sheet.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"

namespace shadelab {
namespace {

using namespace budget_text;

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? kNaN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool has_area_lights(const Scene& s) {
  for (const Light& l : s.lights)
    if (std::holds_alternative<AreaLight>(l)) return true;
  return false;
}

void set_area_samples(Scene& s, int n) {
  for (Light& l : s.lights)
    if (auto* a = std::get_if<AreaLight>(&l)) a->samples_u = a->samples_v = n;
}

// An image at output size with its coverage: a pixel is covered when any of
// its k x k sub-samples is.
struct Shot {
  Image image;
  Coverage coverage;
};
Shot shot_of(const Frame& f, int k) {
  Shot s{box_downsample(f, k), {}};
  s.coverage.assign(std::size_t(s.image.width) * std::size_t(s.image.height), 0);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      if (f.coverage[f.index(x, y)]) s.coverage[std::size_t(y / k) * std::size_t(s.image.width) + std::size_t(x / k)] = 1;
  return s;
}

// The geometry ladder, smallest first: tessellation levels of the shape, or
// the OBJ model's levels of detail.
class Geometry {
 public:
  explicit Geometry(const BudgetConfig& c) : c_(c) {
    if (c.shape) return;
    ladder_ = lod_ladder(c.scene.mesh, c.steps, c.lod);
    std::reverse(ladder_.begin(), ladder_.end());
  }
  int size() const { return c_.shape ? c_.max_level - c_.min_level + 1 : int(ladder_.size()); }
  int level(int g) const { return c_.shape ? c_.min_level + g : 0; }
  int lod(int g) const { return c_.shape ? -1 : size() - 1 - g; }
  // The next rung of the exponential search: double the level (shapes) or
  // step twice as far down the already geometric ladder (OBJ).
  int gallop(int g, int step) const { return c_.shape ? level(g) * 2 - c_.min_level : g + step; }
  Mesh mesh(int g) const {
    if (!c_.shape) return ladder_[std::size_t(g)].mesh;
    Mesh m = tessellate(*c_.shape, level(g));
    m.materials = c_.scene.mesh.materials;
    return m;
  }
  std::vector<std::size_t> ladder_triangles() const {
    std::vector<std::size_t> out;
    for (auto it = ladder_.rbegin(); it != ladder_.rend(); ++it) out.push_back(it->mesh.triangle_count());
    return out;
  }

 private:
  const BudgetConfig& c_;
  std::vector<LodLevel> ladder_;
};

class Search {
 public:
  Search(const BudgetConfig& c, const Geometry& geo) : c_(c), geo_(geo), renderer_(c.settings), work_(c.scene) {}

  void render_reference() {
    Scene ref = c_.scene;
    if (has_area_lights(ref)) set_area_samples(ref, c_.reference_area_samples);
    RenderSettings rs = c_.settings;
    rs.width *= c_.max_ssaa, rs.height *= c_.max_ssaa;
    rs.shading = Shading::phong;
    Frame f;
    if (c_.shape) {
      render_analytic(*c_.shape, ref, rs, f);
      reference_ = shot_of(f, c_.max_ssaa);
    } else {
      renderer_.set_settings(rs);
      reference_ = shot_of(renderer_.render(ref), c_.max_ssaa);
    }
  }

  // Renders (or recalls) one configuration and measures its error.
  const BudgetPoint& eval(Shading mode, int g, int n, int k) {
    const auto key = std::make_tuple(int(mode), g, n, k);
    if (auto it = cache_.find(key); it != cache_.end()) return points_[it->second];
    use(g, n);
    BudgetPoint p;
    p.mode = mode, p.level = geo_.level(g), p.lod = geo_.lod(g), p.triangles = work_.mesh.triangle_count();
    p.area_samples = n, p.ssaa = k;
    const auto t0 = std::chrono::steady_clock::now();
    const Shot s = render(mode, k);
    p.ms_median = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    p.frames = 1;
    const double thr = c_.target.metric == BudgetTarget::Metric::over ? c_.target.threshold : kDefaultDiffThreshold;
    p.on_union = budget_error(s.image, s.coverage, reference_.image, reference_.coverage, BudgetTarget::Region::union_, thr);
    p.on_common = budget_error(s.image, s.coverage, reference_.image, reference_.coverage, BudgetTarget::Region::common, thr);
    p.error = metric_of(c_.target, c_.target.region == BudgetTarget::Region::union_ ? p.on_union : p.on_common);
    p.meets = p.error <= c_.target.value;
    ++renders_[int(mode)];
    cache_[key] = points_.size();
    points_.push_back(p);
    if (progress_) progress_(BudgetProgress{mode, &points_.back(), renders_[int(mode)]});
    return points_.back();
  }

  // Steady-state time of one configuration: one untimed frame, then the median of c.frames.
  void time(BudgetPoint& p, int g) {
    use(g, p.area_samples);
    render(p.mode, p.ssaa);
    std::vector<double> ms;
    for (int i = 0; i < c_.frames; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      render(p.mode, p.ssaa);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    p.ms_median = median_of(ms);
    p.frames = c_.frames;
    points_[cache_.at(std::make_tuple(int(p.mode), g, p.area_samples, p.ssaa))] = p;
  }

  // The least geometry at or above `lower` meeting the target with n samples
  // and factor k, or -1. Exponential search up from `lower`, bisection back
  // down, then the neighbour below is verified; where it also meets the
  // target (error not monotone there) the search keeps stepping down.
  int least(Shading mode, int n, int k, int lower) {
    const int top = geo_.size() - 1;
    int fail = lower - 1, pass = -1;
    for (int g = lower, step = 1;; step *= 2) {
      if (eval(mode, g, n, k).meets) {
        pass = g;
        break;
      }
      fail = g;
      if (g == top) return -1;
      g = std::min(top, std::max(g + 1, geo_.gallop(g, step)));
    }
    while (pass - fail > 1) {
      int mid = (pass + fail) / 2;
      if (c_.shape && fail >= 0) {  // levels: the geometric midpoint, since error falls like a power of the level
        const double lv = std::sqrt(double(geo_.level(fail)) * double(geo_.level(pass)));
        mid = std::clamp(int(std::lround(lv)) - c_.min_level, fail + 1, pass - 1);
      }
      (eval(mode, mid, n, k).meets ? pass : fail) = mid;
    }
    while (pass > 0 && eval(mode, pass - 1, n, k).meets) --pass;
    return pass;
  }

  const std::vector<BudgetPoint>& points() const { return points_; }
  std::vector<BudgetPoint> points_of(Shading mode) const {
    std::vector<BudgetPoint> out;
    for (const BudgetPoint& p : points_)
      if (p.mode == mode) out.push_back(p);
    return out;
  }
  int renders(Shading mode) const {
    auto it = renders_.find(int(mode));
    return it == renders_.end() ? 0 : it->second;
  }
  std::optional<BudgetPoint> find(Shading mode, int g, int n, int k) const {
    auto it = cache_.find(std::make_tuple(int(mode), g, n, k));
    if (it == cache_.end()) return std::nullopt;
    return points_[it->second];
  }
  BudgetProgressFn progress_;

 private:
  void use(int g, int n) {
    if (g != current_g_) work_.mesh = geo_.mesh(g), current_g_ = g;
    if (n > 0) set_area_samples(work_, n);
  }
  Shot render(Shading mode, int k) {
    RenderSettings rs = c_.settings;
    rs.shading = mode;
    rs.width *= k, rs.height *= k;
    renderer_.set_settings(rs);
    return shot_of(renderer_.render(work_), k);
  }

  const BudgetConfig& c_;
  const Geometry& geo_;
  Renderer renderer_;
  Scene work_;
  int current_g_ = -1;
  Shot reference_;
  std::map<std::tuple<int, int, int, int>, std::size_t> cache_;
  std::vector<BudgetPoint> points_;
  std::map<int, int> renders_;
};

int geometry_index(const BudgetConfig& c, const BudgetPoint& p, int ladder_size) {
  return c.shape ? p.level - c.min_level : ladder_size - 1 - p.lod;
}

void check_config(const BudgetConfig& c) {
  const BudgetTarget& t = c.target;
  if (!(t.value > 0) || !std::isfinite(t.value)) throw UsageError("budget: the target must be a finite number > 0, got " + fmt("%g", t.value));
  if (t.metric == BudgetTarget::Metric::over) {
    if (!(t.threshold > 0) || !std::isfinite(t.threshold))
      throw UsageError("budget: --target-over T:P needs a threshold T > 0, got " + fmt("%g", t.threshold));
    if (t.value >= 100) throw UsageError("budget: --target-over T:P needs P < 100 percent, got " + fmt("%g", t.value));
  }
  if (c.modes.empty()) throw UsageError("budget: no modes to search");
  for (Shading m : c.modes)
    if (m == Shading::mask) throw UsageError("budget: mask mode has no shading to budget");
  if (c.shape) {
    const int lowest = c.shape->kind == AnalyticShape::Kind::plane ? 1 : 3;  // plane: subdivisions; sphere, torus: segments
    if (c.min_level < lowest || c.max_level < c.min_level || c.max_level > 4096)
      throw UsageError("budget: levels must satisfy " + std::to_string(lowest) + " <= --min-level <= --max-level <= 4096, got " +
                       std::to_string(c.min_level) + ".." + std::to_string(c.max_level));
  }
  if (!c.shape && (c.steps < 2 || c.steps > 256)) throw UsageError("budget: --steps must be in [2, 256]");
  if (c.reference_area_samples < 1 || c.reference_area_samples > 64)
    throw UsageError("budget: --reference-samples must be in [1, 64]");
  if (c.max_ssaa < 1 || c.max_ssaa > 8) throw UsageError("budget: --max-ssaa must be in [1, 8]");
  if (c.frames < 1 || c.frames > 1000) throw UsageError("budget: --frames must be in [1, 1000]");
  if (!c.shape && c.scene.mesh.triangles.empty()) throw UsageError("budget: the model has no triangles");
}

}  // namespace

const char* budget_metric_name(BudgetTarget::Metric m) {
  switch (m) {
    case BudgetTarget::Metric::rmse: return "rmse";
    case BudgetTarget::Metric::max: return "max";
    case BudgetTarget::Metric::over: return "over";
  }
  return "?";
}
const char* budget_region_name(BudgetTarget::Region r) { return r == BudgetTarget::Region::union_ ? "union" : "common"; }

BudgetError budget_error(const Image& image, const Coverage& coverage, const Image& ref, const Coverage& ref_coverage,
                         BudgetTarget::Region region, double threshold) {
  DiffResult d;
  if (region == BudgetTarget::Region::union_) {
    // Uncovered pixels hold the background colour in both images, so a
    // silhouette that is off counts as the difference it makes.
    Coverage either(coverage.size());
    for (std::size_t i = 0; i < either.size(); ++i) either[i] = coverage[i] | ref_coverage[i];
    d = diff_images(image, ref, either, either, threshold);
  } else {
    d = diff_images(image, ref, coverage, ref_coverage, threshold);
  }
  BudgetError e;
  e.rmse = d.rmse, e.max_abs = d.max_abs, e.over_percent = 100.0 * d.over_threshold_fraction, e.pixels = d.compared_pixels;
  return e;
}

BudgetResult run_budget(const BudgetConfig& c, const BudgetProgressFn& progress) {
  check_config(c);
  const Geometry geo(c);  // OBJ: builds the ladder (UsageError when the model cannot get smaller)
  Search search(c, geo);
  search.progress_ = progress;
  search.render_reference();

  BudgetResult r;
  const bool area = has_area_lights(c.scene);
  std::vector<int> samples{0};
  if (area) {
    samples.clear();
    for (int n = c.reference_area_samples; n >= 1; --n) samples.push_back(n);
    for (int n = 1; n <= c.reference_area_samples; ++n) r.area_samples_searched.push_back(n);
  }
  if (c.max_ssaa > 1)
    for (int k = 1; k <= c.max_ssaa; ++k) r.ssaa_searched.push_back(k);
  r.reference_area_samples = area ? c.reference_area_samples : 0;
  r.ladder_triangles = c.shape ? std::vector<std::size_t>{} : geo.ladder_triangles();
  if (c.shape) r.levels_lo = c.min_level, r.levels_hi = c.max_level;
  const std::string sampling = std::string(area ? ", every area light at " + std::to_string(c.reference_area_samples) + "x" +
                                                      std::to_string(c.reference_area_samples) + " samples"
                                                : "") +
                               (c.max_ssaa > 1 ? ", " + std::to_string(c.max_ssaa) + "x" + std::to_string(c.max_ssaa) + " super-sampled" : "");
  r.reference = c.shape ? "the ray-cast analytic " + shape_to_string(*c.shape) + " (exact)" + sampling
                        : "the original mesh (" + std::to_string(c.scene.mesh.triangle_count()) + " triangles) in Phong mode" + sampling;

  for (Shading mode : c.modes) {
    BudgetModeResult m;
    m.mode = mode;
    std::vector<std::pair<BudgetPoint, int>> candidates;  // point, geometry index
    for (int k = 1; k <= c.max_ssaa; ++k) {
      // Fewer samples never need less geometry, so each sample count starts
      // its search at the previous one's answer.
      int lower = 0;
      for (int n : samples) {
        const int g = search.least(mode, n, k, lower);
        if (g < 0) break;
        candidates.emplace_back(*search.find(mode, g, n, k), g);
        lower = g;
      }
    }
    for (auto& [p, g] : candidates) search.time(p, g);
    const std::pair<BudgetPoint, int>* best = nullptr;
    for (const auto& cand : candidates)
      if (!best || cand.first.ms_median < best->first.ms_median) best = &cand;
    if (best) {
      const auto [p, g] = *best;
      m.chosen = p;
      if (g > 0) m.next_smaller = search.eval(mode, g - 1, p.area_samples, p.ssaa);
      if (p.area_samples > 1) m.fewer_samples = search.eval(mode, g, p.area_samples - 1, p.ssaa);
      if (p.ssaa > 1) m.lower_ssaa = search.eval(mode, g, p.area_samples, p.ssaa - 1);
    }
    for (const auto& cand : candidates) m.candidates.push_back(cand.first);
    m.points = search.points_of(mode);
    m.renders = search.renders(mode);
    m.best_error = std::numeric_limits<double>::infinity();
    for (const BudgetPoint& p : m.points) m.best_error = std::min(m.best_error, p.error);
    r.modes.push_back(std::move(m));
  }

  for (std::size_t i = 0; i < r.modes.size(); ++i)
    if (r.modes[i].chosen && (r.recommended < 0 || r.modes[i].chosen->ms_median < r.modes[std::size_t(r.recommended)].chosen->ms_median))
      r.recommended = int(i);
  for (BudgetModeResult& m : r.modes) {
    if (!m.chosen) {
      m.verdict = "never reaches the target in the range searched (best " + metric_title(c.target) + " " + fmt("%.4g", m.best_error) + ")";
      continue;
    }
    if (r.recommended < 0 || &m == &r.modes[std::size_t(r.recommended)]) continue;
    const BudgetPoint& w = *r.modes[std::size_t(r.recommended)].chosen;
    const BudgetPoint& p = *m.chosen;
    const double tri = double(p.triangles) / double(std::max<std::size_t>(w.triangles, 1));
    const double ms = p.ms_median / w.ms_median;
    if (p.triangles > w.triangles) m.verdict = "needs " + fmt("%.3g", tri) + "x the triangles (" + count_text(double(p.triangles)) + ") and " +
                                               fmt("%.3g", ms) + "x the time";
    else m.verdict = "needs " + (p.triangles == w.triangles ? std::string("as many") : fmt("%.3g", tri) + "x the") +
                     " triangles but " + fmt("%.3g", ms) + "x the time (shading costs more per pixel)";
    if (p.area_samples > w.area_samples && w.area_samples > 0)
      m.verdict += ", " + std::to_string(p.area_samples) + "x" + std::to_string(p.area_samples) + " area-light samples";
    if (p.ssaa > w.ssaa) m.verdict += ", " + std::to_string(p.ssaa) + "x" + std::to_string(p.ssaa) + " super-sampling";
  }
  if (r.recommended >= 0) {
    const BudgetPoint& w = *r.modes[std::size_t(r.recommended)].chosen;
    const double u = metric_of(c.target, w.on_union), cm = metric_of(c.target, w.on_common);
    if (c.target.region == BudgetTarget::Region::common)
      r.limited_by = "the shading: the common region leaves the silhouette out (over the union region this configuration has " +
                     metric_title(c.target) + " " + fmt("%.4g", u) + ")";
    else r.limited_by = u > 2 * cm ? "the silhouette: the union-region error (" + fmt("%.4g", u) + ") is more than twice the common-region error (" +
                                    fmt("%.4g", cm) + "); no shading mode fixes a polygonal outline, only more triangles do"
                              : "the shading: the union-region error (" + fmt("%.4g", u) + ") is close to the common-region error (" +
                                    fmt("%.4g", cm) + "), so the outline is not what costs triangles";
    r.recommended_mesh = geo.mesh(geometry_index(c, w, geo.size()));
  }
  return r;
}

}  // namespace shadelab
