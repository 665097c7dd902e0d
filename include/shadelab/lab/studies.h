// Stability studies: where each interpolation method fails, measured. Each
// study renders a small, fixed scene in the three shading modes (and the
// analytic truth where there is one), and returns its headline numbers, a
// table and its figures. `shadelab study NAME --out DIR` writes them; the
// test suite asserts the expected behaviour from the same numbers.
//
//   highlight-motion  a light moving across a coarse and a fine sphere: peak and centroid jitter
//   triangulation     one quad mesh split along either diagonal: per-pixel difference per mode
//   mach-bands        luminance along a scanline: slope discontinuities at projected edges
//   normal-length     the interpolated normal's length, and the error without renormalization
//   grazing           n.l near 0, back faces, a light on the surface, shininess 0 .. 1e4
//   perspective       perspective-correct against affine interpolation on a tilted plane
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "shadelab/image_io.h"

namespace shadelab {

struct StudyInfo {
  std::string name;
  std::string summary;  // one line
};

// The studies, in the order above.
std::vector<StudyInfo> study_list();

// A figure: a raster image (written as PNG) or, when `svg` is not empty, an
// SVG document.
struct StudyFigure {
  std::string file;  // file name only, e.g. "grazing-terminator.svg"
  Image image;
  std::string svg;
};

struct StudyResult {
  std::string name;
  std::string summary;
  // Headline numbers, in a stable order; keys like "coarse.gouraud.peak_range".
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<std::string> columns;             // the CSV header
  std::vector<std::vector<std::string>> rows;   // the CSV body, one cell per column
  std::vector<StudyFigure> figures;

  // The metric named `key`; throws std::out_of_range naming it if absent.
  double metric(const std::string& key) const;
};

// Runs the study `name` (see study_list()); throws UsageError for an unknown
// name. `threads` as RenderSettings::threads (0 = all).
StudyResult run_study(const std::string& name, int threads = 0);

// Writes DIR/NAME.json (summary, metrics, figure names), DIR/NAME.csv and
// every figure into DIR, which must exist. Throws OutputError.
void write_study(const StudyResult& result, const std::string& dir);

}  // namespace shadelab
