// shadelab.Mesh: from numpy arrays (validated) or from an OBJ file, with its
// arrays as read-only numpy views.
#include <cmath>
#include <cstdint>
#include <cstring>

#include <pybind11/stl.h>

#include "bindings.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/limits.h"
#include "shadelab/obj_loader.h"
#include "shadelab/obj_writer.h"

namespace shadelab::python {
namespace {

// The OBJ loader's bound on coordinates (obj_loader.cpp): a mesh from numpy
// obeys the same one, so it renders exactly as the same data from a file.
constexpr double kMaxCoordinate = 1e15;
// Normals are stored unit length (mesh.h); this much error from float
// rounding is accepted, more means the caller forgot to normalize.
constexpr double kUnitTolerance = 1e-3;

std::string shape_text(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) out += (i ? ", " : "") + std::to_string(a.shape(i));
  return out + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(const py::handle& obj, const char* name) {
  if (obj.is_none()) throw UsageError(std::string(name) + " must be an array, got None");
  return py::array::ensure(obj);
}

void require_kind(const py::array& a, const char* name, const std::string& kinds, const char* expected) {
  const char kind = a.dtype().kind();
  if (kinds.find(kind) == std::string::npos)
    throw UsageError(std::string(name) + " must be " + expected + ", got dtype " +
                     py::str(a.dtype()).cast<std::string>());
}

void require_shape(const py::array& a, const char* name, py::ssize_t rows, py::ssize_t cols) {
  const bool ok = cols > 0 ? a.ndim() == 2 && a.shape(1) == cols && (rows < 0 || a.shape(0) == rows)
                           : a.ndim() == 1 && (rows < 0 || a.shape(0) == rows);
  if (ok) return;
  const std::string want = cols > 0 ? "(" + (rows < 0 ? std::string("N") : std::to_string(rows)) + ", " +
                                          std::to_string(cols) + ")"
                                    : "(" + std::to_string(rows) + ",)";
  throw UsageError(std::string(name) + " must have shape " + want + ", got " + shape_text(a));
}

// "(x, y[, z])" as Python prints the floats.
std::string row_text(const float* v, int cols = 3) {
  std::string t = "(";
  for (int k = 0; k < cols; ++k) t += (k ? ", " : "") + py::repr(py::float_(v[k])).cast<std::string>();
  return t + ")";
}

// (N, C) real numbers -> float32 rows of C (positions and normals: vec3; uvs:
// vec2), each finite and within the OBJ loader's bound.
template <typename Row>
std::vector<Row> read_rows(const py::handle& obj, const char* name, py::ssize_t rows) {
  constexpr int kCols = Row::length();
  py::array a = as_array(obj, name);
  require_kind(a, name, "fiu", "a float array (float32 or float64)");
  require_shape(a, name, rows, kCols);
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  const float* data = f.data();
  const auto n = static_cast<std::size_t>(f.shape(0));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < kCols; ++k)
      if (!(std::abs(static_cast<double>(data[kCols * i + k])) <= kMaxCoordinate))
        throw UsageError(std::string(name) + "[" + std::to_string(i) + "] = " + row_text(data + kCols * i, kCols) +
                         (std::isfinite(data[kCols * i + k]) ? " is beyond +-1e15 (the OBJ loader's limit)"
                                                             : " is not finite (as float32)"));
  std::vector<Row> out(n);
  std::memcpy(out.data(), data, n * sizeof(Row));
  return out;
}

std::vector<glm::vec3> read_vec3s(const py::handle& obj, const char* name, py::ssize_t rows) {
  return read_rows<glm::vec3>(obj, name, rows);
}
// Texture coordinates, checked as OBJ vt lines.
std::vector<glm::vec2> read_uvs(const py::handle& obj, py::ssize_t rows) { return read_rows<glm::vec2>(obj, "uvs", rows); }

// Integers in [0, bound) from an integer array of the given shape.
std::vector<std::uint32_t> read_indices(const py::handle& obj, const char* name, py::ssize_t rows, py::ssize_t cols,
                                        std::uint64_t bound, const std::string& bound_text) {
  py::array a = as_array(obj, name);
  require_kind(a, name, "iu", "an integer array");
  require_shape(a, name, rows, cols);
  const auto i64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  const std::int64_t* data = i64.data();
  const auto n = static_cast<std::size_t>(i64.size());
  const std::size_t width = cols > 0 ? static_cast<std::size_t>(cols) : 1;
  std::vector<std::uint32_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (data[i] < 0 || static_cast<std::uint64_t>(data[i]) >= bound) {
      const std::string at = width > 1 ? "[" + std::to_string(i / width) + ", " + std::to_string(i % width) + "]"
                                       : "[" + std::to_string(i) + "]";
      throw UsageError(std::string(name) + at + " = " + std::to_string(data[i]) + " is out of range: " + bound_text);
    }
    out[i] = static_cast<std::uint32_t>(data[i]);
  }
  return out;
}

