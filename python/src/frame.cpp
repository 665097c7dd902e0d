// shadelab.Frame: color, depth and coverage as numpy views (row 0 = top),
// the renderer's statistics, and the CLI's image writers.
#include <cctype>
#include <filesystem>

#include "bindings.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace shadelab::python {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// to_png writes a PNG whatever the name says would be a surprise; so would
// a PNG named .pfm.
void require_extension(const std::string& path, const char* method, const char* ext) {
  if (lower_extension(path) == ext) return;
  std::string format = ext + 1;
  for (char& c : format) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  throw UsageError(std::string(method) + " writes " + format + "; the file name must end in " + ext + ", got " + path);
}

}  // namespace

void bind_frame(py::module_& m) {
  py::class_<PyFrame>(m, "Frame",
                      "One rendered image: .color (H x W x 3 float32, linear RGB, row 0 = top), .depth (H x W "
                      "float32 window depth, 1.0 where uncovered), .coverage (H x W bool), .stats. The arrays are "
                      "read-only views into the frame (copy() them to modify).")
      .def_property_readonly("width", [](const PyFrame& f) { return f.frame.width; })
      .def_property_readonly("height", [](const PyFrame& f) { return f.frame.height; })
      .def_property_readonly("shape", [](const PyFrame& f) { return py::make_tuple(f.frame.height, f.frame.width); })
      .def_property_readonly(
          "color",
          [](py::object self) {
            const Frame& f = self.cast<const PyFrame&>().frame;
            const auto w = static_cast<py::ssize_t>(f.width), h = static_cast<py::ssize_t>(f.height);
            constexpr py::ssize_t px = sizeof(glm::vec3), ch = sizeof(float);
            static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 must be three packed floats");
            py::array a(py::dtype::of<float>(), {h, w, py::ssize_t{3}}, {w * px, px, ch}, f.color.data(), self);
            a.attr("flags").attr("writeable") = false;
            return a;
          },
          "H x W x 3 float32, linear RGB in [0, 1], row 0 = the top of the image")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const Frame& f = self.cast<const PyFrame&>().frame;
            return readonly_view(f.depth.data(), static_cast<std::size_t>(f.height), static_cast<std::size_t>(f.width),
                                 self);
          },
          "H x W float32 window depth in [0, 1] (as render --depth); 1.0 where nothing was drawn")
      .def_property_readonly(
          "coverage",
          [](py::object self) {
            const Frame& f = self.cast<const PyFrame&>().frame;
            const auto w = static_cast<py::ssize_t>(f.width), h = static_cast<py::ssize_t>(f.height);
            // The frame stores 0/1 bytes, which is exactly numpy's bool.
            py::array a(py::dtype("bool"), {h, w}, {w, py::ssize_t{1}}, f.coverage.data(), self);
            a.attr("flags").attr("writeable") = false;
            return a;
          },
          "H x W bool: True where a surface was drawn")
      .def_property_readonly(
          "primitive",
          [](py::object self) -> py::object {
            const Frame& f = self.cast<const PyFrame&>().frame;
            if (f.primitive.empty()) return py::none();
            return readonly_view(f.primitive.data(), static_cast<std::size_t>(f.height),
                                 static_cast<std::size_t>(f.width), self);
          },
          "H x W uint32: index of the front-most triangle of the mesh (0xffffffff = background), or None unless "
          "render(..., outputs=(\"primitive\",))")
      .def_property_readonly(
          "normal",
          [](py::object self) -> py::object {
            const Frame& f = self.cast<const PyFrame&>().frame;
            if (f.normal.empty()) return py::none();
            const auto w = static_cast<py::ssize_t>(f.width), h = static_cast<py::ssize_t>(f.height);
            constexpr py::ssize_t px = sizeof(glm::vec3), ch = sizeof(float);
            py::array a(py::dtype::of<float>(), {h, w, py::ssize_t{3}}, {w * px, px, ch}, f.normal.data(), self);
            a.attr("flags").attr("writeable") = false;
            return a;
          },
          "H x W x 3 float32: the unit world-space normal the shading mode used (0 for background and mask), or "
          "None unless render(..., outputs=(\"normal\",))")
      .def_property_readonly("stats", [](const PyFrame& f) { return f.stats; },
                             "dict with the keys of `shadelab render --frames` JSON for this one frame (None for "
                             "render_exact, as --shape has no rasterizer statistics)")
      .def(
          "to_png",
          [](const PyFrame& f, const std::string& path, bool alpha) {
            require_extension(path, "to_png", ".png");
            py::gil_scoped_release release;
            if (alpha) write_png_rgba_coverage(path, f.frame);
            else write_color(path, f.frame.width, f.frame.height, f.frame.color);
          },
          py::arg("path"), py::arg("alpha") = false,
          "Writes the color as an 8-bit PNG, round(clamp(v, 0, 1) * 255), as `render -o x.png`; alpha=True adds the "
          "coverage as alpha (the golden-image form, which `diff` reads as coverage).")
      .def(
          "to_pfm",
          [](const PyFrame& f, const std::string& path) {
            require_extension(path, "to_pfm", ".pfm");
            py::gil_scoped_release release;
            write_color(path, f.frame.width, f.frame.height, f.frame.color);
          },
          py::arg("path"), "Writes the color as a float PFM (little-endian, bottom row first), as `render -o x.pfm`.")
      .def(
          "depth_to_pfm",
          [](const PyFrame& f, const std::string& path) {
            require_extension(path, "depth_to_pfm", ".pfm");
            py::gil_scoped_release release;
            write_depth_pfm(path, f.frame);
          },
          py::arg("path"), "Writes the depth as a one-channel PFM, as `render --depth`.")
      .def(
          "coverage_to_png",
          [](const PyFrame& f, const std::string& path) {
            require_extension(path, "coverage_to_png", ".png");
            py::gil_scoped_release release;
            write_coverage_png(path, f.frame);
          },
          py::arg("path"), "Writes the coverage as a grey PNG (255 = covered), as `render --coverage`.")
      .def("_repr_png_",
           [](const PyFrame& f) {
             const std::vector<std::uint8_t> png = encode_png(f.frame.width, f.frame.height, f.frame.color);
             return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
           })
      .def("__repr__", [](const PyFrame& f) {
        return "<shadelab.Frame " + std::to_string(f.frame.width) + "x" + std::to_string(f.frame.height) + " " +
               f.mode + ", " + std::to_string(f.triangles) + " triangles>";
      });
}

}  // namespace shadelab::python
