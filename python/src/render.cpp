// shadelab.render / render_exact: scene-file text (or a scene file) -> the
// CLI's SceneSpec -> resolve_scene -> Renderer / render_analytic, exactly
// the steps of `shadelab render`, so the images are bit-identical.
#include <optional>

#include <pybind11/stl.h>

#include "bindings.h"
#include "pipeline/build_info.h"
#include "shadelab/analytic.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/scene_file.h"

namespace shadelab::python {
namespace {

// The scene: the file at `path` read as the CLI reads it (its messages, with
// lines) when `text` is None; else `text`, scene-file JSON the Python layer
// made from a dict (and the file's keys, when `path` is set too, so relative
// model paths stay relative to the file). Lines of generated text mean
// nothing to the caller, so those messages name `label` and no line.
SceneSpec read_spec(const std::optional<std::string>& path, const std::optional<std::string>& text,
                    const std::string& label) {
  if (!text) {
    if (!path) return SceneSpec{};
    return parse_scene_json(*path);
  }
  const std::string origin = path ? *path : label;
  try {
    return parse_scene_json_text(*text, origin);
  } catch (const InputError& e) {
    std::string what = e.what();
    const std::string prefix = e.line() > 0 ? origin + ":" + std::to_string(e.line()) + ": " : origin + ": ";
    if (what.compare(0, prefix.size(), prefix) == 0) what = what.substr(prefix.size());
    throw py::value_error(label + ": " + what);
  }
}

RenderSettings base_settings(int threads) {
  if (threads < 0 || threads > kMaxThreads)
    throw UsageError("threads must be in [0, " + std::to_string(kMaxThreads) + "], got " + std::to_string(threads) +
                     " (0 = all cores)");
  RenderSettings base;  // tile size, interpolation and renormalization as the CLI's defaults
  base.threads = threads;
  return base;
}

// The keys of `render --frames N` JSON, for this one frame (N = 1: the
// median, min and max are the frame's own time).
py::dict stats_dict(const ResolvedScene& rs, const RenderStats& st) {
  py::dict d;
  d["mode"] = shading_name(rs.settings.shading);
  d["lighting"] = rs.settings.lighting;
  d["triangles"] = rs.scene.mesh.triangle_count();
  d["width"] = rs.settings.width;
  d["height"] = rs.settings.height;
  d["frames"] = 1;
  d["ms_median"] = st.ms_total;
  d["ms_min"] = st.ms_total;
  d["ms_max"] = st.ms_total;
  d["threads"] = st.threads;
  d["ms_vertex"] = st.ms_vertex;
  d["ms_setup"] = st.ms_setup;
  d["ms_raster"] = st.ms_raster;
  d["ms_shade"] = st.ms_shade;
  d["pixels_shaded"] = st.pixels_shaded;
  d["fragments"] = st.fragments;
  d["isa"] = build_info::isa_summary();  // the kernel variant that ran (SHADELAB_ISA)
  return d;
}

PyFrame render_mesh(const std::optional<std::string>& path, const std::optional<std::string>& text,
                    const std::string& label, const PyMesh* mesh, int threads,
                    const std::vector<std::string>& outputs) {
  const SceneSpec spec = read_spec(path, text, label);
  RenderSettings::Outputs wanted;
  for (const std::string& o : outputs) {
    if (o == "primitive") wanted.primitive = true;
    else if (o == "normal") wanted.normal = true;
    else throw py::value_error("outputs: unknown per-pixel output '" + o + "' (known: primitive, normal)");
  }
  const RenderSettings base = base_settings(threads);
  ResolvedScene rs;
  PyFrame out;
  RenderStats stats;
  {
    py::gil_scoped_release release;
    rs = mesh ? resolve_scene(spec, base, Limits{}, mesh->mesh) : resolve_scene(spec, base, Limits{});
    rs.settings.outputs = wanted;
    Renderer renderer(rs.settings);
    out.frame = renderer.render(rs.scene);
    stats = renderer.stats();
  }
  warn_all(rs.warnings);
  out.stats = stats_dict(rs, stats);
  out.mode = shading_name(rs.settings.shading);
  out.triangles = rs.scene.mesh.triangle_count();
  return out;
}

PyFrame render_shape(const std::optional<std::string>& path, const std::optional<std::string>& text,
                     const std::string& label, const std::string& shape_text, int threads) {
  SceneSpec spec = read_spec(path, text, label);
  if (spec.model)
    throw UsageError("render_exact renders an analytic surface; the scene must not name a model (" + *spec.model + ")");
  const AnalyticShape shape = parse_shape(shape_text);
  frame_spec_for_shape(shape, spec);
  const RenderSettings base = base_settings(threads);
  ResolvedScene rs;
  PyFrame out;
  {
    py::gil_scoped_release release;
    rs = resolve_scene(spec, base, Limits{});
    render_analytic(shape, rs.scene, rs.settings, out.frame);
  }
  warn_all(rs.warnings);
  out.mode = "exact " + shape_to_string(shape) + " " + shading_name(rs.settings.shading);
  return out;
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("_render", &render_mesh, py::arg("path"), py::arg("text"), py::arg("label"), py::arg("mesh"),
        py::arg("threads"), py::arg("outputs"));
  m.def("_render_exact", &render_shape, py::arg("path"), py::arg("text"), py::arg("label"), py::arg("shape"),
        py::arg("threads"));
  m.def(
      "_check_scene_file", [](const std::string& path) { parse_scene_json(path); }, py::arg("path"),
      "Reads a scene file as the CLI does; raises its error, if any.");
}

}  // namespace shadelab::python
