// Frames, sample records and render().
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "base/error.hpp"
#include "specs/spec_json.hpp"
#include "io/png.hpp"
#include "python/bindings.hpp"
#include "render/render.hpp"

namespace dvrdiff::python {

Image image_from_array(const py::array& array, const std::string& what) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 3 || (a.shape(2) != 4 && a.shape(2) != 3) || a.shape(0) < 1 || a.shape(1) < 1)
    throw Error(ErrorKind::Usage, what + ": an array of shape " +
                                      py::str(array.attr("shape")).cast<std::string>() +
                                      " (expected height x width x 4, or x 3 for opaque RGB)");
  if (a.shape(0) > 16384 || a.shape(1) > 16384)
    throw Error(ErrorKind::Usage, what + ": " + std::to_string(a.shape(1)) + "x" + std::to_string(a.shape(0)) +
                                      " pixels (expected at most 16384 per side)");
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  const int c = static_cast<int>(a.shape(2));
  Image image(w, h);
  const float* p = a.data();
  for (std::size_t i = 0; i < image.pixel_count(); ++i, p += c)
    image.pixels()[i] = Rgba{p[0], p[1], p[2], c == 4 ? p[3] : 1.0f};
  return image;
}

namespace {

std::shared_ptr<PyFrame> render_frame(const Spec& spec, const std::shared_ptr<Volume>& volume,
                                      bool records, double records_alpha, int threads,
                                      std::uint64_t max_record_bytes, const std::string& source,
                                      int simd_lanes, std::array<int, 2> rows) {
  auto out = std::make_shared<PyFrame>();
  RenderOptions options;
  options.records = records;
  options.records_alpha = records_alpha;
  options.threads = threads;
  options.simd_lanes = simd_lanes;
  options.max_record_bytes = max_record_bytes;
  options.rows = rows;
  {
    py::gil_scoped_release release;
    out->frame = volume ? render(spec, *volume, options) : render(spec, options);
  }
  out->spec = spec;
  out->spec_json = dump_spec(spec);
  out->source = source;
  out->records_alpha = records ? records_alpha : 1.0;
  out->background = {static_cast<float>(spec.scene.background[0]), static_cast<float>(spec.scene.background[1]),
                     static_cast<float>(spec.scene.background[2])};
  return out;
}

}  // namespace

