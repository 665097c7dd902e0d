// Line charts as SVG text or as a PNG. The chart is laid out once and drawn
// through a small canvas interface with two implementations: one writes SVG
// elements, the other rasterizes (2x supersampled, box-filtered) with the
// built-in bitmap font.
#include "shadelab/report/svg_chart.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "report/bitmap_font.h"
#include "shadelab/error.h"

namespace shadelab {
namespace {

constexpr double kLeft = 84, kRight = 28;  // margins left and right of the plot area
constexpr double kTitleBase = 26, kSubtitleBase = 45, kSubtitleLine = 15;
constexpr double kBaseTop = 62, kBaseBottom = 60;  // the plot's margins when there is one subtitle line and no legend/notes
constexpr double kNoteLine = 16;
constexpr double kCharWidth = 7.2;  // layout estimate of a 12 px character (DejaVu Sans ~7, bitmap font 6)

glm::vec3 parse_color(const std::string& hex) {
  unsigned r = 0, g = 0, b = 0;
  if (hex.size() == 7 && hex[0] == '#' && std::sscanf(hex.c_str() + 1, "%2x%2x%2x", &r, &g, &b) == 3)
    return glm::vec3(float(r), float(g), float(b)) / 255.0f;
  return glm::vec3(0.0f);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string data_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::vector<std::string> wrap_words(const std::string& text, std::size_t max_chars) {
  std::vector<std::string> lines;
  std::string cur, w;
  std::istringstream in(text);
  while (in >> w) {
    if (!cur.empty() && cur.size() + 1 + w.size() > max_chars) lines.push_back(cur), cur.clear();
    cur += (cur.empty() ? "" : " ") + w;
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

// ---------------------------------------------------------------------------
// Canvas: the drawing operations a chart needs, in picture pixels.

enum class Anchor { start, middle, end };

struct TextStyle {
  double size = 12;
  Anchor anchor = Anchor::start;
  std::string color = "#222222";
  bool bold = false;
  bool vertical = false;  // rotated 90 degrees counter-clockwise, reads bottom to top
};

struct Stroke {
  std::string color = "#000000";
  double width = 1;
  bool dashed = false;
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void begin_group(const std::string& cls, const std::string& extra = "") = 0;
  virtual void end_group() = 0;
  virtual void rect(double x, double y, double w, double h, const std::string& fill, const Stroke* stroke) = 0;
  virtual void polyline(const std::vector<double>& xy, const Stroke& stroke) = 0;
  // A filled (fill != "") or open marker centered at (x, y); data_x/data_y are the
  // data values the marker stands for (NaN: not a data point).
  virtual void marker(const std::string& shape, double x, double y, double r, const std::string& fill, const Stroke& stroke,
                      const std::string& cls, double data_x, double data_y) = 0;
  virtual void text(double x, double baseline, const std::string& s, const TextStyle& style, const std::string& cls) = 0;
  // Width of `s` in pixels as this canvas draws it (SVG: an estimate).
  virtual double text_width(const std::string& s, double size) const = 0;

  void line(double x0, double y0, double x1, double y1, const Stroke& s) { polyline({x0, y0, x1, y1}, s); }
};

class SvgCanvas final : public Canvas {
 public:
  SvgCanvas(int w, int h) {
    out_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " "
         << h << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  }
  std::string finish() {
    out_ << "</svg>\n";
    return out_.str();
  }
  void begin_group(const std::string& cls, const std::string& extra) override {
    out_ << "<g class=\"" << xml_escape(cls) << "\"" << extra << ">\n";
  }
  void end_group() override { out_ << "</g>\n"; }
  void rect(double x, double y, double w, double h, const std::string& fill, const Stroke* stroke) override {
    out_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h) << "\" fill=\""
         << (fill.empty() ? "none" : fill) << "\"";
    if (stroke) out_ << stroke_attrs(*stroke);
    out_ << "/>\n";
  }
  void polyline(const std::vector<double>& xy, const Stroke& stroke) override {
    if (xy.size() < 4) return;
    out_ << "<polyline fill=\"none\" points=\"";
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2) out_ << (i ? " " : "") << num(xy[i]) << "," << num(xy[i + 1]);
    out_ << "\"" << stroke_attrs(stroke) << " stroke-linejoin=\"round\"/>\n";
  }
  void marker(const std::string& shape, double x, double y, double r, const std::string& fill, const Stroke& stroke,
              const std::string& cls, double dx, double dy) override {
    std::string data;
    if (std::isfinite(dx) && std::isfinite(dy)) data = " data-x=\"" + data_num(dx) + "\" data-y=\"" + data_num(dy) + "\"";
    const std::string common = " class=\"" + cls + "\"" + data + " fill=\"" + (fill.empty() ? "none" : fill) + "\"" + stroke_attrs(stroke);
    if (shape == "square") {
      out_ << "<rect x=\"" << num(x - r) << "\" y=\"" << num(y - r) << "\" width=\"" << num(2 * r) << "\" height=\"" << num(2 * r)
           << "\"" << common << "/>\n";
      return;
    }
    if (shape == "triangle" || shape == "diamond") {
      const std::vector<double> p = polygon(shape, x, y, r);
      out_ << "<polygon points=\"";
      for (std::size_t i = 0; i + 1 < p.size(); i += 2) out_ << (i ? " " : "") << num(p[i]) << "," << num(p[i + 1]);
      out_ << "\"" << common << "/>\n";
      return;
    }
    out_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\"" << common << "/>\n";
  }
  void text(double x, double y, const std::string& s, const TextStyle& st, const std::string& cls) override {
    out_ << "<text class=\"" << cls << "\" x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(st.size) << "\" fill=\""
         << st.color << "\"";
    if (st.anchor == Anchor::middle) out_ << " text-anchor=\"middle\"";
    if (st.anchor == Anchor::end) out_ << " text-anchor=\"end\"";
    if (st.bold) out_ << " font-weight=\"bold\"";
    if (st.vertical) out_ << " transform=\"rotate(-90 " << num(x) << " " << num(y) << ")\"";
    out_ << ">" << xml_escape(s) << "</text>\n";
  }
  double text_width(const std::string& s, double size) const override { return 0.6 * size * static_cast<double>(s.size()); }

  static std::vector<double> polygon(const std::string& shape, double x, double y, double r) {
    if (shape == "triangle") return {x, y - 1.2 * r, x + 1.1 * r, y + 0.8 * r, x - 1.1 * r, y + 0.8 * r};
    return {x, y - 1.3 * r, x + 1.3 * r, y, x, y + 1.3 * r, x - 1.3 * r, y};
  }

 private:
  static std::string stroke_attrs(const Stroke& s) {
    std::string a = " stroke=\"" + s.color + "\" stroke-width=\"" + num(s.width) + "\"";
    if (s.dashed) a += " stroke-dasharray=\"6 4\"";
    return a;
  }
  std::ostringstream out_;
};

// Draws at kSuper x the picture size, then box-filters down.
class RasterCanvas final : public Canvas {
 public:
  static constexpr int kSuper = 2;
  RasterCanvas(int w, int h) : w_(w), h_(h), W_(w * kSuper), H_(h * kSuper), px_(static_cast<std::size_t>(W_) * H_, glm::vec3(1.0f)) {}

  Image finish() const {
    Image im;
    im.width = w_, im.height = h_;
    im.rgb.resize(static_cast<std::size_t>(w_) * h_);
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        glm::vec3 s(0.0f);
        for (int j = 0; j < kSuper; ++j)
          for (int i = 0; i < kSuper; ++i) s += px_[static_cast<std::size_t>(y * kSuper + j) * W_ + x * kSuper + i];
        im.rgb[static_cast<std::size_t>(y) * w_ + x] = s / float(kSuper * kSuper);
      }
    return im;
  }
  void begin_group(const std::string&, const std::string&) override {}
  void end_group() override {}
  void rect(double x, double y, double w, double h, const std::string& fill, const Stroke* stroke) override {
    if (!fill.empty() && fill != "none") {
      const glm::vec3 c = parse_color(fill);
      const int x0 = clampx(int(std::lround(x * kSuper))), x1 = clampx(int(std::lround((x + w) * kSuper)));
      const int y0 = clampy(int(std::lround(y * kSuper))), y1 = clampy(int(std::lround((y + h) * kSuper)));
      for (int py = y0; py < y1; ++py)
        for (int qx = x0; qx < x1; ++qx) px_[static_cast<std::size_t>(py) * W_ + qx] = c;
    }
    if (stroke) polyline({x, y, x + w, y, x + w, y + h, x, y + h, x, y}, *stroke);
  }
  void polyline(const std::vector<double>& xy, const Stroke& s) override {
    const glm::vec3 c = parse_color(s.color);
    const double hw = std::max(0.5, s.width / 2) * kSuper;
    double dash_phase = 0;
    for (std::size_t i = 0; i + 3 < xy.size(); i += 2) {
      const double ax = xy[i] * kSuper, ay = xy[i + 1] * kSuper, bx = xy[i + 2] * kSuper, by = xy[i + 3] * kSuper;
      if (!s.dashed) {
        segment(ax, ay, bx, by, hw, c);
        continue;
      }
      const double len = std::hypot(bx - ax, by - ay);
      const double on = 6.0 * kSuper, period = 10.0 * kSuper;
      for (double t = -dash_phase; t < len; t += period) {
        const double t0 = std::max(0.0, t), t1 = std::min(len, t + on);
        if (t1 > t0 && len > 0)
          segment(ax + (bx - ax) * t0 / len, ay + (by - ay) * t0 / len, ax + (bx - ax) * t1 / len, ay + (by - ay) * t1 / len, hw, c);
      }
      dash_phase = std::fmod(dash_phase + len, period);
    }
  }
  void marker(const std::string& shape, double x, double y, double r, const std::string& fill, const Stroke& stroke,
              const std::string&, double, double) override {
    const double cx = x * kSuper, cy = y * kSuper, R = r * kSuper;
    if (shape == "circle") {
      const double ro = R + stroke.width * kSuper / 2, ri = fill.empty() ? R - stroke.width * kSuper / 2 : -1;
      const glm::vec3 fc = parse_color(fill), sc = parse_color(stroke.color);
      for (int py = clampy(int(cy - ro - 1)); py <= clampy(int(cy + ro + 1)); ++py)
        for (int qx = clampx(int(cx - ro - 1)); qx <= clampx(int(cx + ro + 1)); ++qx) {
          const double d = std::hypot(qx + 0.5 - cx, py + 0.5 - cy);
          if (d > ro) continue;
          if (!fill.empty() && d <= R - stroke.width * kSuper / 2) px_[static_cast<std::size_t>(py) * W_ + qx] = fc;
          else if (d >= ri) px_[static_cast<std::size_t>(py) * W_ + qx] = sc;
        }
      return;
    }
    std::vector<double> p;
    if (shape == "square") p = {x - r, y - r, x + r, y - r, x + r, y + r, x - r, y + r};
    else p = SvgCanvas::polygon(shape, x, y, r);
    if (!fill.empty()) fill_convex(p, parse_color(fill));
    p.push_back(p[0]), p.push_back(p[1]);
    polyline(p, stroke);
  }
  void text(double x, double y, const std::string& s, const TextStyle& st, const std::string&) override {
    const int fs = font_scale(st.size);
    const double w = font::text_width(s, fs);
    const glm::vec3 c = parse_color(st.color);
    const double shift = st.anchor == Anchor::middle ? w / 2 : st.anchor == Anchor::end ? w : 0;
    const int bold = st.bold ? 1 : 0;
    if (!st.vertical) {
      const int left = int(std::lround(x * kSuper - shift)), top = int(std::lround(y * kSuper)) - font::kGlyphHeight * fs;
      font::for_each_ink(left, top, s, fs, [&](int px, int py) {
        for (int b = 0; b <= bold; ++b) put(px + b, py, c);
      });
    } else {
      // Rotated: the text's x runs up the picture, its rows run right.
      const int ox = int(std::lround(x * kSuper)) - font::kGlyphHeight * fs, oy = int(std::lround(y * kSuper + shift));
      font::for_each_ink(0, 0, s, fs, [&](int tx, int ty) {
        for (int b = 0; b <= bold; ++b) put(ox + ty, oy - tx - b, c);
      });
    }
  }
  double text_width(const std::string& s, double size) const override {
    return double(font::text_width(s, font_scale(size))) / kSuper;
  }

 private:
  static int font_scale(double size) { return std::max(1, int(std::lround(size * kSuper / 12.0))); }
  int clampx(int v) const { return std::clamp(v, 0, W_ - 1); }
  int clampy(int v) const { return std::clamp(v, 0, H_ - 1); }
  void put(int x, int y, glm::vec3 c) {
    if (x >= 0 && y >= 0 && x < W_ && y < H_) px_[static_cast<std::size_t>(y) * W_ + x] = c;
  }
  void segment(double ax, double ay, double bx, double by, double hw, glm::vec3 c) {
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    for (int py = clampy(int(std::min(ay, by) - hw - 1)); py <= clampy(int(std::max(ay, by) + hw + 1)); ++py)
      for (int qx = clampx(int(std::min(ax, bx) - hw - 1)); qx <= clampx(int(std::max(ax, bx) + hw + 1)); ++qx) {
        const double px = qx + 0.5, pyc = py + 0.5;
        double t = len2 > 0 ? ((px - ax) * dx + (pyc - ay) * dy) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        if (std::hypot(px - (ax + t * dx), pyc - (ay + t * dy)) <= hw) px_[static_cast<std::size_t>(py) * W_ + qx] = c;
      }
  }
  void fill_convex(const std::vector<double>& p, glm::vec3 c) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t i = 0; i + 1 < p.size(); i += 2)
      x0 = std::min(x0, p[i]), x1 = std::max(x1, p[i]), y0 = std::min(y0, p[i + 1]), y1 = std::max(y1, p[i + 1]);
    const std::size_t n = p.size() / 2;
    for (int py = clampy(int(y0 * kSuper)); py <= clampy(int(y1 * kSuper) + 1); ++py)
      for (int qx = clampx(int(x0 * kSuper)); qx <= clampx(int(x1 * kSuper) + 1); ++qx) {
        const double X = (qx + 0.5) / kSuper, Y = (py + 0.5) / kSuper;
        int pos = 0, neg = 0;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t j = (k + 1) % n;
          const double e = (p[2 * j] - p[2 * k]) * (Y - p[2 * k + 1]) - (p[2 * j + 1] - p[2 * k + 1]) * (X - p[2 * k]);
          (e >= 0 ? pos : neg)++;
        }
        if (pos == int(n) || neg == int(n)) px_[static_cast<std::size_t>(py) * W_ + qx] = c;
      }
  }

  int w_, h_, W_, H_;
  std::vector<glm::vec3> px_;
};

