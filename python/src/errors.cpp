// The library's exceptions as Python exceptions, with the CLI's messages.
#include <unistd.h>

#include <filesystem>

#include "bindings.h"
#include "shadelab/error.h"

namespace shadelab::python {
namespace {

PyObject* g_warning = nullptr;  // shadelab.ShadelabWarning, created once at import

// An InputError is an I/O problem (OSError) when its file cannot be opened at
// all, and a problem with the file's contents (ValueError) otherwise.
PyObject* input_error_type(const InputError& e) {
  if (e.line() > 0) return PyExc_ValueError;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(e.path(), ec);
  if (!fs::exists(st)) return PyExc_FileNotFoundError;
  if (fs::is_directory(st)) return PyExc_IsADirectoryError;
  if (!fs::is_regular_file(st)) return PyExc_OSError;
  if (::access(e.path().c_str(), R_OK) != 0) return PyExc_PermissionError;
  return PyExc_ValueError;
}

}  // namespace

void register_errors(py::module_& m) {
  g_warning = PyErr_NewExceptionWithDoc("shadelab.ShadelabWarning",
                                        "A warning the CLI prints as 'shadelab: warning: ...' (e.g. a missing MTL).",
                                        PyExc_UserWarning, nullptr);
  m.attr("ShadelabWarning") = py::handle(g_warning);
  // Tried before pybind11's own translator (which would make these RuntimeError).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error_type(e), e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::invalid_argument& e) {  // the renderer's own checks
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

void warn_all(const std::vector<std::string>& messages) {
  for (const std::string& w : messages)
    if (PyErr_WarnEx(g_warning, w.c_str(), 2) < 0) throw py::error_already_set();  // warnings turned into errors
}

}  // namespace shadelab::python
