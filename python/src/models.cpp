// shadelab.models(): the illumination models the renderer knows, with the
// parameters each declares.
#include "bindings.h"
#include "shadelab/illumination.h"

namespace shadelab::python {

void bind_models(py::module_& m) {
  m.def(
      "models",
      [] {
        py::list out;
        for (const IlluminationInfo& info : illumination_models()) {
          py::list params;
          for (const IlluminationParamInfo& p : info.params) {
            py::dict d;
            d["name"] = p.name;
            d["summary"] = p.summary;
            d["default"] = p.default_value;
            d["min"] = p.min_value;
            d["max"] = p.max_value;
            d["min_open"] = p.min_open;
            d["max_open"] = p.max_open;
            params.append(d);
          }
          py::dict d;
          d["name"] = info.name;
          d["summary"] = info.summary;
          d["params"] = params;
          out.append(d);
        }
        return out;
      },
      "The illumination models (the scene's shading.lighting values), each a dict: name, summary, params (a list "
      "of {name, summary, default, min, max, min_open, max_open}; empty for the lecture's models).");

  // INTEGRATION POINT (branch `illum`): shadelab.load_plugin(path) binds
  // shadelab::load_illumination_plugin(const std::string& path) once the
  // plugin mechanism is merged. Add here, with its header included above:
  //   m.def("load_plugin", [](const std::string& path) {
  //     py::gil_scoped_release release;
  //     shadelab::load_illumination_plugin(path);
  //   }, py::arg("path"), "Loads an illumination-model plugin; its models then appear in models().");
  // and re-export it in python/shadelab/__init__.py (marked there too).
}

}  // namespace shadelab::python