// ---------------------------------------------------------------------------

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v, bool log) {
    if (!chart_value_ok(v, log)) return;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
};

ChartAxis make_axis(Range r, bool log, double px_lo, double px_hi) {
  ChartAxis a;
  a.log = log, a.px_lo = px_lo, a.px_hi = px_hi;
  if (!(r.lo <= r.hi)) r.lo = log ? 1 : 0, r.hi = log ? 10 : 1;  // nothing to draw
  if (log) {
    double l0 = std::log10(r.lo), l1 = std::log10(r.hi);
    if (l1 - l0 < 1e-9) l0 -= 0.5, l1 += 0.5;
    const double pad = 0.05 * (l1 - l0);
    a.lo = std::pow(10.0, l0 - pad), a.hi = std::pow(10.0, l1 + pad);
  } else {
    double l0 = r.lo, l1 = r.hi;
    if (l1 - l0 < 1e-12 * std::max(1.0, std::abs(l0))) l0 -= 0.5, l1 += 0.5;
    const double pad = 0.05 * (l1 - l0);
    a.lo = l0 - pad, a.hi = l1 + pad;
  }
  return a;
}

void draw_marker(Canvas& c, const std::string& shape, double x, double y, const std::string& color, const std::string& cls,
                 double dx, double dy) {
  if (shape == "none") return;  // a line-only series
  Stroke s{"#ffffff", 1.0, false};
  c.marker(shape, x, y, shape == "square" ? 3.6 : 4.2, color, s, cls, dx, dy);
}