glm::vec3 color_of(const py::handle& v) {
  if (PyNumber_Check(v.ptr()) && !py::isinstance<py::sequence>(v)) return glm::vec3(v.cast<float>());
  const auto seq = v.cast<std::vector<float>>();
  if (seq.size() != 3) throw UsageError("a material color must be one number or [r, g, b]");
  return {seq[0], seq[1], seq[2]};
}

// [{"name", "ka", "kd", "ks", "shininess"}, ...]: the scene format's material keys.
std::vector<Material> read_materials(const py::handle& obj) {
  std::vector<Material> out;
  for (const py::handle item : obj) {
    const auto d = py::reinterpret_borrow<py::dict>(item);
    Material m;
    for (const auto& [key_obj, value] : d) {
      const std::string key = py::str(key_obj);
      if (key == "name") m.name = value.cast<std::string>();
      else if (key == "ka") m.ka = color_of(value);
      else if (key == "kd") m.kd = color_of(value);
      else if (key == "ks") m.ks = color_of(value);
      else if (key == "shininess") m.shininess = value.cast<float>();
      else throw UsageError("unknown material key '" + key + "' (expected name, ka, kd, ks, shininess)");
    }
    out.push_back(m);
  }
  return out;
}

py::list materials_of(const Mesh& mesh) {
  py::list out;
  for (const Material& m : mesh.materials) {
    py::dict d;
    d["name"] = m.name;
    d["ka"] = py::make_tuple(m.ka.r, m.ka.g, m.ka.b);
    d["kd"] = py::make_tuple(m.kd.r, m.kd.g, m.kd.b);
    d["ks"] = py::make_tuple(m.ks.r, m.ks.g, m.ks.b);
    d["shininess"] = m.shininess;
    out.append(d);
  }
  return out;
}

