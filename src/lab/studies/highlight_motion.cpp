// highlight-motion: a light moving across a coarse and a fine sphere; the
// specular highlight's peak and centroid per frame and mode, against the
// ray-cast truth (docs/stability/highlight-motion.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "lab/study.h"
#include "report/image_grid.h"
#include "shadelab/generators.h"

namespace shadelab::lab {
namespace {

using glm::dvec3;
using glm::vec3;
using report::labelled_grid;

constexpr int kMotionSize = 128;
constexpr int kMotionFrames = 41;

// Light azimuth of frame k: -40 .. +40 degrees in 2-degree steps, in the
// equatorial plane like the eye. The highlight sits about halfway between
// light and eye, so it slides 40 degrees along the equator: almost two
// segments of the coarse (16-segment) sphere, whose equator is a ring of
// vertices, so it passes over vertices and between them.
double motion_azimuth(int k) { return -40.0 + 2.0 * k; }

PointLight motion_light(double azimuth_deg) {
  const double a = glm::radians(azimuth_deg);
  const vec3 p(static_cast<float>(6 * std::sin(a)), 0.0f, static_cast<float>(6 * std::cos(a)));
  return PointLight{p, vec3(1.0f), vec3(1, 0, 0)};
}

struct Highlight {
  double peak = 0, cx = kNaN, cy = kNaN;
};

// Peak luminance and luminance-weighted centroid (pixel centers) of a
// specular-only frame; the centroid is NaN when nothing is lit.
Highlight measure_highlight(const Frame& f) {
  Highlight h;
  double sum = 0, sx = 0, sy = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const double v = luminance(f.color[f.index(x, y)]);
      h.peak = std::max(h.peak, v);
      sum += v, sx += v * (x + 0.5), sy += v * (y + 0.5);
    }
  if (sum > 0) h.cx = sx / sum, h.cy = sy / sum;
  return h;
}

// A specular-only frame with the silhouette faintly filled, so the figure
// shows where the sphere is.
Image highlight_panel(const Frame& f) {
  Image im = to_image(f);
  for (std::size_t i = 0; i < im.rgb.size(); ++i)
    if (f.coverage[i]) im.rgb[i] = glm::min(im.rgb[i] + vec3(0.12f), vec3(1.0f));
  return im;
}

// Jitter of one (tessellation, mode) track against the truth track.
void motion_metrics(StudyResult& r, const std::string& key, const std::vector<Highlight>& got,
                    const std::vector<Highlight>& truth) {
  double lo = 1e30, hi = -1e30, peak_err = 0, sq = 0, step_err = 0;
  int n = 0, dark = 0;
  for (std::size_t k = 0; k < got.size(); ++k) {
    lo = std::min(lo, got[k].peak), hi = std::max(hi, got[k].peak);
    peak_err = std::max(peak_err, std::abs(got[k].peak - truth[k].peak));
    if (!std::isfinite(got[k].cx)) {
      ++dark;
      continue;
    }
    sq += std::pow(got[k].cx - truth[k].cx, 2) + std::pow(got[k].cy - truth[k].cy, 2), ++n;
    if (k > 0 && std::isfinite(got[k - 1].cx)) {  // popping: a frame-to-frame jump the truth does not make
      const double dx = (got[k].cx - got[k - 1].cx) - (truth[k].cx - truth[k - 1].cx);
      const double dy = (got[k].cy - got[k - 1].cy) - (truth[k].cy - truth[k - 1].cy);
      step_err = std::max(step_err, std::hypot(dx, dy));
    }
  }
  put(r, key + ".peak_range", hi - lo);
  put(r, key + ".peak_error_max", peak_err);
  put(r, key + ".centroid_rms_px", n ? std::sqrt(sq / n) : kNaN);
  put(r, key + ".centroid_step_error_max_px", step_err);
  put(r, key + ".dark_frames", dark);
}

void study_highlight_motion(StudyContext& ctx, StudyResult& r) {
  const Material mat = make_material(vec3(0), vec3(0), vec3(1), 60.0f);
  RenderSettings rs = ctx.settings(kMotionSize, kMotionSize, Shading::phong);
  rs.terms = Terms{false, false, true};  // specular only: the highlight alone
  const char* tess[] = {"coarse", "fine"};
  const int segments[] = {16, 128};
  Scene scenes[] = {make_scene(make_uv_sphere(vec3(0), 1.0f, 16, 8), mat, vec3(0, 0, 3), vec3(0), {}),
                    make_scene(make_uv_sphere(vec3(0), 1.0f, 128, 64), mat, vec3(0, 0, 3), vec3(0), {})};

  std::vector<Highlight> truth(kMotionFrames);
  std::vector<std::vector<Highlight>> tracks(6, std::vector<Highlight>(kMotionFrames));
  std::vector<std::vector<Image>> strip(7);
  std::vector<std::string> row_labels{"exact"}, column_labels;
  for (int ti = 0; ti < 2; ++ti)
    for (Shading m : kModes) row_labels.push_back(mode_at(m, segments[ti], segments[ti] / 2));
  r.columns = {"frame", "light_azimuth_deg", "tessellation", "mode", "peak", "centroid_x", "centroid_y"};
  for (int k = 0; k < kMotionFrames; ++k) {
    const double az = motion_azimuth(k);
    const bool in_strip = k % 5 == 0;
    for (Scene& s : scenes) s.lights = {motion_light(az)};
    const Frame t = ctx.truth(AnalyticShape{}, scenes[0], rs);
    truth[static_cast<std::size_t>(k)] = measure_highlight(t);
    if (in_strip) strip[0].push_back(highlight_panel(t)), column_labels.push_back(fmt("light %+.0f deg", az));
    row(r, {num(k), num(az), "analytic", "exact", num(truth[k].peak), num(truth[k].cx), num(truth[k].cy)});
    for (int ti = 0; ti < 2; ++ti) {
      for (int mi = 0; mi < 3; ++mi) {
        rs.shading = kModes[mi];
        const Frame f = ctx.render(scenes[ti], rs);
        Highlight& h = tracks[static_cast<std::size_t>(ti * 3 + mi)][static_cast<std::size_t>(k)];
        h = measure_highlight(f);
        if (in_strip) strip[static_cast<std::size_t>(1 + ti * 3 + mi)].push_back(highlight_panel(f));
        row(r, {num(k), num(az), tess[ti], shading_name(kModes[mi]), num(h.peak), num(h.cx), num(h.cy)});
      }
    }
  }

  double tlo = 1e30, thi = -1e30;
  for (const Highlight& h : truth) tlo = std::min(tlo, h.peak), thi = std::max(thi, h.peak);
  put(r, "truth.peak_range", thi - tlo);
  put(r, "truth.peak_min", tlo);
  LineChart peak{"Peak specular intensity per frame", "light azimuth (degrees)", "peak intensity", {}, {}};
  LineChart path{"Highlight centroid, x error against the truth", "light azimuth (degrees)", "centroid x error (pixels)", {}, {}};
  Line tp{"exact (ray-cast)", {}, {}};
  for (int k = 0; k < kMotionFrames; ++k) tp.x.push_back(motion_azimuth(k)), tp.y.push_back(truth[k].peak);
  peak.series.push_back(tp);
  path.series.push_back({tp.label, tp.x, std::vector<double>(tp.x.size(), 0.0)});  // same colors in both charts
  for (int ti = 0; ti < 2; ++ti)
    for (int mi = 0; mi < 3; ++mi) {
      const auto& track = tracks[static_cast<std::size_t>(ti * 3 + mi)];
      const std::string key = std::string(tess[ti]) + "." + shading_name(kModes[mi]);
      motion_metrics(r, key, track, truth);
      const std::string label = mode_at(kModes[mi], segments[ti], segments[ti] / 2);
      Line sp{label, tp.x, {}}, sc{label, tp.x, {}};
      for (int k = 0; k < kMotionFrames; ++k) sp.y.push_back(track[k].peak), sc.y.push_back(track[k].cx - truth[k].cx);
      peak.series.push_back(sp);
      path.series.push_back(sc);
    }
  r.figures.push_back(png_figure(
      "highlight-motion.png",
      labelled_grid(strip, row_labels, column_labels, "Specular highlight as the light moves; rows: mode, sphere segments x rings")));
  r.figures.push_back(svg_figure("highlight-motion-peak.svg", peak));
  r.figures.push_back(svg_figure("highlight-motion-centroid.svg", path));
}

}  // namespace

SHADELAB_REGISTER_STUDY(1, "highlight-motion",
                        "a light moving across a coarse and a fine sphere: highlight peak and centroid jitter per mode",
                        study_highlight_motion)

}  // namespace shadelab::lab