void draw_chart(const Chart& ch, const ChartLayout& L, Canvas& c) {
  const double pl = L.plot_left, pt = L.plot_top, pr = L.plot_right, pb = L.plot_bottom;
  auto X = [&](double v) { return L.x.to_pixel(v); };
  auto Y = [&](double v) { return L.y.to_pixel(v); };
  auto ok = [&](const ChartPoint& p) { return chart_value_ok(p.x, ch.log_x) && chart_value_ok(p.y, ch.log_y); };
  // Text boxes already placed in the plot, so that optional labels can skip
  // spots where they would overlap.
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  auto box_of = [](double x, double baseline, double w, double size) {
    return Box{x - 1, baseline - 0.8 * size - 1, x + w + 1, baseline + 0.25 * size + 1};
  };
  auto reserve = [&](double x, double baseline, double w, double size) { placed.push_back(box_of(x, baseline, w, size)); };
  auto is_free = [&](double x, double baseline, double w, double size) {
    const Box b = box_of(x, baseline, w, size);
    for (const Box& o : placed)
      if (b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1) return false;
    return b.x0 >= pl && b.x1 <= pr && b.y0 >= pt && b.y1 <= pb;
  };

  c.rect(0, 0, L.width, L.height, "#ffffff", nullptr);
  c.begin_group("title");
  c.text(pl, kTitleBase, ch.title, TextStyle{17, Anchor::start, "#111111", true, false}, "title");
  for (std::size_t i = 0; i < L.subtitle_lines.size(); ++i)
    c.text(pl, kSubtitleBase + kSubtitleLine * double(i), L.subtitle_lines[i], TextStyle{12, Anchor::start, "#555555", false, false},
           "subtitle");
  c.end_group();

  // Grid and axes.
  c.begin_group("grid");
  for (double v : L.x.minor_ticks()) c.line(X(v), pt, X(v), pb, Stroke{"#f0f0f0", 1, false});
  for (double v : L.y.minor_ticks()) c.line(pl, Y(v), pr, Y(v), Stroke{"#f0f0f0", 1, false});
  for (double v : L.x.major_ticks()) c.line(X(v), pt, X(v), pb, Stroke{"#d4d4d4", 1, false});
  for (double v : L.y.major_ticks()) c.line(pl, Y(v), pr, Y(v), Stroke{"#d4d4d4", 1, false});
  c.end_group();
  c.begin_group("axes");
  const Stroke frame{"#444444", 1.2, false};
  c.rect(pl, pt, pr - pl, pb - pt, "", &frame);
  const TextStyle tick{11.5, Anchor::middle, "#333333", false, false};
  for (double v : L.x.major_ticks()) {
    c.line(X(v), pb, X(v), pb + 5, frame);
    c.text(X(v), pb + 19, format_tick(v), tick, "tick-x");
  }
  TextStyle ytick = tick;
  ytick.anchor = Anchor::end;
  for (double v : L.y.major_ticks()) {
    c.line(pl - 5, Y(v), pl, Y(v), frame);
    c.text(pl - 8, Y(v) + 4, format_tick(v), ytick, "tick-y");
  }
  c.text((pl + pr) / 2, pb + 44, ch.x_label, TextStyle{13, Anchor::middle, "#111111", false, false}, "x-label");
  c.text(22, (pt + pb) / 2, ch.y_label, TextStyle{13, Anchor::middle, "#111111", false, true}, "y-label");
  c.end_group();

  // Guides.
  if (!ch.guides.empty()) {
    c.begin_group("guides");
    for (const ChartGuide& g : ch.guides) {
      if (!chart_value_ok(g.value, g.horizontal ? ch.log_y : ch.log_x)) continue;
      const Stroke s{"#777777", 1.2, true};
      if (g.horizontal) {
        const double y = Y(g.value);
        if (y < pt || y > pb) continue;
        c.line(pl, y, pr, y, s);
        c.text(pr - 6, y - 5, g.label, TextStyle{11, Anchor::end, "#555555", false, false}, "guide-label");
        reserve(pr - 6 - c.text_width(g.label, 11), y - 5, c.text_width(g.label, 11), 11);
      } else {
        const double x = X(g.value);
        if (x < pl || x > pr) continue;
        c.line(x, pt, x, pb, s);
        c.text(x + 4, pt + 14, g.label, TextStyle{11, Anchor::start, "#555555", false, false}, "guide-label");
        reserve(x + 4, pt + 14, c.text_width(g.label, 11), 11);
      }
    }
    c.end_group();
  }

  // Call-out labels: placed before the optional point labels, drawn last.
  struct PlacedCallout {
    ChartCallout k;
    double tx, ty;
  };
  std::vector<PlacedCallout> callouts;
  {
    std::vector<ChartCallout> ks;
    for (const ChartCallout& k : ch.callouts)
      if (chart_value_ok(k.x, ch.log_x) && chart_value_ok(k.y, ch.log_y)) ks.push_back(k);
    std::sort(ks.begin(), ks.end(), [](const ChartCallout& a, const ChartCallout& b) { return a.x < b.x; });
    for (std::size_t i = 0; i < ks.size(); ++i) {
      const double x = X(ks[i].x), y = Y(ks[i].y), w = c.text_width(ks[i].text, 11);
      // Above the marker, alternately to its left and right; below if that is taken.
      const bool left = i % 2 == 0;
      double tx = std::clamp(left ? x - w - 6 : x + 6, pl + 4, pr - w - 4), ty = y - 9;
      if (!is_free(tx, ty, w, 11)) ty = y + 20;
      reserve(tx, ty, w, 11);
      callouts.push_back({ks[i], tx, ty});
    }
  }

  // Pareto front, under the curves: the staircase of the best error reachable
  // within each time budget.
  std::vector<ChartPoint> front;
  for (const ChartPoint& p : ch.pareto)
    if (ok(p)) front.push_back(p);
  std::sort(front.begin(), front.end(), [](const ChartPoint& a, const ChartPoint& b) { return a.x < b.x; });
  if (!front.empty()) {
    c.begin_group("pareto");
    std::vector<double> xy;
    for (std::size_t i = 0; i < front.size(); ++i) {
      if (i) xy.push_back(X(front[i].x)), xy.push_back(Y(front[i - 1].y));
      xy.push_back(X(front[i].x)), xy.push_back(Y(front[i].y));
    }
    xy.push_back(pr), xy.push_back(Y(front.back().y));
    c.polyline(xy, Stroke{"#9a9a9a", 5, false});
    c.end_group();
  }

  // Series.
  for (const ChartSeries& s : ch.series) {
    c.begin_group("series", " data-name=\"" + xml_escape(s.name) + "\"");
    std::vector<double> xy;
    for (const ChartPoint& p : s.points) {
      if (ok(p)) xy.push_back(X(p.x)), xy.push_back(Y(p.y));
      else if (s.break_at_gaps && s.line && !xy.empty()) c.polyline(xy, Stroke{s.color, 2, s.dashed}), xy.clear();
    }
    if (s.line && !(s.break_at_gaps && xy.empty())) c.polyline(xy, Stroke{s.color, 2, s.dashed});
    for (const ChartPoint& p : s.points)
      if (ok(p)) {
        draw_marker(c, s.marker, X(p.x), Y(p.y), s.color, "point", p.x, p.y);
        placed.push_back(Box{X(p.x) - 5, Y(p.y) - 5, X(p.x) + 5, Y(p.y) + 5});
      }
    if (s.label_points)
      for (const ChartPoint& p : s.points)
        if (ok(p) && !p.label.empty())
          c.text(X(p.x) + 6, Y(p.y) - 6, p.label, TextStyle{10, Anchor::start, s.color, false, false}, "point-label");
    c.end_group();
  }

  // Rings on the front, over the curves.
  if (!front.empty()) {
    c.begin_group("pareto-points");
    for (const ChartPoint& p : front) {
      c.marker("circle", X(p.x), Y(p.y), 7.5, "", Stroke{"#333333", 1.5, false}, "pareto-point", p.x, p.y);
      if (ch.label_pareto && !p.label.empty()) {
        // Below-left of the ring, else above-left, else right; skipped where every spot is taken.
        const double w = c.text_width(p.label, 10), x = X(p.x), y = Y(p.y);
        const double spots[3][2] = {{x - 9 - w, y + 17}, {x - 9 - w, y - 9}, {x + 10, y + 4}};
        for (const auto& sp : spots)
          if (is_free(sp[0], sp[1], w, 10)) {
            c.text(sp[0], sp[1], p.label, TextStyle{10, Anchor::start, "#333333", false, false}, "pareto-label");
            reserve(sp[0], sp[1], w, 10);
            break;
          }
      }
    }
    c.end_group();
  }

  // Call-outs.
  if (!callouts.empty()) {
    c.begin_group("callouts");
    for (const PlacedCallout& p : callouts) {
      c.marker("diamond", X(p.k.x), Y(p.k.y), 5.5, "#ffffff", Stroke{p.k.color, 2, false}, "callout", p.k.x, p.k.y);
      c.text(p.tx, p.ty, p.k.text, TextStyle{11, Anchor::start, p.k.color, true, false}, "callout-label");
    }
    c.end_group();
  }

  // Legend: rows of entries under the x axis label.
  if (!L.legend.empty()) {
    c.begin_group("legend");
    for (const ChartLayout::LegendEntry& e : L.legend) {
      const double y = e.y;
      if (e.pareto) {
        c.line(e.x, y, e.x + 28, y, Stroke{"#9a9a9a", 5, false});
        c.marker("circle", e.x + 14, y, 7, "", Stroke{"#333333", 1.5, false}, "legend-marker", NAN, NAN);
      } else {
        c.line(e.x, y, e.x + 28, y, Stroke{e.color, 2, e.dashed});
        draw_marker(c, e.marker, e.x + 14, y, e.color, "legend-marker", NAN, NAN);
      }
      c.text(e.x + 36, y + 4, e.name, TextStyle{12, Anchor::start, "#222222", false, false}, "legend-label");
    }
    c.end_group();
  }

  // Notes under the plot.
  if (!L.note_lines.empty()) {
    c.begin_group("notes");
    for (std::size_t i = 0; i < L.note_lines.size(); ++i)
      c.text(pl, L.notes_top + kNoteLine * double(i + 1), L.note_lines[i], TextStyle{12, Anchor::start, "#222222", false, false},
             "note");
    c.end_group();
  }
}

}  // namespace

