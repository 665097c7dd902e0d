// The budget's reports: the human summary, the JSON with every measured
// point, and the charts (error against triangles and against time).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lab/budget_text.h"
#include "shadelab/lab/budget.h"

namespace shadelab {

using namespace budget_text;

namespace {

std::string point_text(const BudgetConfig& c, const BudgetPoint& p) {
  std::string s = c.shape ? "level " + std::to_string(p.level) + " (" + count_text(double(p.triangles)) + " triangles)"
                          : count_text(double(p.triangles)) + " triangles (LOD " + std::to_string(p.lod) + ")";
  if (p.area_samples > 0) s += ", " + std::to_string(p.area_samples) + "x" + std::to_string(p.area_samples) + " area samples";
  if (p.ssaa > 1) s += ", " + std::to_string(p.ssaa) + "x" + std::to_string(p.ssaa) + " SSAA";
  return s;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json error_json(const BudgetError& e) {
  return {{"rmse", num(e.rmse)}, {"max", num(e.max_abs)}, {"over_percent", num(e.over_percent)}, {"pixels", e.pixels}};
}

nlohmann::json point_json(const BudgetConfig& c, const BudgetPoint& p) {
  nlohmann::json j = {{"mode", shading_name(p.mode)},
                      {"triangles", p.triangles},
                      {"level", c.shape ? nlohmann::json(p.level) : nlohmann::json(nullptr)},
                      {"lod", c.shape ? nlohmann::json(nullptr) : nlohmann::json(p.lod)},
                      {"area_samples", p.area_samples > 0 ? nlohmann::json(p.area_samples) : nlohmann::json(nullptr)},
                      {"ssaa", p.ssaa},
                      {"error", num(p.error)},
                      {"meets", p.meets},
                      {"union", error_json(p.on_union)},
                      {"common", error_json(p.on_common)},
                      {"ms_median", num(p.ms_median)},
                      {"frames", p.frames}};
  return j;
}

nlohmann::json short_json(const BudgetConfig& c, const std::optional<BudgetPoint>& p) {
  if (!p) return nullptr;
  return {{"triangles", p->triangles},
          {"level", c.shape ? nlohmann::json(p->level) : nlohmann::json(nullptr)},
          {"lod", c.shape ? nlohmann::json(nullptr) : nlohmann::json(p->lod)},
          {"area_samples", p->area_samples > 0 ? nlohmann::json(p->area_samples) : nlohmann::json(nullptr)},
          {"ssaa", p->ssaa},
          {"error", num(p->error)},
          {"meets", p->meets}};
}

}  // namespace

std::string budget_summary(const BudgetConfig& c, const BudgetResult& r) {
  std::ostringstream o;
  o << "budget: " << (c.shape ? shape_to_string(*c.shape) : "model") << " at " << c.settings.width << "x" << c.settings.height << ", "
    << c.settings.lighting << "; target " << target_text(c.target) << "\n";
  o << "reference: " << r.reference << "\n";
  o << "searched: ";
  if (c.shape) o << "every level " << r.levels_lo << ".." << r.levels_hi;
  else {
    o << "LOD ladder of " << r.ladder_triangles.size() << " levels (";
    for (std::size_t i = 0; i < r.ladder_triangles.size(); ++i) o << (i ? ", " : "") << r.ladder_triangles[i];
    o << " triangles)";
  }
  if (!r.area_samples_searched.empty()) o << "; area-light samples 1x1.." << r.reference_area_samples << "x" << r.reference_area_samples;
  if (!r.ssaa_searched.empty()) o << "; super-sampling 1.." << r.ssaa_searched.back();
  o << "\n\n";
  for (const BudgetModeResult& m : r.modes) {
    o << shading_title(m.mode) << " (" << m.renders << " renders): ";
    if (!m.chosen) {
      o << m.verdict << "\n";
      continue;
    }
    const BudgetPoint& p = *m.chosen;
    o << point_text(c, p) << ", " << metric_title(c.target) << " " << fmt("%.4g", p.error) << " (union RMSE " << fmt("%.4g", p.on_union.rmse)
      << ", common RMSE " << fmt("%.4g", p.on_common.rmse) << "), " << fmt("%.3g", p.ms_median) << " ms median of " << p.frames << "\n";
    if (m.next_smaller)
      o << "    next smaller: " << point_text(c, *m.next_smaller) << ", " << metric_title(c.target) << " " << fmt("%.4g", m.next_smaller->error)
        << (m.next_smaller->meets ? " (meets it too: not minimal)" : " (fails)") << "\n";
    else o << "    next smaller: none (the smallest geometry searched already meets the target)\n";
    if (m.fewer_samples)
      o << "    fewer samples: " << point_text(c, *m.fewer_samples) << ", " << fmt("%.4g", m.fewer_samples->error)
        << (m.fewer_samples->meets ? " (meets it, but needs more time or geometry elsewhere)" : " (fails)") << "\n";
    if (m.lower_ssaa)
      o << "    lower SSAA: " << point_text(c, *m.lower_ssaa) << ", " << fmt("%.4g", m.lower_ssaa->error)
        << (m.lower_ssaa->meets ? " (meets it)" : " (fails)") << "\n";
  }
  o << "\n";
  if (r.recommended < 0) {
    double best = std::numeric_limits<double>::infinity();
    for (const BudgetModeResult& m : r.modes) best = std::min(best, m.best_error);
    o << "no configuration meets the target; best " << metric_title(c.target) << " " << fmt("%.4g", best) << "\n";
    return o.str();
  }
  const BudgetModeResult& w = r.modes[std::size_t(r.recommended)];
  o << "recommended: " << shading_title(w.mode) << ", " << point_text(c, *w.chosen) << ", " << fmt("%.3g", w.chosen->ms_median)
    << " ms (timed under whatever load the machine has)\n";
  for (const BudgetModeResult& m : r.modes)
    if (&m != &w) o << "  " << shading_title(m.mode) << " loses: " << m.verdict << "\n";
  o << "limited by " << r.limited_by << "\n";
  return o.str();
}

std::string budget_json(const BudgetConfig& c, const BudgetResult& r, const MachineInfo& mi, const std::string& command) {
  using nlohmann::json;
  json j;
  j["tool"] = "shadelab budget";
  j["command"] = command;
  j["machine"] = {{"cpu", mi.cpu}, {"cores", mi.cores}, {"threads", mi.threads}, {"build_type", mi.build_type},
                  {"compiler", mi.compiler}, {"isa", mi.isa}, {"os", mi.os}, {"loadavg_at_start", mi.loadavg}};
  j["scene"] = {{"subject", c.shape ? shape_to_string(*c.shape) : std::string("model")},
                {"analytic", bool(c.shape)},
                {"width", c.settings.width},
                {"height", c.settings.height},
                {"lighting", c.settings.lighting},
                {"lights", c.scene.lights.size()},
                {"original_triangles", c.shape ? json(nullptr) : json(c.scene.mesh.triangle_count())}};
  j["reference"] = r.reference;
  j["target"] = {{"metric", budget_metric_name(c.target.metric)},
                 {"value", c.target.value},
                 {"threshold", c.target.metric == BudgetTarget::Metric::over ? json(c.target.threshold) : json(nullptr)},
                 {"region", budget_region_name(c.target.region)}};
  j["searched"] = {{"levels", c.shape ? json({r.levels_lo, r.levels_hi}) : json(nullptr)},
                   {"lod_ladder_triangles", c.shape ? json(nullptr) : json(r.ladder_triangles)},
                   {"lod_normals", c.shape ? json(nullptr) : json(c.lod.normals == LodNormals::carried ? "carried" : c.lod.normals == LodNormals::creased ? "creased" : "recomputed")},
                   {"area_samples", r.area_samples_searched.empty() ? json(nullptr) : json(r.area_samples_searched)},
                   {"reference_area_samples", r.reference_area_samples > 0 ? json(r.reference_area_samples) : json(nullptr)},
                   {"ssaa", r.ssaa_searched.empty() ? json(nullptr) : json(r.ssaa_searched)},
                   {"timing", "wall-clock ms of one frame (render + downsample), median of `frames` after one untimed frame; "
                              "points measured only for the search have frames = 1"}};
  if (r.recommended >= 0) {
    const BudgetPoint& w = *r.modes[std::size_t(r.recommended)].chosen;
    j["recommended"] = {{"mode", shading_name(w.mode)},
                        {"triangles", w.triangles},
                        {"level", c.shape ? json(w.level) : json(nullptr)},
                        {"lod", c.shape ? json(nullptr) : json(w.lod)},
                        {"area_samples", w.area_samples > 0 ? json(w.area_samples) : json(nullptr)},
                        {"ssaa", w.ssaa},
                        {"error", w.error},
                        {"ms_median", w.ms_median}};
    j["limited_by"] = r.limited_by;
  } else {
    j["recommended"] = nullptr;
  }
  json per = json::array();
  for (const BudgetModeResult& m : r.modes) {
    json e = {{"mode", shading_name(m.mode)},
              {"renders", m.renders},
              {"best_error", num(m.best_error)},
              {"verdict", m.verdict},
              {"next_smaller", short_json(c, m.next_smaller)}};
    if (m.chosen) {
      e["chosen"] = {{"triangles", m.chosen->triangles},
                     {"level", c.shape ? json(m.chosen->level) : json(nullptr)},
                     {"lod", c.shape ? json(nullptr) : json(m.chosen->lod)},
                     {"error", m.chosen->error},
                     {"ms_median", m.chosen->ms_median},
                     {"area_samples", m.chosen->area_samples > 0 ? json(m.chosen->area_samples) : json(nullptr)},
                     {"ssaa", m.chosen->ssaa},
                     {"union", error_json(m.chosen->on_union)},
                     {"common", error_json(m.chosen->on_common)}};
    } else {
      e["chosen"] = nullptr;
    }
    // Each searched dimension under its own key: what was chosen and its neighbour below.
    if (c.shape) e["level"] = {{"chosen", m.chosen ? json(m.chosen->level) : json(nullptr)}, {"next_smaller", short_json(c, m.next_smaller)}};
    else e["triangles"] = {{"chosen", m.chosen ? json(m.chosen->triangles) : json(nullptr)}, {"next_smaller", short_json(c, m.next_smaller)}};
    if (!r.area_samples_searched.empty())
      e["area_samples"] = {{"chosen", m.chosen ? json(m.chosen->area_samples) : json(nullptr)}, {"next_smaller", short_json(c, m.fewer_samples)}};
    if (!r.ssaa_searched.empty())
      e["ssaa"] = {{"chosen", m.chosen ? json(m.chosen->ssaa) : json(nullptr)}, {"next_smaller", short_json(c, m.lower_ssaa)}};
    json cands = json::array(), pts = json::array();
    for (const BudgetPoint& p : m.candidates) cands.push_back(point_json(c, p));
    for (const BudgetPoint& p : m.points) pts.push_back(point_json(c, p));
    e["candidates"] = cands;
    e["points"] = pts;
    per.push_back(e);
  }
  j["per_mode"] = per;
  return j.dump(1) + "\n";
}

Chart budget_chart(const BudgetConfig& c, const BudgetResult& r, bool x_is_time, const MachineInfo& machine) {
  Chart ch;
  const std::string subject = c.shape ? shape_to_string(*c.shape) : "model (" + std::to_string(c.scene.mesh.triangle_count()) + " triangles)";
  ch.title = std::string(x_is_time ? "Error against frame time: " : "Error against triangle count: ") + subject + ", " +
             std::to_string(c.settings.width) + "x" + std::to_string(c.settings.height);
  ch.subtitle = metric_title(c.target) + " against " + r.reference + ", " + budget_region_name(c.target.region) + " region; " +
                (x_is_time ? "time: median frame, " + machine.cpu + " (under load)" : std::string("each mode at its chosen sampling"));
  ch.x_label = x_is_time ? "frame time, ms (log scale)" : "triangles (log scale)";
  ch.y_label = metric_title(c.target) + " (log scale)";
  for (const BudgetModeResult& m : r.modes) {
    ChartSeries s;
    s.name = shading_title(m.mode), s.color = mode_color(m.mode), s.marker = mode_marker(m.mode);
    // The points at the chosen sampling (or the finest searched, when none meets the target).
    const int n = m.chosen ? m.chosen->area_samples : r.reference_area_samples;
    const int k = m.chosen ? m.chosen->ssaa : 1;
    std::vector<BudgetPoint> pts;
    for (const BudgetPoint& p : m.points)
      if (p.area_samples == n && p.ssaa == k) pts.push_back(p);
    std::sort(pts.begin(), pts.end(), [&](const BudgetPoint& a, const BudgetPoint& b) {
      return x_is_time ? a.ms_median < b.ms_median : a.triangles < b.triangles;
    });
    for (const BudgetPoint& p : pts) s.points.push_back(ChartPoint{x_is_time ? p.ms_median : double(p.triangles), p.error, ""});
    s.line = !x_is_time;
    ch.series.push_back(s);
    if (m.chosen) {
      const bool rec = r.recommended >= 0 && &m == &r.modes[std::size_t(r.recommended)];
      ch.callouts.push_back(ChartCallout{x_is_time ? m.chosen->ms_median : double(m.chosen->triangles), std::max(m.chosen->error, 1e-12),
                                         std::string(rec ? "recommended: " : "") + shading_title(m.mode) + " " +
                                             (x_is_time ? fmt("%.3g ms", m.chosen->ms_median) : count_text(double(m.chosen->triangles))),
                                         mode_color(m.mode)});
    }
  }
  ch.guides.push_back(ChartGuide{true, c.target.value, "target " + fmt("%.4g", c.target.value)});
  ch.notes.push_back("Marked: per mode, the least configuration that meets the target (verified: the next smaller fails). "
                     "A point with error 0 (the reference itself) cannot be drawn on the log axis.");
  return ch;
}

}  // namespace shadelab
