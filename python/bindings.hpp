// The Python module dvrdiff._core: pybind11 bindings of the library, one file per area
// (volumes and specs, frames and records, comparisons, files, explain). The pure-Python
// package python/dvrdiff/ builds the user-facing API on top of them (docs/python.md).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "model/frame.hpp"
#include "base/json_reader.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::python {

namespace py = pybind11;

// A rendering as Python sees it: the frame, the spec it was rendered from (absent for an
// image read from a file without one) and how its records were cut, which a comparison
// needs to read them right.
struct PyFrame {
  Frame frame;
  std::optional<Spec> spec;
  std::string spec_json;       // the resolved spec as text (what files and reports carry)
  std::string source;          // what it came from: a preset name, a spec file, an EXR file
  double records_alpha = 1.0;  // RenderOptions::records_alpha of the render
  std::array<float, 3> background{0, 0, 0};
};

// JSON <-> Python objects, through Python's json module (numbers keep every bit).
py::object to_python(const Json& json);
Json from_python(const py::handle& object, const std::string& what);

// A read-only NumPy view of `count` elements at `data` with the given shape and strides
// (bytes), kept alive by `owner`.
template <typename T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
               const py::handle& owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}
// A new H x W NumPy array holding a copy of `values` (row-major).
template <typename T>
py::array_t<T> map_array(const std::vector<T>& values, int width, int height) {
  py::array_t<T> a({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width)});
  if (!values.empty()) std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}
// An Image from an H x W x 4 (or H x W x 3, alpha 1) float array; `what` names it in errors.
Image image_from_array(const py::array& array, const std::string& what);

void bind_errors(py::module_& m);
void bind_volume(py::module_& m);
void bind_spec(py::module_& m);
void bind_frame(py::module_& m);
void bind_compare(py::module_& m);
void bind_io(py::module_& m);
void bind_explain(py::module_& m);
void bind_workflow(py::module_& m);

}  // namespace dvrdiff::python
