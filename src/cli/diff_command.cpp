// `shadelab diff A B`: compare two images, print metrics, gate on them.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/limit_flags.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace shadelab::cli {
namespace {

// This command's own exit codes: a scripted comparison only needs to tell
// "differs" from "could not compare", so every error is 2.
constexpr const char* kDiffExitCodes =
    "Without a gate (--fail, --fail-percent, --max-mismatch) nothing is judged: \"pass\" is null in --json, \"none\" in text, "
    "and the exit status is 0.\n"
    "Sizes and the memory needed are checked from the file headers before decoding (--max-size, --max-memory-mb, as render).\n"
    "Exit codes: 0 pass (or no gate), 1 fail (a --fail, --fail-percent or --max-mismatch gate was exceeded), "
    "2 usage, input or output error (missing or unreadable file, size mismatch).\n"
    "Infinite values (psnr_db of identical images, max_abs with NaN/Inf samples) print as inf; "
    "in --json they are the string \"inf\".";

struct DiffArgs {
  std::string a_path, b_path;
  std::string mask_a, mask_b;
  double threshold = kDefaultDiffThreshold;
  std::optional<double> fail_above;
  std::optional<double> fail_percent;
  std::optional<std::int64_t> max_mismatch;  // signed, so CLI11 hands "-1" to our check instead of wrapping it
  bool json = false;
  std::string heatmap_path, side_by_side_path;
  std::optional<double> scale;
  LimitFlags limit_text;  // --max-size, --max-memory-mb, as render
};

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

// An output must not replace one of the inputs (`--heatmap a.png` for
// `diff a.png b.png` would destroy a), and its type is checked before the
// (possibly large) images are read.
void check_output(const std::string& out, const char* flag, const DiffArgs& args) {
  if (out.empty()) return;
  namespace fs = std::filesystem;
  std::string ext = fs::path(out).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".pfm" && ext != ".hdr")
    throw UsageError(std::string(flag) + " " + out + ": unsupported image type '" + ext + "' (supported: .png, .pfm, .hdr)");
  for (const std::string* in : {&args.a_path, &args.b_path, &args.mask_a, &args.mask_b}) {
    std::error_code ec;
    if (!in->empty() && (out == *in || (fs::exists(out, ec) && fs::equivalent(out, *in, ec))))
      throw UsageError(std::string(flag) + " " + out + " is the input " + *in + "; refusing to overwrite an input");
  }
}

void validate(const DiffArgs& args) {
  check_output(args.heatmap_path, "--heatmap", args);
  check_output(args.side_by_side_path, "--side-by-side", args);
  if (!args.heatmap_path.empty() && args.heatmap_path == args.side_by_side_path)
    throw UsageError("--heatmap and --side-by-side are both " + args.heatmap_path);
  require(std::isfinite(args.threshold) && args.threshold >= 0.0, "--threshold must be a finite number >= 0");
  if (args.fail_above) require(std::isfinite(*args.fail_above) && *args.fail_above >= 0.0, "--fail must be >= 0");
  if (args.fail_percent)
    require(*args.fail_percent >= 0.0 && *args.fail_percent <= 100.0, "--fail-percent must be in [0, 100]");
  if (args.scale) require(std::isfinite(*args.scale) && *args.scale > 0.0, "--scale must be a finite number > 0");
}

std::string size_text(const ImageInfo& i) { return std::to_string(i.width) + "x" + std::to_string(i.height); }

// An explicit mask's coverage (the mask is read, reduced and freed), or
// nullopt: the image's own alpha, or every pixel.
std::optional<Coverage> load_mask(const std::string& mask_path) {
  if (mask_path.empty()) return std::nullopt;
  return coverage_from_mask(read_packed_image(mask_path));
}

std::optional<ImageInfo> mask_info(const std::string& mask_path, const ImageInfo& image, const char* which) {
  if (mask_path.empty()) return std::nullopt;
  const ImageInfo mask = read_image_info(mask_path);
  if (mask.width != image.width || mask.height != image.height)
    throw UsageError(std::string("--mask-") + which + " " + mask_path + " is " + size_text(mask) + " but the image is " + size_text(image));
  return mask;
}

