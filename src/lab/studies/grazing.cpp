// grazing: n.l near 0, back faces, a light on the surface, shininess 0 to
// 1e4 (docs/stability/grazing.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "analytic/ray_shapes.h"
#include "lab/study.h"
#include "report/image_grid.h"
#include "shadelab/generators.h"

namespace shadelab::lab {
namespace {

using glm::dvec3;
using glm::vec3;
using report::labelled_grid;
using report::caption_above;

constexpr int kProbe = 33;      // small frames read at their center pixel
constexpr int kGrazeSize = 96;  // sphere frames

Scene plane_scene(vec3 eye, const Material& mat, const Light& light) {
  return make_scene(make_plane(vec3(0), 2.0f, 2), mat, eye, vec3(0), {light});
}

float center_value(StudyContext& ctx, const Scene& s, const RenderSettings& rs) {
  const Frame f = ctx.render(s, rs);
  return luminance(f.color[f.index(f.width / 2, f.height / 2)]);
}

double max_channel(const Frame& f, std::size_t i) { return std::max({f.color[i].r, f.color[i].g, f.color[i].b}); }

double max_covered(const Frame& f) {
  double m = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i)
    if (f.coverage[i]) m = std::max(m, max_channel(f, i));
  return m;
}

Material specular_only(float m) { return make_material(vec3(0), vec3(0), vec3(1), m); }

// A directional light at elevation theta above the plane, on the far side
// from the eye: diffuse and specular at the center as n.l crosses 0.
LineChart grazing_terminator(StudyContext& ctx, StudyResult& r) {
  const vec3 eye(0, 2, 2);
  const RenderSettings rs = ctx.settings(kProbe, kProbe, Shading::phong);
  const float ms[] = {1.0f, 10.0f, 40.0f};
  LineChart c{"Center pixel as the light crosses the horizon (n.l = sin theta)", "light elevation theta (degrees)",
          "intensity", {{"diffuse", {}, {}}, {"specular m=1", {}, {}}, {"specular m=10", {}, {}}, {"specular m=40", {}, {}}}, {0.0}};
  double below = 0, diffuse_at_0 = kNaN;
  for (int k = -8; k <= 8; ++k) {
    const double theta = 0.25 * k;
    const float t = glm::radians(static_cast<float>(theta));
    const Light light = DirectionalLight{vec3(0, std::sin(t), -std::cos(t)), vec3(1.0f)};
    const double d = center_value(ctx, plane_scene(eye, make_material(vec3(0), vec3(1), vec3(0), 1.0f), light), rs);
    c.series[0].x.push_back(theta), c.series[0].y.push_back(d);
    row(r, {"terminator", num(theta), "phong", "diffuse", num(d)});
    if (k == 0) diffuse_at_0 = d;
    for (int j = 0; j < 3; ++j) {
      const double sp = center_value(ctx, plane_scene(eye, specular_only(ms[j]), light), rs);
      c.series[static_cast<std::size_t>(j + 1)].x.push_back(theta), c.series[static_cast<std::size_t>(j + 1)].y.push_back(sp);
      row(r, {"terminator", num(theta), "phong", "specular_m" + num(ms[j]), num(sp)});
      if (k <= 0) below = std::max(below, sp);
      if (k == 1) put(r, "terminator.specular_jump_m" + num(ms[j]), sp);  // the value just above; below it is 0
    }
  }
  put(r, "terminator.max_specular_nl_le_0", below);
  put(r, "terminator.diffuse_at_0", diffuse_at_0);
  return c;
}

// Lights below the plane or exactly in it, every mode, shininess 0 .. 1e4:
// no specular may appear anywhere.
void grazing_backlit_plane(StudyContext& ctx, StudyResult& r) {
  const Light lights[] = {DirectionalLight{vec3(0, -1, 0.3f), vec3(1.0f)}, DirectionalLight{vec3(1, 0, 0), vec3(1.0f)},
                          PointLight{vec3(0.3f, -0.5f, 0.2f), vec3(1.0f), vec3(1, 0, 0)}};
  double worst = 0;
  for (const Light& light : lights)
    for (float m : {0.0f, 1.0f, 40.0f, 1e4f})
      for (Shading mode : kModes) {
        const Frame f = ctx.render(plane_scene(vec3(0, 2, 2), specular_only(m), light), ctx.settings(48, 48, mode));
        worst = std::max(worst, max_covered(f));
      }
  put(r, "backlit_plane.max_specular", worst);
  row(r, {"backlit_plane", "all", "all", "max_specular", num(worst)});
}

// A sphere lit from the side, specular only: pixels whose exact n.l < 0 must
// be black in the exact render; the mesh modes show how far the
// interpolation smears the highlight past the true terminator.
std::vector<Image> grazing_terminator_sphere(StudyContext& ctx, StudyResult& r) {
  const Scene s = make_scene(make_uv_sphere(vec3(0), 1.0f, 16, 8), specular_only(2.0f), vec3(0, 0, 3), vec3(0),
                             {PointLight{vec3(5, 0, -1), vec3(1.0f), vec3(1, 0, 0)}});
  const dvec3 light(5, 0, -1);
  std::vector<signed char> beyond(static_cast<std::size_t>(kGrazeSize) * kGrazeSize, 0);  // exact n.l < -1e-3
  const CameraRays rays(s.camera, kGrazeSize, kGrazeSize);
  for (int y = 0; y < kGrazeSize; ++y)
    for (int x = 0; x < kGrazeSize; ++x) {
      const dvec3 d = rays.direction(x, y);
      RayHit hit;
      if (!intersect(AnalyticShape{}, rays.origin, d, double(s.camera.near), double(s.camera.far), hit)) continue;
      const dvec3 p = rays.origin + hit.t * d;  // on the unit sphere: n = p
      beyond[static_cast<std::size_t>(y) * kGrazeSize + x] = glm::dot(p, glm::normalize(light - p)) < -1e-3;
    }
  std::vector<Image> panels;
  RenderSettings rs = ctx.settings(kGrazeSize, kGrazeSize, Shading::phong);
  auto measure = [&](const std::string& name, const Frame& f) {
    double worst = 0;
    int leaks = 0;
    Image im = to_image(f);
    for (std::size_t i = 0; i < beyond.size(); ++i) {
      if (!beyond[i] || !f.coverage[i]) continue;
      const double v = max_channel(f, i);
      worst = std::max(worst, v);
      leaks += v > 1.0 / 255.0;
      im.rgb[i] += vec3(0, 0, 0.25f);  // tint the region beyond the terminator
    }
    put(r, "terminator_sphere." + name + ".max_specular_beyond", worst);
    put(r, "terminator_sphere." + name + ".leak_pixels", leaks);
    row(r, {"terminator_sphere", "m=2", name, "max_specular_beyond", num(worst)});
    panels.push_back(im);
  };
  measure("exact", ctx.truth(AnalyticShape{}, s, rs));
  for (Shading mode : kModes) {
    rs.shading = mode;
    measure(shading_name(mode), ctx.render(s, rs));
  }
  return panels;
}

// Without two-sided lighting a back face is lit by the front's normal: seen
// from below, a plane lit from above shows the front's shading, and lit from
// below (the side we see) it is dark.
void grazing_back_faces(StudyContext& ctx, StudyResult& r) {
  const Material mat = make_material(vec3(0.1f), vec3(0.8f), vec3(0), 1.0f);
  const Light above = DirectionalLight{vec3(0.3f, 1, 0.2f), vec3(1.0f)}, below = DirectionalLight{vec3(0.3f, -1, 0.2f), vec3(1.0f)};
  double worst = 0;
  for (Shading mode : kModes) {
    const RenderSettings rs = ctx.settings(kProbe, kProbe, mode);
    const double front = center_value(ctx, plane_scene(vec3(0, 2, 2), mat, above), rs);
    const double back = center_value(ctx, plane_scene(vec3(0, -2, 2), mat, above), rs);
    const double back_lit_behind = center_value(ctx, plane_scene(vec3(0, -2, 2), mat, below), rs);
    worst = std::max(worst, std::abs(front - back));
    row(r, {"back_face", "eye_above_light_above", shading_name(mode), "luminance", num(front)});
    row(r, {"back_face", "eye_below_light_above", shading_name(mode), "luminance", num(back)});
    row(r, {"back_face", "eye_below_light_below", shading_name(mode), "luminance", num(back_lit_behind)});
    if (mode == Shading::phong) {
      put(r, "back_face.front_lit", front);
      put(r, "back_face.back_seen_light_on_front", back);
      put(r, "back_face.back_seen_light_on_back", back_lit_behind);
    }
  }
  put(r, "back_face.front_minus_back_max", worst);
}

// A point light exactly on the plane (at its center vertex): l lies in the
// plane, n.l = 0 everywhere, so every pixel is exactly ambient (and never
// NaN, even at the vertex where l = 0). Then a light at a sphere vertex and
// one inside the sphere, checked only for invalid pixels.
void grazing_light_on_surface(StudyContext& ctx, StudyResult& r) {
  double worst = 0;
  for (float m : {0.0f, 40.0f})
    for (Shading mode : kModes) {
      const Material mat = make_material(vec3(0.1f), vec3(0.8f), vec3(0.6f), m);
      const Frame f = ctx.render(plane_scene(vec3(0, 2, 2), mat, PointLight{vec3(0), vec3(1.0f), vec3(1, 0, 0)}),
                                 ctx.settings(48, 48, mode));
      for (std::size_t i = 0; i < f.color.size(); ++i)
        if (f.coverage[i]) worst = std::max(worst, double(glm::length(f.color[i] - mat.ka)));
    }
  put(r, "light_on_surface.max_deviation_from_ambient", worst);
  row(r, {"light_on_surface", "plane", "all", "max_deviation_from_ambient", num(worst)});
  const Mesh sphere = make_uv_sphere(vec3(0), 1.0f, 16, 8);
  const std::size_t front = static_cast<std::size_t>(
      std::max_element(sphere.positions.begin(), sphere.positions.end(), [](vec3 a, vec3 b) { return a.z < b.z; }) -
      sphere.positions.begin());
  const std::size_t before = ctx.nonfinite_pixels;
  for (vec3 at : {sphere.positions[front], vec3(0)})
    for (Shading mode : kModes)
      ctx.render(make_scene(sphere, reference_material(), vec3(0, 0, 3), vec3(0), {PointLight{at, vec3(1.0f), vec3(1, 0, 0)}}),
                 ctx.settings(48, 48, mode));
  put(r, "light_at_vertex.nonfinite_pixels", static_cast<double>(ctx.nonfinite_pixels - before));
}

// Shininess from 0 to 1e4 on a sphere, specular only: the mean and peak must
// fall monotonically and continuously, starting from 0^0 = 1 at m = 0.
std::pair<LineChart, std::vector<Image>> grazing_shininess(StudyContext& ctx, StudyResult& r) {
  Scene s = make_scene(make_uv_sphere(vec3(0), 1.0f, 32, 16), specular_only(0), vec3(0, 0, 3), vec3(0),
                       {PointLight{vec3(3, 4, 5), vec3(1.0f), vec3(1, 0, 0)}});
  const float ms[] = {0, 1e-4f, 1e-2f, 0.1f, 0.5f, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 1e4f};
  LineChart c{"Specular-only sphere against shininess m", "log10 m", "intensity",
          {{"Phong, mean", {}, {}}, {"exact, mean", {}, {}}, {"Phong, peak", {}, {}}, {"exact, peak", {}, {}}}, {}};
  std::vector<Image> panels;
  const RenderSettings rs = ctx.settings(kGrazeSize, kGrazeSize, Shading::phong);
  double prev_mean = 2, max_rise = 0, mean0 = 0, mean_tiny = 0;
  for (float m : ms) {
    s.mesh.materials[0].shininess = m;
    const Frame f = ctx.render(s, rs), t = ctx.truth(AnalyticShape{}, s, rs);
    double means[2], peaks[2];
    int j = 0;
    for (const Frame* g : {&f, &t}) {
      double sum = 0;
      int n = 0;
      for (std::size_t i = 0; i < g->color.size(); ++i)
        if (g->coverage[i]) sum += luminance(g->color[i]), ++n;
      means[j] = n ? sum / n : 0, peaks[j++] = max_covered(*g);
    }
    if (m > 0)
      for (int k = 0; k < 4; ++k) c.series[k].x.push_back(std::log10(double(m))), c.series[k].y.push_back(k < 2 ? means[k] : peaks[k - 2]);
    max_rise = std::max(max_rise, means[0] - prev_mean);  // the mean may only fall as m grows
    prev_mean = means[0];
    if (m == 0) mean0 = means[0];
    if (m == 1e-4f) mean_tiny = means[0];
    row(r, {"shininess", num(m), "phong", "mean", num(means[0])});
    row(r, {"shininess", num(m), "phong", "peak", num(peaks[0])});
    row(r, {"shininess", num(m), "exact", "mean", num(means[1])});
    row(r, {"shininess", num(m), "exact", "peak", num(peaks[1])});
    if (m == 0 || m == 1 || m == 10 || m == 100 || m == 1000 || m == 1e4f) panels.push_back(to_image(f));
    if (m == 1e4f) put(r, "shininess.m1e4.phong_peak", peaks[0]), put(r, "shininess.m1e4.exact_peak", peaks[1]);
  }
  put(r, "shininess.m0.phong_mean", mean0);
  put(r, "shininess.m0_minus_m1e-4_mean", mean0 - mean_tiny);
  put(r, "shininess.max_mean_rise", max_rise);
  return {c, panels};
}

void study_grazing(StudyContext& ctx, StudyResult& r) {
  r.columns = {"part", "param", "mode", "quantity", "value"};
  const LineChart terminator = grazing_terminator(ctx, r);
  grazing_backlit_plane(ctx, r);
  std::vector<Image> sphere = grazing_terminator_sphere(ctx, r);
  grazing_back_faces(ctx, r);
  grazing_light_on_surface(ctx, r);
  auto [shininess, strip] = grazing_shininess(ctx, r);
  const char* shown_m[] = {"m = 0", "m = 1", "m = 10", "m = 100", "m = 1000", "m = 10000"};
  for (std::size_t i = 0; i < strip.size() && i < std::size(shown_m); ++i) strip[i] = caption_above(strip[i], shown_m[i]);
  const char* beyond[] = {"exact", "flat", "Gouraud", "Phong"};
  for (std::size_t i = 0; i < sphere.size() && i < std::size(beyond); ++i) sphere[i] = caption_above(sphere[i], beyond[i]);
  r.figures.push_back(png_figure("grazing.png", labelled_grid({strip, sphere}, {"Phong, shininess", "terminator (blue: n.l < 0)"}, {},
                                                              "Grazing light: shininess, and light beyond the terminator")));
  r.figures.push_back(svg_figure("grazing-terminator.svg", terminator));
  r.figures.push_back(svg_figure("grazing-shininess.svg", shininess));
}

}  // namespace

SHADELAB_REGISTER_STUDY(5, "grazing",
                        "n.l near 0, back faces, a light on the surface, shininess 0 to 1e4",
                        study_grazing)

}  // namespace shadelab::lab
