// Image comparison for `shadelab diff`: error metrics over the pixels both
// images cover, plus a false-colour heatmap and an A | B | heatmap strip.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "shadelab/image_io.h"

namespace shadelab {

// Default threshold: an error of more than one 8-bit step (1/255) counts; the
// epsilon keeps exactly one step, as read back from a PNG, below it.
inline constexpr double kDefaultDiffThreshold = 1.0 / 255.0 + 1e-6;

// Per pixel, row-major: 1 = covered.
using Coverage = std::vector<std::uint8_t>;

// Coverage from an explicit mask image: covered where its largest channel > 0.5.
Coverage coverage_from_mask(const Image& mask);
// The coverage an image carries itself: its alpha (alpha > 0) if it has one,
// else every pixel.
Coverage coverage_of(const Image& image);

enum class PixelState : std::uint8_t {
  kCompared,   // covered in both
  kMismatch,   // covered in exactly one
  kUncovered,  // covered in neither
};

struct DiffResult {
  int width = 0;
  int height = 0;
  std::uint64_t compared_pixels = 0;
  std::uint64_t coverage_mismatch = 0;
  // RMSE, MAE and PSNR are over the finite channel errors of compared pixels;
  // a pixel with NaN/Inf in either image is counted in `nonfinite_pixels`,
  // scores max_abs = +inf and is always over the threshold.
  double rmse = 0.0;
  double mae = 0.0;
  double max_abs = 0.0;  // largest channel abs error; +inf if any sample is NaN/Inf
  int max_abs_x = -1;    // first pixel with that error; -1 if nothing was compared
  int max_abs_y = -1;
  double psnr_db = 0.0;  // peak 1.0; +infinity when the finite errors are all 0
  double threshold = kDefaultDiffThreshold;
  std::uint64_t over_threshold = 0;     // compared pixels whose largest channel error > threshold
  double over_threshold_fraction = 0.0;  // over_threshold / compared_pixels (0 if none compared)
  std::uint64_t nonfinite_pixels = 0;

  std::vector<float> error;         // per pixel: largest channel abs error (+inf for NaN/Inf); 0 if not compared
  std::vector<PixelState> state;    // per pixel
};

// Compares `a` and `b` over the pixels both `cover_a` and `cover_b` cover.
// Throws UsageError, naming both sizes, if the images or masks differ in size.
DiffResult diff_images(const Image& a, const Image& b, const Coverage& cover_a, const Coverage& cover_b,
                       double threshold = kDefaultDiffThreshold);

// The pass/fail gates of `shadelab diff` (--fail, --fail-percent,
// --max-mismatch); a gate that is not set always passes.
struct DiffGates {
  std::optional<double> fail_above;            // any compared channel error > this fails (NaN/Inf always do)
  std::optional<double> fail_percent;          // more than this percentage of compared pixels over the threshold fails
  std::optional<std::uint64_t> max_mismatch;   // more pixels than this covered in only one image fails
};
bool diff_passes(const DiffResult& diff, const DiffGates& gates);
// The same straight from images as stored (`shadelab diff`): no float copies.
// A null cover means the image's own alpha, or every pixel. Without
// `per_pixel` the result's error and state stay empty (only the heatmap and
// the side-by-side strip need them), so the working set is the two images.
DiffResult diff_images(const PackedImage& a, const PackedImage& b, const Coverage* cover_a, const Coverage* cover_b,
                       double threshold, bool per_pixel);
// Coverage from a mask image as stored: covered where its largest channel > 0.5.
Coverage coverage_from_mask(const PackedImage& mask);

// What `shadelab diff` holds at its peak, in bytes, from the headers alone:
// both images as decoded plus the decoder's buffer of the larger one (stb
// inflates into a buffer as large as the image, then unfilters into
// another), the masks and their coverage, and with a heatmap or a
// side-by-side strip the per-pixel errors and those images in float RGB.
struct DiffMemoryInputs {
  ImageInfo a, b;
  const ImageInfo* mask_a = nullptr;
  const ImageInfo* mask_b = nullptr;
  bool heatmap = false, side_by_side = false;
};
std::uint64_t diff_memory_estimate(const DiffMemoryInputs& in);

// The heatmap scale used when none is given: the largest finite error, or
// 1/255 when there is none above 0.
double default_heatmap_scale(const DiffResult& diff);

// The heatmap colour ramp, t in [0,1] (clamped): black, dark blue, red,
// yellow, white.
glm::vec3 heat_color(double t);

// Colours for pixels that were not compared.
inline constexpr glm::vec3 kMismatchColor{1.0f, 0.0f, 1.0f};   // covered in one image only: magenta
inline constexpr glm::vec3 kUncoveredColor{0.3f, 0.3f, 0.3f};  // covered in neither: dark grey

// False-colour map of `diff.error` (errors >= scale saturate at white) with a
// colour bar at the right: ticks at 0, 1/4 .. 1 of `scale`, labelled. The
// image is the diff's size plus the legend, and at least 64 pixels tall.
// Throws UsageError if scale is not finite and > 0.
Image render_heatmap(const DiffResult& diff, double scale);

// A | B | heatmap side by side, top-aligned, on a near-black background.
Image side_by_side(const Image& a, const Image& b, const Image& heatmap);

}  // namespace shadelab
