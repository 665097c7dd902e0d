// shadelab.diff / heatmap: `shadelab diff` on Frames, numpy arrays or image
// files, with the CLI's metrics, gates and heatmap.
#include <cmath>
#include <cstring>
#include <optional>

#include <pybind11/stl.h>

#include "bindings.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace shadelab::python {
namespace {

struct Input {
  Image image;
  Coverage coverage;  // what the image says it covers (a Frame's coverage, a PNG's alpha, or everything)
  std::string name;
};

bool is_path(const py::handle& obj) {
  return py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__");
}

std::string fspath(const py::handle& obj) {
  return py::module_::import("os").attr("fspath")(obj).cast<std::string>();
}

// H x W (grey), H x W x 3 or H x W x 4 (alpha > 0 = covered); floats as they
// are, 8- and 16-bit integers scaled as a PNG of that depth is read.
Input from_array(const py::array& raw, const std::string& name) {
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'u' && kind != 'i' && kind != 'b')
    throw UsageError(name + " must be a numeric image array, got dtype " + py::str(raw.dtype()).cast<std::string>());
  const py::ssize_t channels = raw.ndim() == 2 ? 1 : raw.ndim() == 3 ? raw.shape(2) : 0;
  if (channels != 1 && channels != 3 && channels != 4)
    throw UsageError(name + " must have shape (H, W), (H, W, 3) or (H, W, 4), got ndim " + std::to_string(raw.ndim()));
  if (raw.shape(0) < 1 || raw.shape(1) < 1) throw UsageError(name + " is empty");
  float scale = 1.0f;
  if (raw.dtype().is(py::dtype::of<std::uint8_t>())) scale = 1.0f / 255.0f;
  else if (raw.dtype().is(py::dtype::of<std::uint16_t>())) scale = 1.0f / 65535.0f;
  else if (kind != 'f' && kind != 'b') throw UsageError(name + ": integer images must be uint8 or uint16");
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(raw);
  Input in;
  in.name = name;
  in.image.height = static_cast<int>(a.shape(0));
  in.image.width = static_cast<int>(a.shape(1));
  const std::size_t n = static_cast<std::size_t>(in.image.width) * static_cast<std::size_t>(in.image.height);
  in.image.rgb.resize(n);
  const float* d = a.data();
  const auto c = static_cast<std::size_t>(channels);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) in.image.rgb[i][k] = d[i * c + (c == 1 ? 0 : static_cast<std::size_t>(k))] * scale;
  if (c == 4) {
    in.image.has_alpha = true;
    in.image.alpha_mask.resize(n);
    for (std::size_t i = 0; i < n; ++i) in.image.alpha_mask[i] = d[i * 4 + 3] > 0.0f ? 1 : 0;
  }
  in.coverage = coverage_of(in.image);
  return in;
}

Input read_input(const py::handle& obj, const char* name) {
  if (py::isinstance<PyFrame>(obj)) {
    const Frame& f = obj.cast<const PyFrame&>().frame;
    Input in;
    in.name = name;
    in.image.width = f.width;
    in.image.height = f.height;
    in.image.rgb = f.color;
    in.coverage = f.coverage;
    return in;
  }
  if (is_path(obj)) {
    Input in;
    in.name = fspath(obj);
    in.image = read_image(in.name);
    in.coverage = coverage_of(in.image);
    return in;
  }
  return from_array(py::array::ensure(obj), name);
}

// A mask: a Frame's coverage, a bool array, or an image (file or array)
// covered where its largest channel > 0.5, as --mask-a / --mask-b.
Coverage read_mask(const py::handle& obj, const char* name, const Input& for_image) {
  Coverage c;
  int w = 0, h = 0;
  std::string what = name;
  if (py::isinstance<PyFrame>(obj)) {
    const Frame& f = obj.cast<const PyFrame&>().frame;
    c = f.coverage, w = f.width, h = f.height;
  } else if (!is_path(obj) && py::array::ensure(obj).dtype().kind() == 'b' && py::array::ensure(obj).ndim() == 2) {
    const py::array raw = py::array::ensure(obj);
    const auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(raw);
    h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
    c.resize(static_cast<std::size_t>(a.size()));
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = a.data()[i] ? 1 : 0;
  } else {
    Image mask;
    if (is_path(obj)) {
      what += " " + fspath(obj);
      mask = read_image(fspath(obj));
    } else {
      mask = from_array(py::array::ensure(obj), name).image;
    }
    c = coverage_from_mask(mask), w = mask.width, h = mask.height;
  }
  if (w != for_image.image.width || h != for_image.image.height)
    throw UsageError(what + " is " + std::to_string(w) + "x" + std::to_string(h) + " but the image is " +
                     std::to_string(for_image.image.width) + "x" + std::to_string(for_image.image.height));
  return c;
}

struct Compared {
  Input a, b;
  DiffResult result;
};

Compared compare(const py::handle& a_obj, const py::handle& b_obj, const py::handle& mask_a, const py::handle& mask_b,
                 double threshold) {
  if (!(std::isfinite(threshold) && threshold >= 0.0)) throw UsageError("threshold must be a finite number >= 0");
  Compared c{read_input(a_obj, "a"), read_input(b_obj, "b"), {}};
  if (c.a.image.width != c.b.image.width || c.a.image.height != c.b.image.height)
    throw UsageError("images differ in size: " + c.a.name + " is " + std::to_string(c.a.image.width) + "x" +
                     std::to_string(c.a.image.height) + ", " + c.b.name + " is " + std::to_string(c.b.image.width) +
                     "x" + std::to_string(c.b.image.height));
  if (!mask_a.is_none()) c.a.coverage = read_mask(mask_a, "mask_a", c.a);
  if (!mask_b.is_none()) c.b.coverage = read_mask(mask_b, "mask_b", c.b);
  py::gil_scoped_release release;
  c.result = diff_images(c.a.image, c.b.image, c.a.coverage, c.b.coverage, threshold);
  return c;
}

