// shadelab.gen: the procedural meshes of `shadelab gen`, same parameters and
// defaults, as Mesh objects.
#include <array>

#include <pybind11/stl.h>

#include "bindings.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"

namespace shadelab::python {
namespace {

glm::vec3 vec3(const std::array<float, 3>& c) { return {c[0], c[1], c[2]}; }

template <typename Make>
PyMesh build(Make make) {
  PyMesh out;
  py::gil_scoped_release release;
  out.mesh = make();
  return out;
}

}  // namespace

void bind_gen(py::module_& m) {
  py::module_ gen = m.def_submodule("gen", "Procedural meshes with exact normals, as `shadelab gen` (same defaults)");
  using C = std::array<float, 3>;
  const C origin{0.0f, 0.0f, 0.0f};
  gen.def(
      "sphere",
      [](int segments, int rings, float radius, const C& center) {
        return build([&] { return make_uv_sphere(vec3(center), radius, segments, rings); });
      },
      py::kw_only(), py::arg("segments") = 64, py::arg("rings") = 32, py::arg("radius") = 1.0f, py::arg("center") = origin,
      "UV sphere: 2 * segments * (rings - 1) triangles (gen sphere)");
  gen.def(
      "icosphere",
      [](int level, float radius, const C& center) {
        return build([&] { return make_icosphere(vec3(center), radius, level); });
      },
      py::kw_only(), py::arg("level") = 4, py::arg("radius") = 1.0f, py::arg("center") = origin,
      "Subdivided icosahedron: 20 * 4^level triangles (gen icosphere)");
  gen.def(
      "torus",
      [](float major, float minor, int major_segments, int minor_segments, const C& center, bool uvs) {
        return build([&] { return make_torus(vec3(center), major, minor, major_segments, minor_segments, uvs); });
      },
      py::kw_only(), py::arg("major") = 1.0f, py::arg("minor") = 0.25f, py::arg("major_segments") = 64,
      py::arg("minor_segments") = 32, py::arg("center") = origin, py::arg("uvs") = false,
      "Torus around +Y: 2 * major_segments * minor_segments triangles (gen torus); uvs=True adds texture "
      "coordinates (gen torus --uvs)");
  gen.def(
      "cube",
      [](float size, int subdiv, const C& center) {
        return build([&] { return make_cube(vec3(center), size, subdiv); });
      },
      py::kw_only(), py::arg("size") = 2.0f, py::arg("subdiv") = 1, py::arg("center") = origin,
      "Axis-aligned cube with flat faces: 12 * subdiv^2 triangles (gen cube)");
  gen.def(
      "plane",
      [](float size, int subdiv, const std::string& diagonal, const C& center, bool uvs) {
        if (diagonal != "forward" && diagonal != "backward")
          throw UsageError("diagonal must be 'forward' or 'backward', got '" + diagonal + "'");
        const Diagonal d = diagonal == "backward" ? Diagonal::backward : Diagonal::forward;
        return build([&] { return make_plane(vec3(center), size, subdiv, d, uvs); });
      },
      py::kw_only(), py::arg("size") = 2.0f, py::arg("subdiv") = 1, py::arg("diagonal") = "forward",
      py::arg("center") = origin, py::arg("uvs") = false,
      "Square in the XZ plane facing +Y: 2 * subdiv^2 triangles (gen plane); uvs=True adds texture coordinates "
      "(gen plane --uvs)");
}

}  // namespace shadelab::python
