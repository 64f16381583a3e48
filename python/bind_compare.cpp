// compare(): the image-level metrics of two frames and, when both carry sample records, the
// data-level metrics (NS, NSD, Corr) with their maps, as dvrdiff compare computes them.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "base/error.hpp"
#include "metrics/metrics.hpp"
#include "metrics/report.hpp"
#include "python/bindings.hpp"

namespace dvrdiff::python {

namespace {

using namespace dvrdiff::metrics;

// One comparison; owns the inputs its PairResult points to and keeps both frames alive.
struct PyComparison {
  std::shared_ptr<PyFrame> a, b;
  ReportInput in_a, in_b;
  PairResult pair;
  std::vector<double> alphas;
};

Pairing parse_pairing(const std::string& s) {
  if (s == "auto") return Pairing::Auto;
  if (s == "index") return Pairing::Index;
  if (s == "registered") return Pairing::Registered;
  throw Error(ErrorKind::Usage, "pairing: \"" + s + "\" (expected auto, index, registered)");
}

// How far a frame's records go: cut where its render stopped recording them.
double cut_alpha(const PyFrame& f) {
  double cut = f.records_alpha;
  if (f.spec && f.spec->reconstruction.termination < 1) cut = std::min(cut, f.spec->reconstruction.termination);
  return cut;
}

ReportInput report_input(const PyFrame& f, const std::string& label) {
  ReportInput in;
  in.label = label;
  in.source = f.source;
  in.spec_json = f.spec_json;
  in.image = &f.frame.image;
  in.records = f.frame.records ? &*f.frame.records : nullptr;
  in.background = f.background;
  return in;
}

std::shared_ptr<PyComparison> compare_frames(std::shared_ptr<PyFrame> a, std::shared_ptr<PyFrame> b,
                                             std::vector<double> alphas, const std::string& pairing,
                                             int threads, const std::string& label_a, const std::string& label_b,
                                             const std::string& corr) {
  if (!a || !b) throw Error(ErrorKind::Usage, "compare: both frames are needed");
  const Image& ia = a->frame.image;
  const Image& ib = b->frame.image;
  if (ia.width() != ib.width() || ia.height() != ib.height())
    throw Error(ErrorKind::Size, "compare: the images are " + std::to_string(ia.width()) + "x" +
                                      std::to_string(ia.height()) + " and " + std::to_string(ib.width()) + "x" +
                                      std::to_string(ib.height()) + " (expected the same size)");
  if (alphas.empty()) throw Error(ErrorKind::Usage, "alphas: empty (expected thresholds in (0, 1])");
  for (double al : alphas)
    if (!(al > 0 && al <= 1))
      throw Error(ErrorKind::Usage, "alphas: " + alpha_text(al) + " (expected thresholds in (0, 1])");
  auto c = std::make_shared<PyComparison>();
  c->a = std::move(a);
  c->b = std::move(b);
  c->alphas = std::move(alphas);
  c->in_a = report_input(*c->a, label_a);
  c->in_b = report_input(*c->b, label_b);
  c->pair.test = &c->in_a;
  c->pair.reference = &c->in_b;
  DataMetricsOptions options;
  options.alphas = c->alphas;
  options.pairing = parse_pairing(pairing);
  options.corr = parse_corr_reading(corr, "corr");
  options.threads = threads;
  py::gil_scoped_release release;
  c->pair.image = compare_images(ia, ib);
  const auto& ra = c->a->frame.records;
  const auto& rb = c->b->frame.records;
  if (ra && rb) {
    options.cut_alpha_a = cut_alpha(*c->a);
    options.cut_alpha_b = cut_alpha(*c->b);
    options.complete_to_a = c->a->frame.records_complete_to;
    options.complete_to_b = c->b->frame.records_complete_to;
    options.prefix_a = c->a->frame.records_prefix;
    options.prefix_b = c->b->frame.records_prefix;
    c->pair.data = compare_records(*ra, *rb, options);
    c->pair.has_data = true;
  }
  return c;
}

const AlphaComparison& at_alpha(const PyComparison& c, double alpha) {
  if (!c.pair.has_data) throw Error(ErrorKind::Usage, "compare: no data-level metrics (a frame has no records)");
  for (const AlphaComparison& ac : c.pair.data.alphas)
    if (ac.alpha == alpha) return ac;
  std::string list;
  for (double al : c.alphas) list += (list.empty() ? "" : ", ") + alpha_text(al);
  throw Error(ErrorKind::Usage, "alpha " + alpha_text(alpha) + ": not compared (expected one of " + list + ")");
}

py::dict alpha_maps(const PyComparison& c, double alpha) {
  const AlphaComparison& ac = at_alpha(c, alpha);
  const int w = c.pair.data.width, h = c.pair.data.height;
  py::dict d;
  d["ns_a"] = map_array(ac.a.ns, w, h);
  d["ns_b"] = map_array(ac.b.ns, w, h);
  d["depth_a"] = map_array(ac.a.depth, w, h);
  d["depth_b"] = map_array(ac.b.depth, w, h);
  d["cells_a"] = map_array(ac.a.cells, w, h);
  d["cells_b"] = map_array(ac.b.cells, w, h);
  d["nsd"] = map_array(ac.nsd_float(), w, h);
  for (Channel ch : kChannels)
    d[py::str(std::string("corr_") + (ch == Channel::Grey ? "grey" : std::string(1, "rgba"[int(ch)])))] =
        map_array(ac[ch].map, w, h);
  return d;
}

}  // namespace

void bind_compare(py::module_& m) {
  py::class_<PyComparison, std::shared_ptr<PyComparison>>(m, "Comparison")
      .def_property_readonly("a", [](const PyComparison& c) { return c.a; })
      .def_property_readonly("b", [](const PyComparison& c) { return c.b; })
      .def_property_readonly("alphas", [](const PyComparison& c) { return c.alphas; })
      .def_property_readonly("has_data", [](const PyComparison& c) { return c.pair.has_data; })
      .def("to_dict", [](const PyComparison& c) { return to_python(to_json({c.pair}, c.alphas)); })
      .def("text", [](const PyComparison& c) { return format_text({c.pair}, c.alphas); })
      .def("maps", &alpha_maps, py::arg("alpha"))
      .def("difference", [](const PyComparison& c) {
        const Image d = difference_image(c.a->frame.image, c.b->frame.image);
        py::array_t<float> out({static_cast<py::ssize_t>(d.height()), static_cast<py::ssize_t>(d.width()),
                                py::ssize_t{4}});
        std::copy(&d.pixels().data()->r, &d.pixels().data()->r + 4 * d.pixel_count(), out.mutable_data());
        return out;
      })
      .def("records_per_pixel", [](const PyComparison& c) {
        if (!c.pair.has_data) throw Error(ErrorKind::Usage, "compare: no records");
        const int w = c.pair.data.width, h = c.pair.data.height;
        return std::make_pair(map_array(c.pair.data.records_a, w, h), map_array(c.pair.data.records_b, w, h));
      })
      .def("metric", [](const PyComparison& c, const std::string& name) -> py::object {
        const auto names = bound_metric_names(c.alphas);
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          std::string list;
          for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
          throw Error(ErrorKind::Usage, "metric \"" + name + "\": unknown (expected one of " + list + ")");
        }
        const auto v = bound_metric_value(c.pair, name);
        if (!v) return py::none();
        return py::float_(*v);
      })
      .def_static("metric_names", &bound_metric_names)
      .def("meaning_differences", [](const PyComparison& c) {
        py::list out;
        for (const MeaningDifference& d : meaning_differences(c.pair)) {
          py::dict e;
          e["key"] = d.key;
          e["a"] = d.test;
          e["b"] = d.reference;
          e["why"] = d.why;
          out.append(e);
        }
        return out;
      });

  m.def("_compare", &compare_frames, py::arg("a"), py::arg("b"), py::arg("alphas"), py::arg("pairing"),
        py::arg("threads"), py::arg("label_a"), py::arg("label_b"), py::arg("corr"));
}

}  // namespace dvrdiff::python