// As `diff --json`, except that infinities are floats (JSON needs the string
// "inf") and NaN is None (JSON's null).
py::object number(double v) { return std::isnan(v) ? py::object(py::none()) : py::object(py::float_(v)); }

py::array to_numpy(const Image& img) {
  py::array_t<float> out({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width), py::ssize_t{3}});
  std::memcpy(out.mutable_data(), img.rgb.data(), img.rgb.size() * sizeof(glm::vec3));
  return out;
}

}  // namespace

void bind_diff(py::module_& m) {
  m.def(
      "diff",
      [](const py::object& a, const py::object& b, const py::object& mask_a, const py::object& mask_b,
         double threshold, std::optional<double> fail, std::optional<double> fail_percent,
         std::optional<std::int64_t> max_mismatch) {
        DiffGates gates;
        if (fail && !(std::isfinite(*fail) && *fail >= 0.0)) throw UsageError("fail must be >= 0");
        if (fail_percent && !(*fail_percent >= 0.0 && *fail_percent <= 100.0))
          throw UsageError("fail_percent must be in [0, 100]");
        if (max_mismatch && *max_mismatch < 0) throw UsageError("max_mismatch must be a whole number >= 0");
        gates.fail_above = fail;
        gates.fail_percent = fail_percent;
        if (max_mismatch) gates.max_mismatch = static_cast<std::uint64_t>(*max_mismatch);
        const Compared c = compare(a, b, mask_a, mask_b, threshold);
        const DiffResult& d = c.result;
        py::dict j;
        j["width"] = d.width;
        j["height"] = d.height;
        j["compared_pixels"] = d.compared_pixels;
        j["coverage_mismatch"] = d.coverage_mismatch;
        j["rmse"] = number(d.rmse);
        j["mae"] = number(d.mae);
        j["max_abs"] = number(d.max_abs);
        j["max_abs_x"] = d.max_abs_x;
        j["max_abs_y"] = d.max_abs_y;
        j["psnr_db"] = number(d.psnr_db);
        j["threshold"] = d.threshold;
        j["over_threshold"] = d.over_threshold;
        j["over_threshold_fraction"] = d.over_threshold_fraction;
        j["nonfinite_pixels"] = d.nonfinite_pixels;
        // As `diff --json`: without a gate there is no verdict (None).
        const bool gated = gates.fail_above || gates.fail_percent || gates.max_mismatch;
        if (gated)
          j["pass"] = diff_passes(d, gates);
        else
          j["pass"] = py::none();
        return j;
      },
      py::arg("a"), py::arg("b"), py::kw_only(), py::arg("mask_a") = py::none(), py::arg("mask_b") = py::none(),
      py::arg("threshold") = kDefaultDiffThreshold, py::arg("fail") = py::none(), py::arg("fail_percent") = py::none(),
      py::arg("max_mismatch") = py::none(),
      "Compares two images over the pixels both cover, as `shadelab diff --json`: returns a dict with its keys "
      "(rmse, mae, max_abs, psnr_db, over_threshold, coverage_mismatch, ..., pass). a and b: Frames (their "
      "coverage), numpy arrays (H x W [x 3|4]; uint8/uint16 scaled as a PNG; alpha > 0 = covered) or PNG/PFM "
      "paths. mask_a / mask_b: a Frame, a bool array, or a mask image (covered where > 0.5). Gates as --fail, "
      "--fail-percent, --max-mismatch set 'pass'.");
  m.def(
      "heatmap",
      [](const py::object& a, const py::object& b, const py::object& mask_a, const py::object& mask_b,
         double threshold, std::optional<double> scale, bool side_by_side_strip) {
        if (scale && !(std::isfinite(*scale) && *scale > 0.0)) throw UsageError("scale must be a finite number > 0");
        const Compared c = compare(a, b, mask_a, mask_b, threshold);
        Image img;
        {
          py::gil_scoped_release release;
          img = render_heatmap(c.result, scale ? *scale : default_heatmap_scale(c.result));
          if (side_by_side_strip) img = side_by_side(c.a.image, c.b.image, img);
        }
        return to_numpy(img);
      },
      py::arg("a"), py::arg("b"), py::kw_only(), py::arg("mask_a") = py::none(), py::arg("mask_b") = py::none(),
      py::arg("threshold") = kDefaultDiffThreshold, py::arg("scale") = py::none(), py::arg("side_by_side") = false,
      "The false-colour error map of `diff --heatmap` (with its colour bar), or with side_by_side=True the A | B | "
      "heatmap strip of --side-by-side, as an H x W x 3 float32 array.");
  m.def(
      "write_image",
      [](const std::string& path, const py::object& array) {
        const Input in = from_array(py::array::ensure(array), "image");
        py::gil_scoped_release release;
        write_color(path, in.image.width, in.image.height, in.image.rgb);
      },
      py::arg("path"), py::arg("image"),
      "Writes an H x W x 3 array as .png, .pfm or .hdr (by extension), with the CLI's writers.");
  m.def(
      "read_image",
      [](const std::string& path) {
        Image img;
        {
          py::gil_scoped_release release;
          img = read_image(path);
        }
        return to_numpy(img);
      },
      py::arg("path"), "Reads a .png or .pfm as an H x W x 3 float32 array (row 0 = top), as `diff` reads it.");
}

}  // namespace shadelab::python
