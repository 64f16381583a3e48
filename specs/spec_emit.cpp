// Spec -> JSON (the complete resolved spec; only the items of the chosen variants), and
// the layering of JSON patches (preset <- file <- --set).
#include <algorithm>

#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

template <class E>
Json name_of(std::span<const EnumEntry<E>> table, E value) {
  return std::string(enum_name(table, value));
}

Json vec(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }

template <std::size_t N>
Json points(const std::vector<std::array<double, N>>& pts) {
  Json out = Json::array();
  for (const auto& p : pts) {
    Json row = Json::array();
    for (double x : p) row.push_back(x);
    out.push_back(row);
  }
  return out;
}

Json volume_json(const VolumeSpec& v) {
  Json j = Json::object();
  if (v.source == VolumeSource::Generator) {
    const GeneratorParams& g = v.generator;
    j["generator"] = name_of<Generator>(kGenerators, g.generator);
    switch (g.generator) {
      case Generator::Checkerboard:
        j["n"] = g.n;
        j["d"] = g.d;
        j["rule"] = name_of<CheckerRule>(kCheckerRules, g.rule);
        break;
      case Generator::Ramp:
        j["n"] = g.n;
        j["axis"] = name_of<RampAxis>(kRampAxes, g.axis);
        break;
      case Generator::MarschnerLobb:
        j["n"] = g.n;
        j["fm"] = g.fm;
        j["alpha"] = g.alpha;
        j["lattice"] = name_of<Lattice>(kLattices, g.lattice);
        break;
      case Generator::VfCheckerboard: {
        j["block_size"] = g.block_size;
        Json blocks = Json::array();
        for (const auto& b : g.blocks)
          blocks.push_back({{"d", b.d}, {"step", b.step}});
        j["blocks"] = blocks;
        break;
      }
    }
    if (g.generator != Generator::MarschnerLobb) {
      j["low"] = g.low;
      j["high"] = g.high;
    }
  } else {
    const FileParams& f = v.file;
    j["file"] = f.path;
    j["format"] = name_of<VolumeFormat>(kVolumeFormats, f.format);
    if (resolve_volume_format(f) == VolumeFormat::Raw) {
      j["type"] = name_of<ScalarType>(kScalarTypes, f.type);
      j["endian"] = name_of<Endian>(kEndians, f.endian);
      j["dims"] = Json::array({f.dims[0], f.dims[1], f.dims[2]});
      j["header_bytes"] = f.header_bytes;
    }
    if (f.spacing) j["spacing"] = vec(*f.spacing);
    if (f.origin) j["origin"] = vec(*f.origin);
    j["allow_nonfinite"] = f.allow_nonfinite;
  }
  return j;
}

Json filter_json(const FilterSpec& f) {
  Json j = {{"filter", name_of<FilterKind>(kFilterKinds, f.kind)}};
  if (f.kind == FilterKind::Tmf) {
    j["continuity"] = f.continuity;
    j["ef"] = f.ef;
    j["interpolating"] = f.interpolating;
    j["parameter"] = f.parameter;
  }
  return j;
}

Json sampling_json(const SamplingSpec& s) {
  Json j = {{"pattern", name_of<SamplingPattern>(kSamplingPatterns, s.pattern)}};
  switch (s.pattern) {
    case SamplingPattern::Regular:
      j["step"] = s.step;
      j["origin"] = name_of<RegularOrigin>(kRegularOrigins, s.origin);
      j["jitter"] = s.jitter;
      j["jitter_seed"] = s.jitter_seed;
      break;
    case SamplingPattern::CellFace: j["faces"] = name_of<CellFaces>(kCellFaces, s.faces); break;
    case SamplingPattern::VolumeSlicing:
      j["spacing"] = s.spacing;
      j["orientation"] = name_of<SliceOrientation>(kSliceOrientations, s.orientation);
      if (s.orientation == SliceOrientation::View)
        j["first_slice"] = name_of<FirstSlice>(kFirstSlices, s.first_slice);
      break;
    case SamplingPattern::None: break;
  }
  return j;
}

Json footprint_json(const FootprintSpec& f) {
  Json j = {{"profile", name_of<FootprintProfile>(kFootprintProfiles, f.profile)}};
  if (f.profile == FootprintProfile::Gaussian) {
    j["radius"] = f.radius;
    j["sigma"] = f.sigma;
    j["table_size"] = f.table_size;
    j["sheet_buffer"] = f.sheet_buffer;
    j["low_pass"] = f.low_pass;
  }
  return j;
}

