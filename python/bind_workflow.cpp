// The workflows of the command as library calls (workflow/): a comparison run with its output
// folder and report, the comparison studies and the accuracy sweeps.
#include <pybind11/stl.h>

#include <sstream>

#include "base/error.hpp"
#include "python/bindings.hpp"
#include "workflow/accuracy.hpp"
#include "workflow/compare.hpp"
#include "workflow/embedded_studies.hpp"
#include "workflow/study.hpp"

namespace dvrdiff::python {

namespace {

std::string join(const std::vector<double>& values) {
  std::string s;
  for (double v : values) {
    if (!s.empty()) s += ',';
    s += json_dump(Json(v));
  }
  return s;
}

// Runs `run(out)` without the GIL and returns what it printed: text, or with `json` the JSON
// it printed (--format json) as Python objects.
template <class Run>
py::object printed(Run&& run, bool json, const std::string& what) {
  std::ostringstream out;
  {
    py::gil_scoped_release release;
    run(out);
  }
  return json ? to_python(parse_json_text(out.str(), what)) : py::object(py::str(out.str()));
}

}  // namespace

void bind_workflow(py::module_& m) {
  m.def(
      "_run_compare",
      [](const std::vector<std::string>& inputs, const std::vector<std::string>& labels, const std::string& reference,
         const std::vector<double>& alphas, const std::string& output, const std::vector<std::string>& sets,
         const std::vector<std::string>& sets_a, const std::vector<std::string>& sets_b, const std::string& pairing,
         int threads, const std::string& max_memory, const std::string& fit, const std::string& report,
         bool no_maps, const std::string& corr) {
        workflow::CompareArgs a;
        a.inputs = inputs;
        a.labels = labels;
        a.reference = reference;
        a.alphas = join(alphas);
        a.output = output;
        a.format = "json";
        a.sets = sets;
        a.sets_a = sets_a;
        a.sets_b = sets_b;
        a.pairing = pairing;
        a.corr = corr;
        a.threads = threads;
        a.max_memory = max_memory;
        a.fit = fit;
        a.report = report;
        a.no_maps = no_maps;
        a.command_line = "dvrdiff.run_compare (Python)";
        return printed([&](std::ostream& out) { workflow::run_compare(a, out); }, true, "compare");
      },
      py::arg("inputs"), py::arg("labels"), py::arg("reference"), py::arg("alphas"), py::arg("output"),
      py::arg("sets"), py::arg("sets_a"), py::arg("sets_b"), py::arg("pairing"), py::arg("threads"),
      py::arg("max_memory"), py::arg("fit"), py::arg("report"), py::arg("no_maps"), py::arg("corr"));

  m.def("_studies", []() {
    py::list out;
    for (const auto& e : workflow::embedded_studies()) {
      const workflow::Study s = workflow::parse_study(std::string(e.text), "study " + std::string(e.name));
      py::dict d;
      d["name"] = s.name;
      d["title"] = s.title;
      d["paper"] = s.paper;
      d["images"] = s.images.size();
      d["comparisons"] = s.comparisons.size();
      d["maps"] = s.maps.size();
      out.append(d);
    }
    return out;
  });
  m.def("_study_text", [](const std::string& name) {
    for (const auto& e : workflow::embedded_studies())
      if (e.name == name) return std::string(e.text);
    throw Error(ErrorKind::Usage, "study \"" + name + "\": no such built-in study (" + workflow::names_of_studies() + ")");
  });
  m.def(
      "_run_study",
      [](const std::string& study, const std::string& output, double scale, const std::vector<std::string>& only,
         int threads, const std::string& max_memory, const std::string& fit, const std::string& report) {
        workflow::StudyRunArgs a;
        a.study = study;
        a.output = output;
        a.scale = scale;
        a.only = only;
        a.threads = threads;
        a.max_memory = max_memory;
        a.fit = fit;
        a.report = report;
        return printed([&](std::ostream& out) { workflow::run_study(a, out); }, false, "study run");
      },
      py::arg("study"), py::arg("output"), py::arg("scale"), py::arg("only"), py::arg("threads"),
      py::arg("max_memory"), py::arg("fit"), py::arg("report"));
  m.def(
      "_run_accuracy",
      [](const std::string& spec, const std::vector<std::pair<std::string, py::object>>& vary,
         const std::string& reference, const std::vector<std::string>& sets, const std::string& output, int repeats,
         int threads, const std::string& max_memory, const std::vector<double>& alphas) {
        workflow::AccuracyArgs a;
        a.spec = spec;
        for (const auto& [key, values] : vary) {
          workflow::Variation v;
          v.key = key;
          const Json j = from_python(values, "vary " + key);
          if (!j.is_array() || j.empty())
            throw Error(ErrorKind::Usage, "vary " + key + ": " + json_brief(j) + " (expected a list of values)");
          for (const Json& e : j) v.values.push_back(e);
          a.vary.push_back(std::move(v));
        }
        a.reference = reference;
        a.sets = sets;
        a.output = output;
        a.repeats = repeats;
        a.threads = threads;
        a.max_memory = max_memory;
        a.format = "json";
        a.alphas = alphas;
        return printed([&](std::ostream& out) { workflow::run_accuracy(a, out); }, true, "study accuracy");
      },
      py::arg("spec"), py::arg("vary"), py::arg("reference"), py::arg("sets"), py::arg("output"), py::arg("repeats"),
      py::arg("threads"), py::arg("max_memory"), py::arg("alphas"));
}

}  // namespace dvrdiff::python
