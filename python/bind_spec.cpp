// Errors, JSON, volumes and specs.
#include <pybind11/stl.h>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "model/volume.hpp"
#include "data/generators.hpp"
#include "data/volume_file.hpp"
#include "python/bindings.hpp"
#include "render/advice.hpp"

namespace dvrdiff::python {

py::object to_python(const Json& json) {
  return py::module_::import("json").attr("loads")(json_dump(json));
}

Json from_python(const py::handle& object, const std::string& what) {
  const std::string text = py::module_::import("json")
                               .attr("dumps")(object, py::arg("allow_nan") = false)
                               .cast<std::string>();
  return parse_json_text(text, what);
}

void bind_errors(py::module_& m) {
  // dvrdiff::Error becomes the exception class of its kind, defined in dvrdiff/_errors.py:
  // the same one-line message, with .kind and .exit_code.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const char* names[] = {"UsageError", "SpecError", "InputError", "OutputError", "InternalError", "SizeError"};
      const py::object cls =
          py::module_::import("dvrdiff._errors").attr(names[static_cast<int>(e.kind())]);
      PyErr_SetObject(cls.ptr(), cls(e.what()).ptr());
    }
  });
  m.def("_exit_code", [](int kind) { return exit_code(static_cast<ErrorKind>(kind)); });
}

namespace {

std::string scalar_name(ScalarType t) {
  for (const auto& e : kScalarTypes)
    if (t == e.value) return std::string(e.name);
  return "float32";
}

// The sample type a NumPy dtype is kept as: the four a file may hold, float32 for any other
// real number type (converted as NumPy converts it).
ScalarType dtype_source_type(const py::dtype& dt, const std::string& what) {
  const char kind = dt.kind();
  const auto size = dt.itemsize();
  if (kind == 'u' && size == 1) return ScalarType::U8;
  if (kind == 'u' && size == 2) return ScalarType::U16;
  if (kind == 'i' && size == 2) return ScalarType::I16;
  if (kind == 'u' || kind == 'i' || kind == 'f' || kind == 'b') return ScalarType::F32;
  throw Error(ErrorKind::Usage, what + ": dtype " + py::str(py::handle(dt)).cast<std::string>() +
                                    " (expected an integer, boolean or real floating-point array)");
}

Volume volume_from_array(const py::handle& object, const std::array<double, 3>& spacing,
                         const std::array<double, 3>& origin, const std::string& axes) {
  if (axes != "xyz" && axes != "zyx")
    throw Error(ErrorKind::Usage, "axes: \"" + axes + "\" (expected \"xyz\": array[x, y, z], or \"zyx\": array[z, y, x])");
  py::array array = py::module_::import("numpy").attr("asarray")(object);
  if (array.ndim() != 3)
    throw Error(ErrorKind::Usage, "Volume: an array of " + std::to_string(array.ndim()) +
                                      " dimensions (expected 3: x, y, z)");
  const ScalarType type = dtype_source_type(array.dtype(), "Volume");
  if (axes == "zyx") array = array.attr("transpose")();
  // Fortran order of shape (nx, ny, nz) is our memory order, x fastest; 8- and 16-bit
  // integers are kept as they are, anything else becomes float32.
  auto take = [&](auto tag) {
    using T = decltype(tag);
    const auto f = py::array_t<T, py::array::f_style | py::array::forcecast>::ensure(array);
    if (!f) throw py::error_already_set();
    const Dims dims{f.shape(0), f.shape(1), f.shape(2)};
    checked_sample_count(dims, "Volume");
    return Volume(dims, std::vector<T>(f.data(), f.data() + f.size()), spacing, origin, type);
  };
  switch (type) {
    case ScalarType::U8: return take(std::uint8_t{});
    case ScalarType::U16: return take(std::uint16_t{});
    case ScalarType::I16: return take(std::int16_t{});
    case ScalarType::F32: break;
  }
  return take(float{});
}

}  // namespace