bool chart_value_ok(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

std::vector<ChartPoint> pareto_front(const std::vector<ChartPoint>& points, bool log_x, bool log_y) {
  std::vector<ChartPoint> p;
  for (const ChartPoint& q : points)
    if (chart_value_ok(q.x, log_x) && chart_value_ok(q.y, log_y)) p.push_back(q);
  std::sort(p.begin(), p.end(), [](const ChartPoint& a, const ChartPoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<ChartPoint> front;
  double best = std::numeric_limits<double>::infinity();
  for (const ChartPoint& q : p)
    if (q.y < best) front.push_back(q), best = q.y;
  return front;
}

double ChartAxis::to_pixel(double v) const {
  const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
  return px_lo + t * (px_hi - px_lo);
}

std::vector<double> ChartAxis::major_ticks() const {
  std::vector<double> t;
  if (log) {
    const int k0 = int(std::ceil(std::log10(lo) - 1e-9)), k1 = int(std::floor(std::log10(hi) + 1e-9));
    for (int k = k0; k <= k1; ++k) t.push_back(std::pow(10.0, k));
    if (t.size() >= 3) return t;
    // Less than two decades: 1-2-5 steps.
    t.clear();
    for (int k = k0 - 1; k <= k1; ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
      }
    if (t.size() >= 2) return t;
  }
  // Linear (or a log axis spanning less than a factor of 2): nice steps.
  const double span = hi - lo;
  const double raw = span / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  t.clear();
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::vector<double> ChartAxis::minor_ticks() const {
  std::vector<double> t;
  if (!log) return t;
  const int k0 = int(std::floor(std::log10(lo))), k1 = int(std::ceil(std::log10(hi)));
  const std::vector<double> majors = major_ticks();
  for (int k = k0; k <= k1; ++k)
    for (int m = 2; m <= 9; ++m) {
      const double v = m * std::pow(10.0, k);
      if (v <= lo || v >= hi) continue;
      bool is_major = false;
      for (double M : majors) is_major |= std::abs(M - v) <= 1e-9 * v;
      if (!is_major) t.push_back(v);
    }
  return t;
}

ChartLayout layout_chart(const Chart& ch) {
  ChartLayout L;
  L.width = ch.width;
  L.plot_left = kLeft, L.plot_right = ch.width - kRight;
  const std::size_t chars = std::size_t(std::max(20.0, (L.plot_right - L.plot_left) / kCharWidth));
  L.subtitle_lines = wrap_words(ch.subtitle, chars);
  const double extra_sub = L.subtitle_lines.size() > 1 ? kSubtitleLine * double(L.subtitle_lines.size() - 1) : 0;
  L.plot_top = kBaseTop + extra_sub;
  L.plot_bottom = L.plot_top + std::max(120.0, ch.height - kBaseTop - kBaseBottom);
  double y = L.plot_bottom + kBaseBottom;  // below the x axis label

  // Legend entries, left to right, wrapping at the plot's width.
  std::vector<ChartLayout::LegendEntry> entries;
  for (const ChartSeries& s : ch.series) entries.push_back({s.name, s.color, s.marker, s.dashed, false, 0, 0});
  bool any_front = false;
  for (const ChartPoint& p : ch.pareto) any_front |= chart_value_ok(p.x, ch.log_x) && chart_value_ok(p.y, ch.log_y);
  if (any_front) entries.push_back({ch.pareto_name, "#9a9a9a", "circle", false, true, 0, 0});
  if (!entries.empty()) {
    double x = L.plot_left;
    y += 12;
    for (auto& e : entries) {
      const double w = 36 + kCharWidth * double(e.name.size()) + 22;
      if (x > L.plot_left && x + w - 22 > L.plot_right) x = L.plot_left, y += 20;
      e.x = x, e.y = y;
      x += w;
    }
    L.legend = entries;
    y += 12;
  }
  for (const std::string& n : ch.notes)
    for (const std::string& line : wrap_words(n, chars)) L.note_lines.push_back(line);
  L.notes_top = y;
  y += kNoteLine * double(L.note_lines.size()) + 10;
  L.height = int(std::ceil(std::max(y, double(ch.height))));
  Range rx, ry;
  auto add = [&](const ChartPoint& p) {
    if (!chart_value_ok(p.x, ch.log_x) || !chart_value_ok(p.y, ch.log_y)) return;
    rx.add(p.x, ch.log_x), ry.add(p.y, ch.log_y);
  };
  for (const ChartSeries& s : ch.series)
    for (const ChartPoint& p : s.points) add(p);
  for (const ChartPoint& p : ch.pareto) add(p);
  for (const ChartCallout& k : ch.callouts) add(ChartPoint{k.x, k.y, ""});
  for (const ChartGuide& g : ch.guides) (g.horizontal ? ry : rx).add(g.value, g.horizontal ? ch.log_y : ch.log_x);
  L.x = make_axis(rx, ch.log_x, L.plot_left, L.plot_right);
  L.y = make_axis(ry, ch.log_y, L.plot_bottom, L.plot_top);
  return L;
}

std::string format_tick(double v) {
  if (v == 0) return "0";
  char buf[32];
  // Counts: 10k, 250k, 1M.
  if (std::abs(v) >= 1e4 && std::abs(v) < 1e10) {
    const bool mega = std::abs(v) >= 1e6;
    std::snprintf(buf, sizeof buf, "%g%s", v / (mega ? 1e6 : 1e3), mega ? "M" : "k");
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') continue;  // not allowed in XML 1.0
        out += c;
    }
  }
  return out;
}

std::string chart_to_svg(const Chart& chart) {
  const ChartLayout L = layout_chart(chart);
  SvgCanvas c(L.width, L.height);
  draw_chart(chart, L, c);
  return c.finish();
}

Image chart_to_image(const Chart& chart) {
  const ChartLayout L = layout_chart(chart);
  RasterCanvas c(L.width, L.height);
  draw_chart(chart, L, c);
  return c.finish();
}

void write_chart(const std::string& path, const Chart& chart) {
  auto ends_with = [&](const char* ext) {
    const std::size_t n = std::char_traits<char>::length(ext);
    if (path.size() < n) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (std::tolower(static_cast<unsigned char>(path[path.size() - n + i])) != ext[i]) return false;
    return true;
  };
  if (ends_with(".svg")) {
    const std::string svg = chart_to_svg(chart);
    write_file_atomic(path, svg.data(), svg.size());
  } else if (ends_with(".png")) {
    const Image im = chart_to_image(chart);
    write_color(path, im.width, im.height, im.rgb);
  } else {
    throw UsageError("chart " + path + ": the extension must be .svg or .png");
  }
}

}  // namespace shadelab
