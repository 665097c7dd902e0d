// Entry point of the extension module `shadelab._core`.
#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  using namespace shadelab::python;
  m.doc() = "shadelab: flat / Gouraud / Phong software rasterizer (the library behind the shadelab CLI)";
  register_errors(m);
  bind_frame(m);
  bind_mesh(m);
  bind_render(m);
  bind_diff(m);
  bind_gen(m);
  bind_models(m);
}
