// Text shared by the budget search (verdicts) and its reports: number
// formats, the target's metric in words, the modes' chart colours.
#pragma once
#include <cstdio>
#include <limits>
#include <string>

#include "shadelab/lab/budget.h"

namespace shadelab::budget_text {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

inline double metric_of(const BudgetTarget& t, const BudgetError& e) {
  switch (t.metric) {
    case BudgetTarget::Metric::rmse: return e.rmse;
    case BudgetTarget::Metric::max: return e.max_abs;
    case BudgetTarget::Metric::over: return e.over_percent;
  }
  return kNaN;
}

inline std::string metric_title(const BudgetTarget& t) {
  switch (t.metric) {
    case BudgetTarget::Metric::rmse: return "RMSE";
    case BudgetTarget::Metric::max: return "max error";
    case BudgetTarget::Metric::over: return "% pixels over " + fmt("%.4g", t.threshold);
  }
  return "";
}

inline std::string target_text(const BudgetTarget& t) {
  const std::string region = std::string(" over the ") + budget_region_name(t.region) + " region";
  if (t.metric == BudgetTarget::Metric::over)
    return "at most " + fmt("%.4g", t.value) + "% of pixels differ by more than " + fmt("%.4g", t.threshold) + region;
  return metric_title(t) + " <= " + fmt("%.4g", t.value) + region;
}

inline std::string count_text(double n) {
  char buf[32];
  if (n < 1000) std::snprintf(buf, sizeof buf, "%.0f", n);
  else if (n < 1e6) std::snprintf(buf, sizeof buf, "%.3gk", n / 1e3);
  else std::snprintf(buf, sizeof buf, "%.3gM", n / 1e6);
  return buf;
}

// The same colours and markers as the bench charts, so a mode looks the same everywhere.
inline const char* mode_color(Shading m) {
  switch (m) {
    case Shading::flat: return "#2ca02c";
    case Shading::gouraud: return "#1f77b4";
    case Shading::phong: return "#d62728";
    default: return "#7f7f7f";
  }
}
inline const char* mode_marker(Shading m) {
  switch (m) {
    case Shading::flat: return "square";
    case Shading::gouraud: return "triangle";
    default: return "circle";
  }
}

}  // namespace shadelab::budget_text