// Sizes and memory from the headers alone, before anything is decoded: a
// few-hundred-KB PNG can declare 12000x12000 (a decompression bomb).
void check_inputs(const DiffArgs& args, const Limits& limits) {
  const ImageInfo a = read_image_info(args.a_path);
  const ImageInfo b = read_image_info(args.b_path);
  if (a.width != b.width || a.height != b.height)
    throw UsageError("images differ in size: " + args.a_path + " is " + size_text(a) + ", " + args.b_path + " is " + size_text(b));
  if (a.width > limits.max_image_side || a.height > limits.max_image_side)
    throw UsageError(args.a_path + " and " + args.b_path + " are " + size_text(a) + ", over the limit of " +
                     std::to_string(limits.max_image_side) + " pixels per side (raise it with --max-size)");
  const std::optional<ImageInfo> ma = mask_info(args.mask_a, a, "a"), mb = mask_info(args.mask_b, a, "b");
  DiffMemoryInputs m{a, b, ma ? &*ma : nullptr, mb ? &*mb : nullptr, !args.heatmap_path.empty(), !args.side_by_side_path.empty()};
  const std::uint64_t need = diff_memory_estimate(m);
  if (need > limits.max_memory_bytes)
    throw UsageError("comparing two " + size_text(a) + " images" + (m.heatmap || m.side_by_side ? " with a heatmap" : "") +
                     " needs about " + std::to_string(need >> 20) + " MiB (decoded " + std::to_string(a.decoded_bytes() >> 20) +
                     " + " + std::to_string(b.decoded_bytes() >> 20) + " MiB, and the decoder's buffer); the limit is " +
                     std::to_string(limits.max_memory_bytes >> 20) + " MiB (raise it with --max-memory-mb)");
}

bool has_gate(const DiffArgs& args) { return args.fail_above || args.fail_percent || args.max_mismatch; }

bool passes(const DiffResult& d, const DiffArgs& args) {
  DiffGates gates;
  gates.fail_above = args.fail_above;
  gates.fail_percent = args.fail_percent;
  if (args.max_mismatch) gates.max_mismatch = static_cast<std::uint64_t>(*args.max_mismatch);
  return diff_passes(d, gates);
}

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// JSON has no infinity: write it as the string "inf" (float("inf") parses it).
nlohmann::json number_json(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return nullptr;
  return v;
}