void bind_volume(py::module_& m) {
  py::class_<Volume, std::shared_ptr<Volume>>(m, "Volume")
      .def(py::init([](const py::handle& array, std::array<double, 3> spacing, std::array<double, 3> origin,
                       const std::string& axes) {
             return std::make_shared<Volume>(volume_from_array(array, spacing, origin, axes));
           }),
           py::arg("array"), py::kw_only(), py::arg("spacing") = std::array<double, 3>{1, 1, 1},
           py::arg("origin") = std::array<double, 3>{0, 0, 0}, py::arg("axes") = "xyz")
      .def_property_readonly("dims", [](const Volume& v) { return v.dims(); })
      .def_property_readonly("spacing", [](const Volume& v) { return v.spacing(); })
      .def_property_readonly("origin", [](const Volume& v) { return v.origin(); })
      .def_property_readonly("rectilinear", [](const Volume& v) { return v.grid() == GridKind::Rectilinear; })
      .def_property_readonly("coordinates", [](const Volume& v) { return v.coordinates(); })
      .def_property_readonly("source_type", [](const Volume& v) { return scalar_name(v.source_type()); })
      .def_property_readonly("range", [](const Volume& v) { return std::make_pair(v.range().min, v.range().max); })
      .def_property_readonly("values", [](py::object self) {
        // A view in the stored type (uint8, uint16, int16 or float32): no copy.
        const Volume& v = self.cast<const Volume&>();
        const auto& d = v.dims();
        return v.visit([&](auto samples) {
          const py::ssize_t f = sizeof(samples[0]);
          return view(samples.data(), {d[0], d[1], d[2]}, {f, f * d[0], f * d[0] * d[1]}, self);
        });
      })
      .def_property_readonly("nbytes", &Volume::sample_bytes);

  m.def("_load_volume",
        [](const std::string& path, const std::string& format, const std::optional<std::string>& type,
           std::optional<std::array<std::int64_t, 3>> dims, const std::string& endian,
           std::int64_t header_bytes, std::optional<std::array<double, 3>> spacing,
           std::optional<std::array<double, 3>> origin, bool allow_nonfinite) {
          // Through the spec's reader, so that every option is checked as scene.volume is.
          Json file = {{"file", path}, {"format", format}};
          if (type) file["type"] = *type;
          if (dims) file["dims"] = *dims;
          if (endian != "little") file["endian"] = endian;
          if (header_bytes != 0) file["header_bytes"] = header_bytes;
          if (spacing) file["spacing"] = *spacing;
          if (origin) file["origin"] = *origin;
          if (allow_nonfinite) file["allow_nonfinite"] = true;
          const Spec spec = spec_from_json(Json{{"scene", {{"volume", file}}}});
          py::gil_scoped_release release;
          return std::make_shared<Volume>(data::read_volume(spec.scene.volume.file));
        });
  m.def("_make_volume", [](const Spec& spec) {
    py::gil_scoped_release release;
    return std::make_shared<Volume>(data::make_volume(spec.scene.volume));
  });
}

void bind_spec(py::module_& m) {
  py::class_<Spec>(m, "Spec")
      .def("json", [](const Spec& s) { return dump_spec(s); })
      .def("to_dict", [](const Spec& s) { return to_python(to_json(s)); })
      .def_property_readonly("preset", [](const Spec& s) { return s.algorithm.preset; })
      .def_property_readonly("width", [](const Spec& s) { return s.image.width; })
      .def_property_readonly("height", [](const Spec& s) { return s.image.height; })
      .def("__eq__", [](const Spec& a, const Spec& b) { return a == b; })
      .def("__copy__", [](const Spec& s) { return s; })
      .def("__deepcopy__", [](const Spec& s, py::dict) { return s; });

  m.def("_load_spec", [](const std::string& source, const std::vector<std::string>& sets) {
    return load_spec(source, sets);
  });
  m.def("_spec_from_dict", [](const py::handle& object, const std::vector<std::string>& sets) {
    return spec_from_layers(from_python(object, "spec dict"), "spec dict", sets);
  });
  m.def("_spec_with", [](const Spec& base, const std::vector<std::string>& sets) {
    return spec_from_layers(to_json(base), "spec", sets);
  });
  m.def("_presets", []() {
    py::list out;
    for (const PresetInfo& p : preset_infos()) {
      py::dict d;
      d["name"] = std::string(p.name);
      d["citation"] = std::string(p.citation);
      d["description"] = std::string(p.description);
      d["notes"] = std::string(p.notes);
      out.append(d);
    }
    return out;
  });
  m.def("_fit_tf", [](const Spec& spec, const Volume& volume, const std::string& mode) {
    Spec fitted = spec;
    const std::string what = fit_transfer_function(fitted, summarize_values(volume), parse_fit_mode(mode, "mode"));
    return std::make_pair(fitted, what);
  });
  m.def("_advise", [](const Spec& spec, const std::optional<std::shared_ptr<Volume>>& volume) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const Advice& a : advise(spec)) out.emplace_back(a.key, a.text);
    if (volume && *volume)
      for (const Advice& a : advise(spec, **volume)) out.emplace_back(a.key, a.text);
    return out;
  });
  m.def("_value_summary", [](const Volume& volume) {
    const ValueSummary s = summarize_values(volume);
    py::dict d;
    d["min"] = s.min;
    d["max"] = s.max;
    d["p1"] = s.p1;
    d["p50"] = s.p50;
    d["p99"] = s.p99;
    d["finite"] = s.finite;
    return d;
  });
}

}  // namespace dvrdiff::python
