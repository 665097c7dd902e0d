// The pieces the studies share (see study.h).
#include "lab/study.h"

#include <cmath>
#include <iterator>

#include "shadelab/report/svg_chart.h"

namespace shadelab::lab {

RenderSettings StudyContext::settings(int w, int h, Shading mode) const {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.shading = mode, rs.threads = threads;
  return rs;
}

Frame StudyContext::render(const Scene& scene, const RenderSettings& rs) {
  renderer.set_settings(rs);
  Frame f = renderer.render(scene);
  count(f);
  return f;
}

Frame StudyContext::truth(const AnalyticShape& shape, const Scene& scene, const RenderSettings& rs) {
  Frame f;
  render_analytic(shape, scene, rs, f);
  count(f);
  return f;
}

void StudyContext::count(const Frame& f) {
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    const float v[4] = {f.color[i].r, f.color[i].g, f.color[i].b, f.depth[i]};
    bool finite = true, in_range = true;
    for (float x : v) finite = finite && std::isfinite(x), in_range = in_range && x >= 0.0f && x <= 1.0f;
    nonfinite_pixels += !finite;
    out_of_range_pixels += finite && !in_range;
  }
}

std::string num(double v) { return fmt("%.6g", v); }

Image to_image(const Frame& f) {
  Image im;
  im.width = f.width, im.height = f.height, im.rgb = f.color;
  return im;
}

DiffResult compare(const Frame& a, const Frame& b) {
  const Coverage ca(a.coverage.begin(), a.coverage.end()), cb(b.coverage.begin(), b.coverage.end());
  return diff_images(to_image(a), to_image(b), ca, cb);
}

Material make_material(glm::vec3 ka, glm::vec3 kd, glm::vec3 ks, float m) {
  Material mat;
  mat.ka = ka, mat.kd = kd, mat.ks = ks, mat.shininess = m;
  return mat;
}

Material reference_material() {
  return make_material(glm::vec3(0.1f), glm::vec3(0.8f, 0.3f, 0.2f), glm::vec3(0.6f), 40.0f);
}

Scene make_scene(Mesh mesh, const Material& mat, glm::vec3 eye, glm::vec3 target, std::vector<Light> lights) {
  Scene s;
  s.mesh = std::move(mesh);
  s.mesh.materials = {mat};
  s.camera.eye = eye, s.camera.target = target;
  s.lights = std::move(lights);
  s.ambient = glm::vec3(1.0f);
  return s;
}

std::string mode_at(Shading mode, int segments, int rings) {
  return std::string(shading_title(mode)) + ", " + std::to_string(segments) + "x" + std::to_string(rings);
}

Image heat(const Frame& a, const Frame& b, double scale) { return render_heatmap(compare(a, b), scale); }

StudyFigure svg_figure(const std::string& file, const LineChart& lc) {
  static const char* const kPalette[] = {"#000000", "#1f77b4", "#d62728", "#2ca02c",
                                         "#ff7f0e", "#9467bd", "#8c564b", "#17becf"};
  Chart c;
  c.title = lc.title, c.x_label = lc.xlabel, c.y_label = lc.ylabel;
  c.log_x = false, c.log_y = false;
  for (std::size_t k = 0; k < lc.series.size(); ++k) {
    const Line& l = lc.series[k];
    ChartSeries s;
    s.name = l.label;
    s.color = kPalette[k % std::size(kPalette)];
    s.marker = "none";
    s.break_at_gaps = true;
    for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i) s.points.push_back({l.x[i], l.y[i], {}});
    c.series.push_back(std::move(s));
  }
  for (double m : lc.marks) c.guides.push_back({false, m, {}});
  return {file, {}, chart_to_svg(c)};
}

StudyFigure png_figure(const std::string& file, Image image) { return {file, std::move(image), {}}; }

}  // namespace shadelab::lab