// `pass` is null (JSON) or "none" (text) when no gate was given: nothing was
// asked, so nothing passed or failed (the exit status is 0).
void print_report(const DiffResult& d, std::optional<bool> pass, bool json) {
  if (json) {
    nlohmann::json j = {
        {"width", d.width},
        {"height", d.height},
        {"compared_pixels", d.compared_pixels},
        {"coverage_mismatch", d.coverage_mismatch},
        {"rmse", number_json(d.rmse)},
        {"mae", number_json(d.mae)},
        {"max_abs", number_json(d.max_abs)},
        {"max_abs_x", d.max_abs_x},
        {"max_abs_y", d.max_abs_y},
        {"psnr_db", number_json(d.psnr_db)},
        {"threshold", d.threshold},
        {"over_threshold", d.over_threshold},
        {"over_threshold_fraction", d.over_threshold_fraction},
        {"nonfinite_pixels", d.nonfinite_pixels},
        {"pass", pass ? nlohmann::json(*pass) : nlohmann::json(nullptr)},
    };
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << "width: " << d.width << "\n"
            << "height: " << d.height << "\n"
            << "compared_pixels: " << d.compared_pixels << "\n"
            << "coverage_mismatch: " << d.coverage_mismatch << "\n"
            << "rmse: " << number_text(d.rmse) << "\n"
            << "mae: " << number_text(d.mae) << "\n"
            << "max_abs: " << number_text(d.max_abs) << "\n"
            << "max_abs_x: " << d.max_abs_x << "\n"
            << "max_abs_y: " << d.max_abs_y << "\n"
            << "psnr_db: " << number_text(d.psnr_db) << "\n"
            << "threshold: " << number_text(d.threshold) << "\n"
            << "over_threshold: " << d.over_threshold << "\n"
            << "over_threshold_fraction: " << number_text(d.over_threshold_fraction) << "\n"
            << "nonfinite_pixels: " << d.nonfinite_pixels << "\n"
            << "pass: " << (!pass ? "none (no gate given)" : *pass ? "true" : "false") << "\n";
}

void write_image(const std::string& path, const Image& img) { write_color(path, img.width, img.height, img.rgb); }

int run_diff(const DiffArgs& args) {
  validate(args);
  Limits limits;
  apply_limit_flags(args.limit_text, limits);
  check_inputs(args, limits);
  // The images stay as decoded (8-bit samples for an 8-bit PNG); per-pixel
  // errors are kept only for the pictures that draw them.
  const std::optional<Coverage> cover_a = load_mask(args.mask_a), cover_b = load_mask(args.mask_b);
  const PackedImage a = read_packed_image(args.a_path);
  const PackedImage b = read_packed_image(args.b_path);
  const bool pictures = !args.heatmap_path.empty() || !args.side_by_side_path.empty();
  const DiffResult d = diff_images(a, b, cover_a ? &*cover_a : nullptr, cover_b ? &*cover_b : nullptr, args.threshold, pictures);

  if (pictures) {
    const Image heat = render_heatmap(d, args.scale ? *args.scale : default_heatmap_scale(d));
    if (!args.heatmap_path.empty()) write_image(args.heatmap_path, heat);
    if (!args.side_by_side_path.empty()) write_image(args.side_by_side_path, side_by_side(unpack_image(a), unpack_image(b), heat));
  }
  const std::optional<bool> pass = has_gate(args) ? std::optional<bool>(passes(d, args)) : std::nullopt;
  print_report(d, pass, args.json);
  return pass.value_or(true) ? kExitOk : kExitFailure;
}

}  // namespace

void add_diff_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* cmd = app.add_subcommand("diff", "Compare two images (PNG or PFM): error metrics, heatmap, pass/fail gates");
  cmd->footer(kDiffExitCodes);
  cmd->add_option("A", args->a_path, "First image (.png or .pfm)")->required();
  cmd->add_option("B", args->b_path, "Second image, same size")->required();
  cmd->add_option("--mask-a", args->mask_a, "Coverage mask PNG for A (covered where > 0.5); default: A's alpha, or all");
  cmd->add_option("--mask-b", args->mask_b, "Coverage mask PNG for B (covered where > 0.5); default: B's alpha, or all");
  cmd->add_option("--threshold", args->threshold,
                  "A pixel is over the threshold if its largest channel error exceeds T (default 1/255 + 1e-6)");
  cmd->add_option("--fail", args->fail_above, "Fail if any compared pixel has a channel error > T");
  cmd->add_option("--fail-percent", args->fail_percent,
                  "Fail if more than P percent of compared pixels are over --threshold");
  cmd->add_option("--max-mismatch", args->max_mismatch, "Fail if more than N pixels are covered in only one image")
      ->check([](const std::string& v) -> std::string {  // CLI11 would wrap "-1" to 2^64-1: no gate at all
        return v.empty() || v.find_first_not_of("0123456789") != std::string::npos ? "must be a whole number >= 0, got " + v
                                                                                   : "";
      });
  cmd->add_flag("--json", args->json, "Print one JSON object instead of text lines");
  cmd->add_option("--heatmap", args->heatmap_path, "Write a false-colour error map with a colour bar (.png/.pfm/.hdr)");
  cmd->add_option("--side-by-side", args->side_by_side_path, "Write A | B | heatmap as one image");
  cmd->add_option("--scale", args->scale, "Error shown as white in the heatmap (default: the largest finite error)");
  add_limit_flags(*cmd, args->limit_text, LimitSet::images);

  cmd->callback([args, &exit_code]() {
    // Any error is 2 for this command (guarded maps input/output errors to 3/4
    // and other exceptions to 1, which would read as "images differ").
    bool finished = false;
    const int rc = guarded([&]() {
      const int result = run_diff(*args);
      finished = true;
      return result;
    });
    exit_code = finished ? rc : kExitUsage;
  });
}

}  // namespace shadelab::cli