void bind_frame(py::module_& m) {
  // Records as a NumPy structured array, field for field (docs/python.md).
  PYBIND11_NUMPY_DTYPE(SampleRecord, t0, t1, scalar, r, g, b, alpha, alpha_raw, accumulated_alpha, source);
  py::class_<SampleRecords>(m, "Records")
      .def_property_readonly_static("dtype", [](const py::object&) { return py::dtype::of<SampleRecord>(); })
      .def_property_readonly("width", &SampleRecords::width)
      .def_property_readonly("height", &SampleRecords::height)
      .def_property_readonly("total", &SampleRecords::total)
      .def("__len__", &SampleRecords::total)
      .def_property_readonly("offsets", [](py::object self) {
        const auto& r = self.cast<const SampleRecords&>();
        return view(r.offsets().data(), {static_cast<py::ssize_t>(r.offsets().size())},
                    {sizeof(std::uint64_t)}, self);
      })
      .def_property_readonly("data", [](py::object self) {
        const auto& r = self.cast<const SampleRecords&>();
        return view(r.records().data(), {static_cast<py::ssize_t>(r.total())}, {sizeof(SampleRecord)}, self);
      })
      .def("__eq__", [](const SampleRecords& a, const SampleRecords& b) { return bitwise_equal(a, b); })
      .def_static("_from_counts",
                  [](int width, int height, py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast> counts,
                     py::array_t<SampleRecord, py::array::c_style> data) {
                    if (width < 0 || height < 0)
                      throw Error(ErrorKind::Usage, "Records: negative size");
                    std::vector<SampleRecord> records(data.data(), data.data() + data.size());
                    return SampleRecords::from_counts(
                        width, height, std::span<const std::uint32_t>(counts.data(), counts.size()),
                        std::move(records));
                  });

  py::class_<PyFrame, std::shared_ptr<PyFrame>>(m, "Frame")
      .def_property_readonly("width", [](const PyFrame& f) { return f.frame.image.width(); })
      .def_property_readonly("height", [](const PyFrame& f) { return f.frame.image.height(); })
      .def_property_readonly("image", [](py::object self) {
        const Image& im = self.cast<const PyFrame&>().frame.image;
        const py::ssize_t f = sizeof(float);
        return view(&im.pixels().data()->r, {im.height(), im.width(), 4}, {f * 4 * im.width(), f * 4, f}, self);
      })
      .def_property_readonly(
          "records", [](const PyFrame& f) -> const SampleRecords* { return f.frame.records ? &*f.frame.records : nullptr; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("records_alpha", [](const PyFrame& f) { return f.records_alpha; })
      .def_property_readonly("records_complete_to", [](const PyFrame& f) {
        return map_array(f.frame.records_complete_to, f.frame.image.width(), f.frame.image.height());
      })
      .def_property_readonly("spec", [](const PyFrame& f) { return f.spec; })
      .def_property_readonly("spec_json", [](const PyFrame& f) { return f.spec_json; })
      .def_property_readonly("source", [](const PyFrame& f) { return f.source; })
      .def_property_readonly("background", [](const PyFrame& f) { return f.background; })
      .def_property_readonly("stats", [](const PyFrame& f) { return to_python(f.frame.stats.to_json()); })
      .def("channel", [](const PyFrame& f, const std::string& name) -> py::object {
        const ExtraChannel* c = f.frame.image.find_channel(name);
        if (c == nullptr) return py::none();
        return map_array(c->values, f.frame.image.width(), f.frame.image.height());
      })
      .def_property_readonly("channels", [](const PyFrame& f) {
        std::vector<std::string> names;
        for (const ExtraChannel& c : f.frame.image.channels()) names.push_back(c.name);
        return names;
      })
      .def("rgb", [](const PyFrame& f, std::optional<std::array<float, 3>> background) {
        const Image& im = f.frame.image;
        const auto bg = background.value_or(f.background);
        py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(im.height()), static_cast<py::ssize_t>(im.width()),
                                       py::ssize_t{3}});
        std::uint8_t* o = out.mutable_data();
        for (std::size_t i = 0; i < im.pixel_count(); ++i, o += 3) {
          const auto c = to_rgb8_over(im.pixels()[i], bg);
          o[0] = c[0], o[1] = c[1], o[2] = c[2];
        }
        return out;
      }, py::arg("background") = py::none())
      .def("png", [](const PyFrame& f, std::optional<std::array<float, 3>> background) {
        const std::string bytes = io::encode_png(f.frame.image, background.value_or(f.background), f.spec_json);
        return py::bytes(bytes);
      }, py::arg("background") = py::none());

  m.def(
      "_render",
      [](const Spec& spec, std::shared_ptr<Volume> volume, bool records, double records_alpha, int threads,
         std::uint64_t max_record_bytes, const std::string& source, int simd_lanes, std::array<int, 2> rows) {
        return render_frame(spec, volume, records, records_alpha, threads, max_record_bytes, source, simd_lanes, rows);
      },
      py::arg("spec"), py::arg("volume"), py::arg("records"), py::arg("records_alpha"), py::arg("threads"),
      py::arg("max_record_bytes"), py::arg("source"), py::arg("simd_lanes") = 0,
      py::arg("rows") = std::array<int, 2>{0, 0});
  m.def("_frame_from_image", [](const py::array& image, const std::optional<Spec>& spec, const std::string& source) {
    auto out = std::make_shared<PyFrame>();
    out->frame.image = image_from_array(image, "image");
    if (spec) {
      out->spec = *spec;
      out->spec_json = dump_spec(*spec);
      for (int c = 0; c < 3; ++c) out->background[c] = static_cast<float>(spec->scene.background[c]);
    }
    out->source = source;
    return out;
  });
  m.def("_volpack_available", &volpack_available);
}

}  // namespace dvrdiff::python
