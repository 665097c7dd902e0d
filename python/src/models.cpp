// shadelab.models(): the illumination models the renderer knows, with the
// parameters each declares.
#include <dlfcn.h>

#include "bindings.h"
#include "shadelab/illumination.h"
#include "shadelab/illumination_model.h"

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

  m.def(
      "load_plugin",
      [](const std::string& path) {
        py::gil_scoped_release release;
        // Python loads extension modules with RTLD_LOCAL, so a plugin could
        // not resolve the shadelab symbols this module carries: make them
        // global first (RTLD_NOLOAD only changes the flags of this module).
        Dl_info self{};
        if (dladdr(reinterpret_cast<void*>(&bind_models), &self) && self.dli_fname)
          if (void* h = dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL)) dlclose(h);
        load_illumination_plugin(path.c_str());
      },
      py::arg("path"),
      "Loads an illumination-model plugin (a shared object built with SHADELAB_REGISTER_ILLUMINATION_MODEL, as "
      "`shadelab --plugin`); its models then appear in models() and as shading.lighting. Raises FileNotFoundError "
      "for a missing file and ValueError for one that is refused (another shadelab version, not a plugin, a name "
      "already taken, already loaded).");
}

}  // namespace shadelab::python
