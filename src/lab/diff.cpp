// Image comparison: metrics, heatmap and side-by-side strip (see diff.h).
#include "shadelab/diff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "report/bitmap_font.h"
#include "shadelab/error.h"

namespace shadelab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const glm::vec3 kBackground{0.08f, 0.08f, 0.08f};  // canvas around panels and legend
const glm::vec3 kLegendInk{0.85f, 0.85f, 0.85f};   // bar outline, ticks, labels

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

std::size_t pixel_count(const Image& img) {
  return static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
}

void fill(Image& img, int w, int h, glm::vec3 color) {
  img.width = w;
  img.height = h;
  img.rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), color);
  img.has_alpha = false;
  img.alpha_mask.clear();
}

void set_pixel(Image& img, int x, int y, glm::vec3 color) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  img.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + x] = color;
}

void blit(Image& dst, const Image& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x)
      set_pixel(dst, x0 + x, y0 + y, src.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(src.width) + x]);
}

// Short tick label, e.g. "0", "0.00196", "1.5e-05".
std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Coverage coverage_from_mask(const Image& mask) {
  Coverage cover(mask.rgb.size());
  for (std::size_t i = 0; i < cover.size(); ++i) {
    const glm::vec3& p = mask.rgb[i];
    cover[i] = std::max({p.r, p.g, p.b}) > 0.5f ? 1 : 0;
  }
  return cover;
}

Coverage coverage_of(const Image& image) {
  if (image.has_alpha && image.alpha_mask.size() == image.rgb.size()) return image.alpha_mask;
  return Coverage(image.rgb.size(), 1);
}

namespace {

// The metrics over the pixels both cover; `rgb_a(i)`, `covered_a(i)` etc.
// read the images in whatever form they are held.
template <class RgbA, class RgbB, class CoverA, class CoverB>
DiffResult diff_core(int width, int height, const RgbA& rgb_a, const RgbB& rgb_b, const CoverA& covered_a,
                     const CoverB& covered_b, double threshold, bool per_pixel) {
  if (!(threshold >= 0.0) || !std::isfinite(threshold))
    throw UsageError("threshold must be a finite number >= 0");
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  DiffResult r;
  r.width = width;
  r.height = height;
  r.threshold = threshold;
  if (per_pixel) {
    r.error.assign(n, 0.0f);
    r.state.assign(n, PixelState::kUncovered);
  }

  double sum = 0.0, sum_sq = 0.0;
  std::uint64_t finite_samples = 0;
  double worst = -1.0;  // so the first compared pixel sets the max position
  for (std::size_t i = 0; i < n; ++i) {
    const bool ca = covered_a(i), cb = covered_b(i);
    if (!ca || !cb) {
      if (ca != cb) {
        if (per_pixel) r.state[i] = PixelState::kMismatch;
        ++r.coverage_mismatch;
      }
      continue;
    }
    if (per_pixel) r.state[i] = PixelState::kCompared;
    ++r.compared_pixels;
    const glm::vec3 pa = rgb_a(i), pb = rgb_b(i);
    double pixel_err = 0.0;
    bool nonfinite = false;
    for (int c = 0; c < 3; ++c) {
      // In double: the difference of two large floats can overflow float.
      const double va = pa[c], vb = pb[c];
      if (!std::isfinite(va) || !std::isfinite(vb)) {
        nonfinite = true;
        continue;
      }
      const double e = std::fabs(va - vb);
      sum += e;
      sum_sq += e * e;
      ++finite_samples;
      pixel_err = std::max(pixel_err, e);
    }
    if (nonfinite) {
      pixel_err = kInf;
      ++r.nonfinite_pixels;
    }
    if (per_pixel) r.error[i] = static_cast<float>(pixel_err);
    if (pixel_err > threshold) ++r.over_threshold;
    if (pixel_err > worst) {
      worst = pixel_err;
      r.max_abs_x = static_cast<int>(i % static_cast<std::size_t>(width));
      r.max_abs_y = static_cast<int>(i / static_cast<std::size_t>(width));
    }
  }

  r.max_abs = std::max(worst, 0.0);
  if (finite_samples > 0) {
    const double mse = sum_sq / static_cast<double>(finite_samples);
    r.mae = sum / static_cast<double>(finite_samples);
    r.rmse = std::sqrt(mse);
    r.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : kInf;
  } else {
    r.psnr_db = kInf;
  }
  if (r.compared_pixels > 0)
    r.over_threshold_fraction = static_cast<double>(r.over_threshold) / static_cast<double>(r.compared_pixels);
  return r;
}

}  // namespace