Json surface_json(const SurfaceSpec& s) {
  Json j = {{"type", name_of<SurfaceType>(kSurfaceTypes, s.type)}};
  switch (s.type) {
    case SurfaceType::None: break;
    case SurfaceType::Binary:
      j["range"] = Json::array({s.range[0], s.range[1]});
      j["color"] = vec(s.color);
      j["opacity"] = s.opacity;
      break;
    case SurfaceType::IsoValue: {
      j["color"] = vec(s.color);
      Json c = Json::array();
      for (const auto& iso : s.contours)
        c.push_back({{"value", iso.value}, {"thickness", iso.thickness}, {"opacity", iso.opacity}});
      j["contours"] = c;
      break;
    }
    case SurfaceType::RegionBoundary: {
      Json b = Json::array();
      for (const auto& rb : s.boundaries)
        b.push_back({{"value", rb.value}, {"opacity", rb.opacity}, {"color", vec(rb.color)}});
      j["boundaries"] = b;
      break;
    }
  }
  return j;
}

Json lighting_json(const LightingSpec& l) {
  if (l.model == LightingModel::None) return "none";
  return {{"model", name_of<LightingModel>(kLightingModels, l.model)},
          {"ambient", l.ambient},
          {"diffuse", l.diffuse},
          {"specular", l.specular},
          {"shininess", l.shininess},
          {"two_sided", l.two_sided},
          {"depth_cue", Json::array({l.depth_cue[0], l.depth_cue[1]})}};
}

// Objects whose items depend on one key (the variant): when a patch changes that key, the
// base's variant-specific items are dropped before merging (see merge_spec_patch()).
const SpecVariant kSpecVariants[] = {
    {"view", "projection", {"parallel_extent", "fov"}},
    {"reconstruction.interpolation", "filter", {"continuity", "ef", "interpolating", "parameter"}},
    {"reconstruction.sampling", "pattern",
     {"step", "origin", "jitter", "jitter_seed", "faces", "spacing", "orientation", "first_slice"}},
    {"reconstruction.footprint", "profile",
     {"radius", "sigma", "table_size", "sheet_buffer", "low_pass"}},
    {"classification.surface", "type", {"range", "color", "opacity", "contours", "boundaries"}},
    {"gradient", "method", {"centdiff_scale", "continuity", "ef", "parameter"}},
    {"color_lighting", "integration", {"constant"}},
    {"color_lighting.lighting", "model",
     {"ambient", "diffuse", "specular", "shininess", "two_sided", "depth_cue"}},
    {"color_lighting.opacity_correction", "convention", {"unit"}},
};

Json merge_at(Json base, const Json& patch, const std::string& path) {
  if (!patch.is_object() || !base.is_object()) return patch;
  // A volume given by a new generator or file starts afresh.
  if (path == "scene.volume" && (patch.contains("generator") || patch.contains("file")))
    return patch;
  for (const SpecVariant& rule : kSpecVariants) {
    if (rule.path != path) continue;
    const auto p = patch.find(std::string(rule.key));
    const auto b = base.find(std::string(rule.key));
    if (p != patch.end() && (b == base.end() || *b != *p))
      for (std::string_view item : rule.variant_items) base.erase(std::string(item));
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    const std::string child = path.empty() ? it.key() : path + "." + it.key();
    const auto b = base.find(it.key());
    if (b != base.end())
      *b = merge_at(*b, *it, child);
    else
      base[it.key()] = *it;
  }
  return base;
}

}  // namespace

