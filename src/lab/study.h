// What a stability study is made of (the public side is
// include/shadelab/lab/studies.h). A study is one file in src/lab/studies/
// that ends with SHADELAB_REGISTER_STUDY(order, name, summary, run); CMake
// compiles each with SHADELAB_STUDY_FILE=<its stem> and calls every
// registration from a generated list, so adding a study edits nothing else.
//
// Every render goes through the public Renderer (StudyContext::render), so
// the numbers are the renderer's own; the exact reference comes from
// render_analytic, and per-pixel exact quantities from the analytic
// module's rays (analytic/ray_shapes.h).
#pragma once
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "shadelab/analytic.h"
#include "shadelab/diff.h"
#include "shadelab/lab/studies.h"
#include "shadelab/render.h"

namespace shadelab::lab {

inline constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Renders through the public API (one Renderer, reused, so repeated frames
// allocate little) and counts the pixels that break the frame's contract:
// non-finite color or depth (never allowed), and finite values outside
// [0,1]; each study reports both over everything it rendered.
struct StudyContext {
  int threads = 0;
  std::size_t nonfinite_pixels = 0, out_of_range_pixels = 0;
  Renderer renderer;

  RenderSettings settings(int w, int h, Shading mode) const;
  Frame render(const Scene& scene, const RenderSettings& rs);
  Frame truth(const AnalyticShape& shape, const Scene& scene, const RenderSettings& rs);
  void count(const Frame& f);
};

using StudyRun = void (*)(StudyContext&, StudyResult&);

struct StudyEntry {
  int order;            // position in study_list(): the teaching order of docs/stability.md
  const char* name;     // as `shadelab study NAME`
  const char* summary;  // one line
  StudyRun run;
};

// Adds a study; throws std::logic_error for a name already registered.
void register_study(const StudyEntry& entry);
// Every registered study, by order.
const std::vector<StudyEntry>& registered_studies();

// ---- numbers and tables ----------------------------------------------------

std::string num(double v);  // "%.6g"
template <class... Args>
std::string fmt(const char* format, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}
inline void put(StudyResult& r, const std::string& key, double value) { r.metrics.emplace_back(key, value); }
inline void row(StudyResult& r, std::vector<std::string> cells) { r.rows.push_back(std::move(cells)); }
inline float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// ---- scenes ----------------------------------------------------------------

Image to_image(const Frame& f);
// The difference of two frames' colors over both coverages.
DiffResult compare(const Frame& a, const Frame& b);
// k_a, k_d, k_s and the shininess m of the lecture's equation.
Material make_material(glm::vec3 ka, glm::vec3 kd, glm::vec3 ks, float m);
// The lecture's reference material (as reference_scene()).
Material reference_material();
// One mesh with one material, the camera at `eye` looking at `target`, I_a = 1.
Scene make_scene(Mesh mesh, const Material& mat, glm::vec3 eye, glm::vec3 target, std::vector<Light> lights);
// "flat, 16x8": a mode and a UV sphere's segments x rings, for labels and legends.
std::string mode_at(Shading mode, int segments, int rings);
// The heatmap of a - b over both coverages, on a fixed scale.
Image heat(const Frame& a, const Frame& b, double scale);

// ---- figures ---------------------------------------------------------------

// A line chart on linear axes: series drawn as lines only, broken at
// non-finite points, colored in order; `marks` are dashed vertical guides
// (e.g. projected edges). Drawn by report/svg_chart.
struct Line {
  std::string label;
  std::vector<double> x, y;
};
struct LineChart {
  std::string title, xlabel, ylabel;
  std::vector<Line> series;
  std::vector<double> marks;
};

StudyFigure svg_figure(const std::string& file, const LineChart& chart);
StudyFigure png_figure(const std::string& file, Image image);

}  // namespace shadelab::lab

#define SHADELAB_STUDY_CAT2(a, b) a##b
#define SHADELAB_STUDY_CAT(a, b) SHADELAB_STUDY_CAT2(a, b)
// Registers the study this file defines (see the top of this header).
#define SHADELAB_REGISTER_STUDY(order, name, summary, run)                       \
  extern "C" void SHADELAB_STUDY_CAT(shadelab_study_, SHADELAB_STUDY_FILE)() { \
    ::shadelab::lab::register_study({order, name, summary, run});               \
  }
