// The Python module `shadelab._core`: the library's types and calls, bound
// with pybind11. One file per job (frame, mesh, render, diff, gen, models,
// errors); the pure-Python layer in python/shadelab/ turns scene dicts into
// scene-file text and re-exports everything.
#pragma once
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "shadelab/frame.h"
#include "shadelab/mesh.h"
#include "shadelab/render.h"

namespace shadelab::python {

namespace py = pybind11;

// A rendered frame and what the renderer said about it. Its arrays are
// read-only numpy views into `frame`, which the Python object owns.
struct PyFrame {
  Frame frame;
  py::object stats = py::none();  // the `render --frames` JSON keys for this frame; None for exact renders
  std::string mode;               // for __repr__
  std::size_t triangles = 0;
};

// A validated mesh: every index in range, every value finite, normals of
// unit length. Read-only numpy views into `mesh`.
struct PyMesh {
  Mesh mesh;
};

// Maps the library's errors to Python's: UsageError and bad input contents
// -> ValueError, a file that cannot be opened -> OSError (FileNotFoundError,
// IsADirectoryError, PermissionError), OutputError -> OSError. Messages are
// the CLI's.
void register_errors(py::module_& m);
// Issues each message as a shadelab.ShadelabWarning (the CLI's "warning:" lines).
void warn_all(const std::vector<std::string>& messages);

// A read-only view of `count` rows of `cols` values of T at `data`, kept alive by `owner`.
template <typename T>
py::array readonly_view(const T* data, std::size_t rows, std::size_t cols, py::handle owner, bool matrix = true) {
  py::array a = matrix ? py::array(py::dtype::of<T>(), {rows, cols}, {cols * sizeof(T), sizeof(T)}, data, owner)
                       : py::array(py::dtype::of<T>(), {rows}, {sizeof(T)}, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

void bind_frame(py::module_& m);
void bind_mesh(py::module_& m);
void bind_render(py::module_& m);
void bind_diff(py::module_& m);
void bind_gen(py::module_& m);
void bind_models(py::module_& m);

}  // namespace shadelab::python