PyMesh make_mesh(const py::object& positions, const py::object& indices, const py::object& normals,
                 const py::object& material_ids, const py::object& materials, const py::object& uvs) {
  PyMesh out;
  Mesh& mesh = out.mesh;
  mesh.positions = read_vec3s(positions, "positions", -1);
  const auto n = static_cast<py::ssize_t>(mesh.positions.size());
  {
    py::array a = as_array(indices, "indices");
    if (a.ndim() == 2 && static_cast<std::uint64_t>(a.shape(0)) > Limits{}.max_triangles)
      throw UsageError("indices has " + std::to_string(a.shape(0)) + " triangles; the limit is " +
                       std::to_string(Limits{}.max_triangles));
  }
  const std::vector<std::uint32_t> flat =
      read_indices(indices, "indices", -1, 3, mesh.positions.size(), "there are " + std::to_string(n) + " positions");
  mesh.triangles.resize(flat.size() / 3);
  std::memcpy(mesh.triangles.data(), flat.data(), flat.size() * sizeof(std::uint32_t));
  if (!materials.is_none()) mesh.materials = read_materials(materials);
  if (!material_ids.is_none()) {
    const std::size_t count = std::max<std::size_t>(mesh.materials.size(), 1);
    mesh.vertex_material = read_indices(material_ids, "material_ids", n, 0, count,
                                        "there " + std::string(count == 1 ? "is 1 material" : "are " +
                                                                                   std::to_string(count) + " materials"));
  }
  if (!uvs.is_none()) mesh.uvs = read_uvs(uvs, n);
  if (normals.is_none()) {
    compute_smooth_normals(mesh);  // the lecture's convention, as for an OBJ without vn
  } else {
    mesh.normals = read_vec3s(normals, "normals", n);
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
      const glm::dvec3 v(mesh.normals[i]);
      const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      if (!(std::abs(len - 1.0) <= kUnitTolerance))
        throw UsageError("normals[" + std::to_string(i) + "] = " + row_text(&mesh.normals[i].x) + " has length " +
                         py::repr(py::float_(len)).cast<std::string>() +
                         "; normals must be unit length (divide by np.linalg.norm(n, axis=1, keepdims=True))");
    }
  }
  return out;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<PyMesh>(m, "Mesh",
                     "A triangle mesh: positions (N x 3 float32), normals (N x 3, unit length), uvs (N x 2 "
                     "float32 texture coordinates, or None), indices (T x 3 uint32, any winding), material_ids (N "
                     "uint32) and materials. Arrays are read-only views; uvs can be assigned.")
      .def(py::init(&make_mesh), py::arg("positions"), py::arg("indices"), py::arg("normals") = py::none(),
           py::arg("material_ids") = py::none(), py::arg("materials") = py::none(), py::arg("uvs") = py::none(),
           "Mesh(positions, indices, normals=None, material_ids=None, materials=None). positions: (N, 3) real "
           "numbers, finite, within +-1e15; indices: (T, 3) integers in [0, N); normals: (N, 3) unit vectors, or None "
           "for area-weighted smooth normals (as for an OBJ without vn); material_ids: (N,) integers indexing "
           "materials; materials: a list of dicts with the scene format's material keys (ka, kd, ks, shininess) "
           "and an optional name; uvs: (N, 2) texture coordinates (OBJ vt: v = 0 at the image's bottom row), "
           "finite, within +-1e15, or None. Anything else raises ValueError.")
      .def_property_readonly("positions",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const PyMesh&>().mesh;
                               return readonly_view(&mesh.positions.data()->x, mesh.positions.size(), 3, self);
                             })
      .def_property_readonly("normals",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const PyMesh&>().mesh;
                               return readonly_view(&mesh.normals.data()->x, mesh.normals.size(), 3, self);
                             })
      .def_property(
          "uvs",
          [](py::object self) -> py::object {
            const Mesh& mesh = self.cast<const PyMesh&>().mesh;
            if (mesh.uvs.empty()) return py::none();
            return readonly_view(&mesh.uvs.data()->x, mesh.uvs.size(), 2, self);
          },
          [](PyMesh& p, const py::object& uvs) {
            if (uvs.is_none()) {
              p.mesh.uvs.clear();
            } else {
              p.mesh.uvs = read_uvs(uvs, static_cast<py::ssize_t>(p.mesh.positions.size()));
            }
          },
          "texture coordinates, (N, 2) float32 (a read-only view), or None when the mesh has none; assign an "
          "(N, 2) array (validated as in Mesh()) or None")
      .def_property_readonly("indices",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const PyMesh&>().mesh;
                               return readonly_view(&mesh.triangles.data()->x, mesh.triangles.size(), 3, self);
                             })
      .def_property_readonly(
          "material_ids",
          [](py::object self) -> py::array {
            const Mesh& mesh = self.cast<const PyMesh&>().mesh;
            if (mesh.vertex_material.empty()) {  // "all 0": spelled out, so the array always has N entries
              py::array_t<std::uint32_t> zeros(static_cast<py::ssize_t>(mesh.positions.size()));
              std::fill_n(zeros.mutable_data(), zeros.size(), 0u);
              zeros.attr("flags").attr("writeable") = false;
              return zeros;
            }
            return readonly_view(mesh.vertex_material.data(), mesh.vertex_material.size(), 1, self, false);
          },
          "per vertex, the index into materials (all 0 when the mesh has one material or none)")
      .def_property_readonly("materials", [](const PyMesh& p) { return materials_of(p.mesh); },
                             "list of dicts: name, ka, kd, ks, shininess (empty: the default material)")
      .def_property_readonly("vertex_count", [](const PyMesh& p) { return p.mesh.vertex_count(); })
      .def_property_readonly("triangle_count", [](const PyMesh& p) { return p.mesh.triangle_count(); })
      .def(
          "write_obj",
          [](const PyMesh& p, const std::string& path, bool normals) {
            py::gil_scoped_release release;
            write_obj(path, p.mesh, "written by the shadelab Python module", normals);
          },
          py::arg("path"), py::arg("normals") = true,
          "Writes the mesh as OBJ (v, vt when it has uvs, vn, f; shortest exact numbers), as `shadelab gen` does.")
      .def("__repr__", [](const PyMesh& p) {
        return "<shadelab.Mesh " + std::to_string(p.mesh.vertex_count()) + " vertices, " +
               std::to_string(p.mesh.triangle_count()) + " triangles>";
      });

  m.def(
      "load_obj",
      [](const std::string& path, std::optional<float> crease_angle, bool textures) {
        ObjLoadOptions options;
        options.textures = textures;
        if (crease_angle) {
          if (!(*crease_angle >= 0.0f && *crease_angle <= 180.0f))
            throw UsageError("crease_angle must be in [0, 180] degrees");
          options.crease_angle_deg = *crease_angle;
        }
        ObjLoadResult loaded;
        {
          py::gil_scoped_release release;
          loaded = load_obj(path, options);
        }
        warn_all(loaded.warnings);
        return PyMesh{std::move(loaded.mesh)};
      },
      py::arg("path"), py::arg("crease_angle") = py::none(), py::arg("textures") = true,
      "Loads an OBJ (and its MTL) with the CLI's loader: its checks, limits, messages and warnings "
      "(ShadelabWarning). crease_angle: for a file without normals, as --crease-angle. textures=False: "
      "the MTL's texture maps are not read, as --no-textures.");
}

}  // namespace shadelab::python