DiffResult diff_images(const Image& a, const Image& b, const Coverage& cover_a, const Coverage& cover_b,
                       double threshold) {
  if (a.width != b.width || a.height != b.height)
    throw UsageError("images differ in size: A is " + size_text(a.width, a.height) + ", B is " +
                     size_text(b.width, b.height));
  const std::size_t n = pixel_count(a);
  if (a.rgb.size() != n || b.rgb.size() != n) throw UsageError("image buffer does not match its size");
  if (cover_a.size() != n || cover_b.size() != n)
    throw UsageError("coverage masks must be " + size_text(a.width, a.height) + " like the images");
  return diff_core(
      a.width, a.height, [&](std::size_t i) { return a.rgb[i]; }, [&](std::size_t i) { return b.rgb[i]; },
      [&](std::size_t i) { return cover_a[i] != 0; }, [&](std::size_t i) { return cover_b[i] != 0; }, threshold, true);
}

DiffResult diff_images(const PackedImage& a, const PackedImage& b, const Coverage* cover_a, const Coverage* cover_b,
                       double threshold, bool per_pixel) {
  if (a.info.width != b.info.width || a.info.height != b.info.height)
    throw UsageError("images differ in size: A is " + size_text(a.info.width, a.info.height) + ", B is " +
                     size_text(b.info.width, b.info.height));
  const std::size_t n = static_cast<std::size_t>(a.info.pixels());
  if ((cover_a && cover_a->size() != n) || (cover_b && cover_b->size() != n))
    throw UsageError("coverage masks must be " + size_text(a.info.width, a.info.height) + " like the images");
  const auto rgb_a = [&](std::size_t i) { return a.rgb(i); };
  const auto rgb_b = [&](std::size_t i) { return b.rgb(i); };
  const auto cov_a = [&](std::size_t i) { return cover_a ? (*cover_a)[i] != 0 : a.covered(i); };
  const auto cov_b = [&](std::size_t i) { return cover_b ? (*cover_b)[i] != 0 : b.covered(i); };
  return diff_core(a.info.width, a.info.height, rgb_a, rgb_b, cov_a, cov_b, threshold, per_pixel);
}

Coverage coverage_from_mask(const PackedImage& mask) {
  Coverage cover(static_cast<std::size_t>(mask.info.pixels()));
  for (std::size_t i = 0; i < cover.size(); ++i) {
    const glm::vec3 p = mask.rgb(i);
    cover[i] = std::max({p.r, p.g, p.b}) > 0.5f ? 1 : 0;
  }
  return cover;
}

std::uint64_t diff_memory_estimate(const DiffMemoryInputs& in) {
  const std::uint64_t px = in.a.pixels();
  std::uint64_t bytes = in.a.decoded_bytes() + in.b.decoded_bytes();
  std::uint64_t decoding = std::max(in.a.decoded_bytes(), in.b.decoded_bytes());  // the decoder's second buffer
  for (const ImageInfo* m : {in.mask_a, in.mask_b})
    if (m) {
      bytes += m->decoded_bytes() + m->pixels();  // the mask and its coverage
      decoding = std::max(decoding, m->decoded_bytes());
    }
  bytes += decoding;
  if (in.heatmap || in.side_by_side) {
    const std::uint64_t w = static_cast<std::uint64_t>(in.a.width) + 160, h = std::max<std::uint64_t>(in.a.height, 64);
    bytes += px * (sizeof(float) + sizeof(PixelState));  // per-pixel error and state
    bytes += w * h * sizeof(glm::vec3);                  // the heatmap
    bytes += w * h * 4;                                  // its 8-bit copy while writing
  }
  if (in.side_by_side) {
    const std::uint64_t w = 3 * static_cast<std::uint64_t>(in.a.width) + 200, h = std::max<std::uint64_t>(in.a.height, 64);
    bytes += 2 * px * sizeof(glm::vec3);   // A and B in float RGB
    bytes += w * h * (sizeof(glm::vec3) + 4);  // the strip and its 8-bit copy
  }
  return bytes;
}

bool diff_passes(const DiffResult& d, const DiffGates& gates) {
  if (gates.fail_above && d.max_abs > *gates.fail_above) return false;  // max_abs is +inf for NaN/Inf
  if (gates.fail_percent && d.over_threshold_fraction * 100.0 > *gates.fail_percent) return false;
  if (gates.max_mismatch && d.coverage_mismatch > *gates.max_mismatch) return false;
  return true;
}

