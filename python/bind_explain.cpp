// explain(): which spec items make two renderings differ (explain/explain.hpp).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "explain/explain.hpp"
#include "io/png.hpp"
#include "metrics/report.hpp"
#include "python/bindings.hpp"

namespace dvrdiff::python {

void bind_explain(py::module_& m) {
  py::class_<explain::ExplainResult, std::shared_ptr<explain::ExplainResult>>(m, "Explanation")
      .def("to_dict", [](const explain::ExplainResult& r) { return to_python(explain::to_json(r)); })
      .def("text", [](const explain::ExplainResult& r) { return explain::format_text(r); })
      .def("html", [](const explain::ExplainResult& r, const std::string& title) {
        // The path's renderings inline, so that the page stands alone (a notebook cell).
        std::vector<std::string> pngs;
        for (const explain::PathStep& s : r.path) {
          if (s.image.width() < 1) {
            pngs.emplace_back();
            continue;
          }
          const bool is_b = &s == &r.path.back();
          pngs.push_back("data:image/png;base64," +
                         metrics::base64(io::encode_png(s.image, is_b ? r.background_b : r.background_a, "")));
        }
        return explain::format_html(r, title, pngs);
      }, py::arg("title") = "dvrdiff explain")
      .def_property_readonly("renders", [](const explain::ExplainResult& r) { return r.renders; })
      .def_property_readonly("exact", [](const explain::ExplainResult& r) { return r.exact; });

  m.def(
      "_explain",
      [](const Spec& a, const Spec& b, const std::vector<std::string>& metric_names, std::size_t budget,
         int max_exact_groups, std::uint64_t seed, int threads, bool keep_images,
         std::function<void(std::size_t, std::size_t)> progress) {
        explain::ExplainOptions options;
        options.metrics = metric_names;
        options.budget = budget;
        options.max_exact_groups = max_exact_groups;
        options.seed = seed;
        options.threads = threads;
        options.keep_images = keep_images;
        if (progress)
          options.progress = [progress](std::size_t done, std::size_t all) {
            py::gil_scoped_acquire acquire;
            progress(done, all);
          };
        py::gil_scoped_release release;
        return std::make_shared<explain::ExplainResult>(explain::explain(a, b, options));
      },
      py::arg("a"), py::arg("b"), py::arg("metrics"), py::arg("budget"), py::arg("max_exact_groups"),
      py::arg("seed"), py::arg("threads"), py::arg("keep_images"), py::arg("progress"));
}

}  // namespace dvrdiff::python
