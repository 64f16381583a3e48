// Our files from Python: flat EXR, deep-EXR sample records, PNG.
#include <pybind11/stl.h>

#include <filesystem>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"
#include "io/png.hpp"
#include "metrics/metrics.hpp"
#include "python/bindings.hpp"

namespace dvrdiff::python {

namespace {

namespace fs = std::filesystem;

// The spec embedded in a file, when it resolves (a file written by another version may carry
// one that does not: the frame then has its spec text only).
void take_spec(PyFrame& f, const std::string& spec_json, const std::string& path) {
  f.spec_json = spec_json;
  if (spec_json.empty()) return;
  try {
    f.spec = spec_from_layers(Json::parse(spec_json), path);
    for (int c = 0; c < 3; ++c) f.background[c] = static_cast<float>(f.spec->scene.background[c]);
    if (f.spec->reconstruction.termination < 1) f.records_alpha = f.spec->reconstruction.termination;
  } catch (const std::exception&) {
    f.spec.reset();
  }
}

}  // namespace

void bind_io(py::module_& m) {
  // A frame from files: a flat EXR, a deep EXR, or both (image, records); a deep EXR alone
  // gives the image its records composite to.
  m.def("_load_frame", [](const std::vector<std::string>& paths) {
    auto out = std::make_shared<PyFrame>();
    std::optional<Image> image;
    std::string shown;
    for (const std::string& path : paths) {
      shown += (shown.empty() ? "" : "+") + path;
      if (!fs::exists(path)) throw Error(ErrorKind::Input, path + ": no such file");
      if (io::image_magic(path) != io::Magic::Exr)
        throw Error(ErrorKind::Input, path + ": not an OpenEXR file (expected a flat or deep EXR)");
      py::gil_scoped_release release;
      if (io::inspect_image_file(path).kind == io::FileKind::DeepExr) {
        io::DeepExr d = io::read_deep_exr(path);
        if (out->spec_json.empty()) take_spec(*out, d.spec_json, path);
        out->frame.records = std::move(d.records);
      } else {
        io::ExrImage e = io::read_exr(path);
        if (!e.spec_json.empty()) take_spec(*out, e.spec_json, path);
        image = std::move(e.image);
      }
    }
    if (image) {
      out->frame.image = std::move(*image);
    } else if (out->frame.records) {
      out->frame.image = metrics::flatten_records(
          *out->frame.records, out->spec ? out->spec->optical_model : OpticalModel::EmissionAbsorption);
    }
    const auto& r = out->frame.records;
    if (r && (r->width() != out->frame.image.width() || r->height() != out->frame.image.height()))
      throw Error(ErrorKind::Input, shown + ": the image is " + std::to_string(out->frame.image.width()) + "x" +
                                        std::to_string(out->frame.image.height()) + " but the records are " +
                                        std::to_string(r->width()) + "x" + std::to_string(r->height()));
    out->source = shown;
    return out;
  });
  m.def("_write_exr", [](const PyFrame& f, const std::string& path) {
    py::gil_scoped_release release;
    io::write_exr(f.frame.image, path, f.spec_json);
  });
  m.def("_write_records", [](const SampleRecords& r, const std::string& path, const std::string& spec_json) {
    py::gil_scoped_release release;
    io::write_deep_exr(r, path, spec_json);
  });
  m.def("_write_png", [](const PyFrame& f, const std::string& path, std::optional<std::array<float, 3>> background) {
    py::gil_scoped_release release;
    io::write_png(f.frame.image, background.value_or(f.background), path, f.spec_json);
  });
  m.def("_read_png", [](const std::string& path) {
    io::PngImage p;
    {
      py::gil_scoped_release release;
      p = io::read_png(path);
    }
    py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(p.height), static_cast<py::ssize_t>(p.width),
                                 py::ssize_t{3}});
    std::copy(p.rgb.begin(), p.rgb.end(), a.mutable_data());
    return std::make_pair(a, p.spec_json);
  });
  m.def("_read_records", [](const std::string& path) {
    py::gil_scoped_release release;
    io::DeepExr d = io::read_deep_exr(path);
    return std::make_pair(std::move(d.records), d.spec_json);
  });
}

}  // namespace dvrdiff::python