double default_heatmap_scale(const DiffResult& diff) {
  float largest = 0.0f;
  for (float e : diff.error)
    if (std::isfinite(e)) largest = std::max(largest, e);
  return largest > 0.0f ? largest : 1.0 / 255.0;
}

glm::vec3 heat_color(double t) {
  struct Stop {
    double t;
    glm::vec3 color;
  };
  static const Stop kStops[] = {
      {0.00, {0.0f, 0.0f, 0.0f}},   {0.25, {0.0f, 0.0f, 0.6f}},  {0.50, {0.9f, 0.0f, 0.0f}},
      {0.75, {1.0f, 0.85f, 0.0f}},  {1.00, {1.0f, 1.0f, 1.0f}},
  };
  if (!(t < 1.0)) return kStops[4].color;  // NaN saturates too: never hide an error as black
  if (t <= 0.0) return kStops[0].color;
  int k = 1;
  while (t > kStops[k].t) ++k;
  const double f = (t - kStops[k - 1].t) / (kStops[k].t - kStops[k - 1].t);
  return kStops[k - 1].color + static_cast<float>(f) * (kStops[k].color - kStops[k - 1].color);
}

Image render_heatmap(const DiffResult& diff, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw UsageError("heatmap scale must be a finite number > 0");
  const int w = diff.width, h = diff.height;

  // Legend geometry: bar, tick marks, then labels, right of the image.
  constexpr int kGap = 8, kBarWidth = 12, kTickLength = 3, kLabelGap = 2, kRightMargin = 4;
  constexpr int kTicks = 5;  // 0, 1/4, 1/2, 3/4, 1 of the scale
  std::string labels[kTicks];
  int label_width = 0;
  for (int k = 0; k < kTicks; ++k) {
    labels[k] = tick_label(scale * k / (kTicks - 1));
    label_width = std::max(label_width, font::text_width(labels[k]));
  }
  const int canvas_h = std::max(h, 64);
  const int bar_x = w + kGap;
  const int tick_x = bar_x + kBarWidth + 1;
  const int label_x = tick_x + kTickLength + kLabelGap;
  const int canvas_w = label_x + label_width + kRightMargin;
  // Room above and below for half a glyph, so end labels are not clipped.
  const int bar_top = font::kGlyphHeight / 2 + 2;
  const int bar_bottom = canvas_h - 1 - bar_top;

  Image out;
  fill(out, canvas_w, canvas_h, kBackground);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x;
      glm::vec3 color = kUncoveredColor;
      if (diff.state[i] == PixelState::kMismatch)
        color = kMismatchColor;
      else if (diff.state[i] == PixelState::kCompared)
        color = heat_color(diff.error[i] / scale);  // +inf -> saturated
      out.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas_w) + x] = color;
    }

  // Colour bar: top is `scale`, bottom is 0, with a one-pixel outline.
  const double span = bar_bottom - bar_top;
  for (int y = bar_top; y <= bar_bottom; ++y) {
    const glm::vec3 color = heat_color((bar_bottom - y) / span);
    for (int x = bar_x; x < bar_x + kBarWidth; ++x) set_pixel(out, x, y, color);
  }
  for (int x = bar_x - 1; x <= bar_x + kBarWidth; ++x) {
    set_pixel(out, x, bar_top - 1, kLegendInk);
    set_pixel(out, x, bar_bottom + 1, kLegendInk);
  }
  for (int y = bar_top; y <= bar_bottom; ++y) {
    set_pixel(out, bar_x - 1, y, kLegendInk);
    set_pixel(out, bar_x + kBarWidth, y, kLegendInk);
  }
  for (int k = 0; k < kTicks; ++k) {
    const int y = bar_bottom - static_cast<int>(std::lround(span * k / (kTicks - 1)));
    for (int x = tick_x; x < tick_x + kTickLength; ++x) set_pixel(out, x, y, kLegendInk);
    font::draw_text(out.rgb, out.width, out.height, label_x, y - font::kGlyphHeight / 2, labels[k], kLegendInk);
  }
  return out;
}

Image side_by_side(const Image& a, const Image& b, const Image& heatmap) {
  constexpr int kGap = 4;
  Image out;
  fill(out, a.width + b.width + heatmap.width + 2 * kGap, std::max({a.height, b.height, heatmap.height}),
       kBackground);
  blit(out, a, 0, 0);
  blit(out, b, a.width + kGap, 0);
  blit(out, heatmap, a.width + kGap + b.width + kGap, 0);
  return out;
}

}  // namespace shadelab
