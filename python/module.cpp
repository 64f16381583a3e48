// dvrdiff._core: the compiled half of the Python package dvrdiff (python/dvrdiff/).
#include "base/version.hpp"
#include "python/bindings.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace dvrdiff::python;
  m.doc() = "dvrdiff's library: volumes, specs, rendering, sample records, comparisons, files";
  m.attr("__version__") = dvrdiff::kVersion;
  bind_errors(m);
  bind_volume(m);
  bind_spec(m);
  bind_frame(m);
  bind_compare(m);
  bind_io(m);
  bind_explain(m);
  bind_workflow(m);
}
