// Line charts drawn by shadelab itself, for the speed/accuracy sweep: log or
// linear axes with tick labels, one curve per series, a legend, a marked
// Pareto front, guide lines and call-outs. One layout, two outputs: SVG text
// (hand-written, no dependency) or a PNG drawn with the built-in bitmap font.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "shadelab/image_io.h"

namespace shadelab {

struct ChartPoint {
  double x = 0, y = 0;
  std::string label;  // drawn next to the marker when the series (or the front) labels its points
};

struct ChartSeries {
  std::string name;
  std::string color = "#1f77b4";  // "#rrggbb"
  std::string marker = "circle";  // circle | square | triangle | diamond | none
  bool line = true;               // join the points in the given order
  bool dashed = false;
  bool label_points = false;
  std::vector<ChartPoint> points;
  bool break_at_gaps = false;  // a point that cannot be drawn ends the line (else the line skips it)
};

// A horizontal (y = value) or vertical (x = value) dashed reference line.
struct ChartGuide {
  bool horizontal = true;
  double value = 0;
  std::string label;
};

// A marked point with a short text next to it ("Gouraud: 41k triangles").
struct ChartCallout {
  double x = 0, y = 0;
  std::string text;
  std::string color = "#000000";
};

struct Chart {
  std::string title, subtitle, x_label, y_label;
  bool log_x = true, log_y = true;
  std::vector<ChartSeries> series;
  // Drawn as a grey dashed staircase through these points with open rings,
  // and listed in the legend as `pareto_name`. Empty = no front.
  std::vector<ChartPoint> pareto;
  std::string pareto_name = "Pareto front (nothing is both faster and more accurate)";
  bool label_pareto = false;
  std::vector<ChartGuide> guides;
  std::vector<ChartCallout> callouts;
  std::vector<std::string> notes;  // paragraphs under the legend, wrapped to the plot's width
  int width = 820, height = 560;   // the plot area is height - 122; a long subtitle, the legend and notes add to it
};

// Points that cannot be drawn are skipped everywhere (curves, range, front):
// non-finite coordinates, and values <= 0 on a log axis.
bool chart_value_ok(double v, bool log);

// The Pareto front of (x, y) points where smaller is better on both axes:
// the points no other point beats or ties on both, sorted by x. Points that
// cannot be drawn on the given axes are ignored.
std::vector<ChartPoint> pareto_front(const std::vector<ChartPoint>& points, bool log_x = true, bool log_y = true);

struct ChartAxis {
  double lo = 1, hi = 10;  // data range shown (padded), in data units
  bool log = true;
  double px_lo = 0, px_hi = 1;  // pixel positions of lo and hi (y: px_lo is the bottom)
  double to_pixel(double v) const;
  std::vector<double> major_ticks() const;  // labelled ticks: decades (or 1-2-5) for log, nice steps for linear
  std::vector<double> minor_ticks() const;  // unlabelled grid lines (2..9 x decade on log axes)
};

struct ChartLayout {
  ChartAxis x, y;
  double plot_left = 0, plot_top = 0, plot_right = 0, plot_bottom = 0;
  int width = 0, height = 0;  // whole picture, legend and notes included
  std::vector<std::string> subtitle_lines, note_lines;  // wrapped to the plot's width
  struct LegendEntry {
    std::string name, color, marker;
    bool dashed = false, pareto = false;
    double x = 0, y = 0;  // left end of the sample line, its vertical center
  };
  std::vector<LegendEntry> legend;  // under the x axis label, in rows
  double notes_top = 0;
};
ChartLayout layout_chart(const Chart& chart);

// Tick label text: 0.001, 0.5, 20, 1e-05, 2e+06.
std::string format_tick(double v);
std::string xml_escape(std::string_view text);

std::string chart_to_svg(const Chart& chart);
Image chart_to_image(const Chart& chart);
// By extension: .svg or .png. Throws UsageError for another extension,
// OutputError if the file cannot be written.
void write_chart(const std::string& path, const Chart& chart);

}  // namespace shadelab