Json to_json(const Spec& s) {
  Json lights = Json::array();
  for (const auto& l : s.scene.lights) {
    Json lj = Json::object();
    lj["direction"] = l.direction ? vec(*l.direction) : Json("view");
    lj["color"] = vec(l.color);
    lights.push_back(lj);
  }
  Json view = {{"projection", name_of<Projection>(kProjections, s.view.projection)},
               {"units", name_of<ViewUnits>(kViewUnits, s.view.units)},
               {"eye", vec(s.view.eye)},
               {"look_at", vec(s.view.look_at)},
               {"up", vec(s.view.up)}};
  if (s.view.projection == Projection::Parallel)
    view["parallel_extent"] = s.view.parallel_extent;
  else
    view["fov"] = s.view.fov;

  const ReconstructionSpec& r = s.reconstruction;
  const ClassificationSpec& c = s.classification;
  const GradientSpec& g = s.gradient;
  Json gradient = {{"method", name_of<GradientMethod>(kGradientMethods, g.method)}};
  if (g.method == GradientMethod::CentralDifference) gradient["centdiff_scale"] = g.centdiff_scale;
  if (g.method == GradientMethod::Filter) {
    gradient["continuity"] = g.continuity;
    gradient["ef"] = g.ef;
    gradient["parameter"] = g.parameter;
  }
  gradient["boundary"] = name_of<Boundary>(kBoundaries, g.boundary);
  gradient["units"] = name_of<GradientUnits>(kGradientUnits, g.units);

  const ColorLightingSpec& cl = s.color_lighting;
  Json color_lighting = {
      {"integration", name_of<ColorIntegration>(kColorIntegrations, cl.integration)}};
  if (cl.integration == ColorIntegration::Constant) color_lighting["constant"] = cl.constant;
  color_lighting["direction"] = name_of<CompositingDirection>(kCompositingDirections, cl.direction);
  color_lighting["composite_color"] = name_of<CompositeColor>(kCompositeColors, cl.composite_color);
  color_lighting["equation"] = name_of<CompositingEquation>(kCompositingEquations, cl.equation);
  color_lighting["lighting"] = lighting_json(cl.lighting);
  color_lighting["opacity_precision"] =
      name_of<OpacityPrecision>(kOpacityPrecisions, cl.opacity_precision);
  Json correction = {
      {"convention", name_of<OpacityCorrection>(kOpacityCorrections, cl.opacity_correction)}};
  if (cl.opacity_correction != OpacityCorrection::None) correction["unit"] = cl.correction_unit;
  color_lighting["opacity_correction"] = correction;

  Json j = Json::object();
  j["scene"] = {{"volume", volume_json(s.scene.volume)},
                {"background", vec(s.scene.background)},
                {"lights", lights}};
  j["view"] = view;
  j["optical_model"] = name_of<OpticalModel>(kOpticalModels, s.optical_model);
  j["image"] = {{"width", s.image.width},
                {"height", s.image.height},
                {"supersampling", s.image.supersampling}};
  j["reconstruction"] = {{"geometry", name_of<GeometryRule>(kGeometryRules, r.geometry)},
                         {"data_location", name_of<DataLocation>(kDataLocations, r.data_location)},
                         {"boundary", name_of<Boundary>(kBoundaries, r.boundary)},
                         {"interpolation", filter_json(r.interpolation)},
                         {"sampling", sampling_json(r.sampling)},
                         {"termination", r.termination},
                         {"footprint", footprint_json(r.footprint)},
                         {"macrocell_size", r.macrocell_size}};
  j["classification"] = {
      {"color_domain", name_of<ColorDomain>(kColorDomains, c.color_domain)},
      {"opacity", points<2>(c.opacity)},
      {"color", points<4>(c.color)},
      {"surface", surface_json(c.surface)},
      {"combine", name_of<SurfaceCombine>(kSurfaceCombines, c.combine)},
      {"gradient_scaling", points<2>(c.gradient_scaling)},
      {"gradient_scaling_target", name_of<ScalingTarget>(kScalingTargets, c.gradient_scaling_target)}};
  j["gradient"] = gradient;
  j["pipeline_order"] = name_of<PipelineOrder>(kPipelineOrders, s.pipeline_order);
  j["color_lighting"] = color_lighting;
  j["algorithm"] = {{"engine", name_of<Engine>(kEngines, s.algorithm.engine)},
                    {"preset", s.algorithm.preset.empty() ? Json(nullptr) : Json(s.algorithm.preset)},
                    {"empty_space_bounds", s.algorithm.empty_space_bounds}};
  if (s.algorithm.engine == Engine::Volpack)
    j["algorithm"]["volpack_mode"] = name_of<VolpackMode>(kVolpackModes, s.algorithm.volpack_mode);
  return j;
}

std::string pretty_json(const Json& j, int indent) {
  // Objects one key a line; arrays of scalars (or of arrays of scalars) on one line.
  auto flat = [](const Json& a) {
    for (const auto& e : a)
      if (e.is_object() || (e.is_array() && !std::all_of(e.begin(), e.end(), [](const Json& x) {
                              return x.is_primitive();
                            })))
        return false;
    return true;
  };
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const std::string close(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    if (j.empty()) return "{}";
    std::string out = "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + json_dump(Json(it.key()), -1, true) + ": " + pretty_json(*it, indent + 2);
    }
    return out + "\n" + close + "}";
  }
  if (j.is_array() && !flat(j)) {
    std::string out = "[\n";
    for (std::size_t i = 0; i < j.size(); ++i)
      out += pad + pretty_json(j[i], indent + 2) + (i + 1 < j.size() ? ",\n" : "\n");
    return out + close + "]";
  }
  std::string out = json_dump(j, -1, true);
  if (j.is_array()) {  // "[1,2]" -> "[1, 2]"
    std::string spaced;
    bool in_string = false;
    for (char c : out) {
      if (c == '"' && (spaced.empty() || spaced.back() != '\\')) in_string = !in_string;
      spaced += c;
      if (c == ',' && !in_string) spaced += ' ';
    }
    out = spaced;
  }
  return out;
}

std::string dump_spec(const Spec& spec) { return pretty_json(to_json(spec), 0) + "\n"; }

std::span<const SpecVariant> spec_variants() noexcept { return kSpecVariants; }

Json merge_spec_patch(Json base, const Json& patch) {
  return merge_at(std::move(base), patch, "");
}

Json parse_set_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error(ErrorKind::Usage, "expected path.to.key=value");
  const std::string path(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  // A value that is not JSON is the string itself.
  const Json value = parse_json_text(text, path, /*string_if_invalid=*/true);
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (keys.back().empty())
      throw Error(ErrorKind::Usage, "empty key in \"" + path + "\"");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  Json patch = value;
  for (auto k = keys.rbegin(); k != keys.rend(); ++k) patch = Json{{*k, patch}};
  return patch;
}

}  // namespace dvrdiff
