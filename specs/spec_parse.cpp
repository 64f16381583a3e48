// JSON -> Spec. Each group has one function; every key a group may hold is looked up, so
// ObjectReader::finish() can name unknown keys and suggest the closest valid one.
#include <algorithm>

#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

Vec3 read_vec3(ObjectReader& o, std::string_view key, const Vec3& fallback) {
  const Json* v = o.get(key);
  if (!v) return fallback;
  const auto n = json_numbers(*v, o.key_path(key), 3, 3);
  return {n[0], n[1], n[2]};
}

// A colour: three numbers, or one number for grey.
Vec3 read_color(ObjectReader& o, std::string_view key, const Vec3& fallback) {
  const Json* v = o.get(key);
  if (!v) return fallback;
  if (v->is_number()) {
    const double g = json_number(*v, o.key_path(key));
    return {g, g, g};
  }
  const auto n = json_numbers(*v, o.key_path(key), 3, 3);
  return {n[0], n[1], n[2]};
}

template <std::size_t N>
std::vector<std::array<double, N>> read_points(ObjectReader& o, std::string_view key,
                                               const std::vector<std::array<double, N>>& fallback) {
  const Json* v = o.get(key);
  if (!v) return fallback;
  const std::string path = o.key_path(key);
  if (!v->is_array()) fail_value(path, *v, "an array of [value, ...] points");
  std::vector<std::array<double, N>> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto n = json_numbers((*v)[i], path + "[" + std::to_string(i) + "]", N, N);
    std::array<double, N> p{};
    std::copy(n.begin(), n.end(), p.begin());
    out.push_back(p);
  }
  return out;
}

VolumeSpec read_volume_spec(const Json& j, const std::string& path) {
  ObjectReader o(j, path);
  VolumeSpec v;
  const bool is_file = o.has("file");
  const bool is_generator = o.has("generator");
  if (is_file == is_generator)
    throw Error(ErrorKind::Spec, path + ": give exactly one of \"generator\" or \"file\"");
  if (is_generator) {
    v.source = VolumeSource::Generator;
    GeneratorParams& g = v.generator;
    g.generator = o.enumeration<Generator>(kGenerators, "generator", g.generator);
    switch (g.generator) {
      case Generator::Checkerboard:
        g.n = o.integer("n", 3);
        g.d = o.integer("d", 1);
        g.rule = o.enumeration<CheckerRule>(kCheckerRules, "rule", g.rule);
        break;
      case Generator::Ramp:
        g.n = o.integer("n", 4);
        g.axis = o.enumeration<RampAxis>(kRampAxes, "axis", g.axis);
        break;
      case Generator::MarschnerLobb:
        g.n = o.integer("n", 41);
        g.fm = o.number("fm", g.fm);
        g.alpha = o.number("alpha", g.alpha);
        g.lattice = o.enumeration<Lattice>(kLattices, "lattice", g.lattice);
        break;
      case Generator::VfCheckerboard: {
        g.block_size = o.integer("block_size", g.block_size);
        if (const Json* b = o.get("blocks")) {
          const std::string bp = o.key_path("blocks");
          if (!b->is_array() || b->size() != 9) fail_value(bp, *b, "an array of 9 blocks");
          for (std::size_t i = 0; i < 9; ++i) {
            ObjectReader bo((*b)[i], bp + "[" + std::to_string(i) + "]");
            for (const char* key : {"d", "step"}) {
              const auto n = json_numbers(bo.require(key), bo.key_path(key), 3, 3);
              auto& dst = std::string_view(key) == "d" ? g.blocks[i].d : g.blocks[i].step;
              for (int a = 0; a < 3; ++a) dst[a] = json_integer(Json(n[a]), bo.key_path(key));
            }
            bo.finish();
          }
        }
        break;
      }
    }
    if (g.generator != Generator::MarschnerLobb) {
      g.low = o.number("low", g.low);
      g.high = o.number("high", g.high);
    }
  } else {
    v.source = VolumeSource::File;
    FileParams& f = v.file;
    f.path = o.string("file", "");
    f.format = o.enumeration<VolumeFormat>(kVolumeFormats, "format", f.format);
    if (resolve_volume_format(f) == VolumeFormat::Raw) {
      // A file no reader takes is an input error, unless dims say it is raw data.
      if (!o.has("dims")) {
        const std::string unknown =
            unknown_volume_format_message(f, "scene.volume.type and scene.volume.dims");
        if (!unknown.empty()) throw_input_error(unknown);
      }
      f.type = o.enumeration<ScalarType>(kScalarTypes, "type", f.type);
      f.endian = o.enumeration<Endian>(kEndians, "endian", f.endian);
      const auto dims = json_numbers(o.require("dims"), o.key_path("dims"), 3, 3);
      for (int a = 0; a < 3; ++a) f.dims[a] = json_integer(Json(dims[a]), o.key_path("dims"));
      f.header_bytes = o.integer("header_bytes", 0);
    }
    if (o.has("spacing")) f.spacing = read_vec3(o, "spacing", {1, 1, 1});
    if (o.has("origin")) f.origin = read_vec3(o, "origin", {0, 0, 0});
    f.allow_nonfinite = o.boolean("allow_nonfinite", false);
  }
  o.finish();
  return v;
}

SceneSpec read_scene(const Json& j, const SceneSpec& base) {
  ObjectReader o(j, "scene");
  SceneSpec s = base;
  if (const Json* v = o.get("volume")) s.volume = read_volume_spec(*v, "scene.volume");
  s.background = read_color(o, "background", s.background);
  if (const Json* l = o.get("lights")) {
    if (!l->is_array()) fail_value("scene.lights", *l, "an array of lights");
    s.lights.clear();
    for (std::size_t i = 0; i < l->size(); ++i) {
      ObjectReader lo((*l)[i], "scene.lights[" + std::to_string(i) + "]");
      Light light;
      if (const Json* d = lo.get("direction")) {
        if (!(d->is_string() && d->get<std::string>() == "view")) {
          const auto n = json_numbers(*d, lo.key_path("direction"), 3, 3);
          light.direction = Vec3{n[0], n[1], n[2]};
        }
      }
      light.color = read_color(lo, "color", light.color);
      lo.finish();
      s.lights.push_back(light);
    }
  }
  o.finish();
  return s;
}

ViewSpec read_view(const Json& j, const ViewSpec& base) {
  ObjectReader o(j, "view");
  ViewSpec v = base;
  v.projection = o.enumeration<Projection>(kProjections, "projection", v.projection);
  v.units = o.enumeration<ViewUnits>(kViewUnits, "units", v.units);
  v.eye = read_vec3(o, "eye", v.eye);
  v.look_at = read_vec3(o, "look_at", v.look_at);
  v.up = read_vec3(o, "up", v.up);
  if (v.projection == Projection::Parallel)
    v.parallel_extent = o.number("parallel_extent", v.parallel_extent);
  else
    v.fov = o.number("fov", v.fov);
  o.finish();
  return v;
}

ImageSpec read_image(const Json& j, const ImageSpec& base) {
  ObjectReader o(j, "image");
  ImageSpec s = base;
  s.width = o.integer("width", s.width);
  s.height = o.integer("height", s.height);
  s.supersampling = o.integer("supersampling", s.supersampling);
  o.finish();
  return s;
}

FilterSpec read_filter(const Json& j, const std::string& path, const FilterSpec& base) {
  ObjectReader o(j, path);
  FilterSpec f;
  f.kind = o.enumeration<FilterKind>(kFilterKinds, "filter", base.kind);
  if (f.kind == base.kind) f = base;
  if (f.kind == FilterKind::Tmf) {
    f.continuity = o.integer("continuity", f.continuity);
    f.ef = o.integer("ef", f.ef);
    f.interpolating = o.boolean("interpolating", f.interpolating);
    f.parameter = o.number("parameter", f.parameter);
  }
  o.finish();
  return f;
}

SamplingSpec read_sampling(const Json& j, const SamplingSpec& base) {
  ObjectReader o(j, "reconstruction.sampling");
  SamplingSpec s;
  s.pattern = o.enumeration<SamplingPattern>(kSamplingPatterns, "pattern", base.pattern);
  if (s.pattern == base.pattern) s = base;
  switch (s.pattern) {
    case SamplingPattern::Regular:
      s.step = o.number("step", s.step);
      s.origin = o.enumeration<RegularOrigin>(kRegularOrigins, "origin", s.origin);
      s.jitter = o.number("jitter", s.jitter);
      s.jitter_seed = o.integer("jitter_seed", s.jitter_seed);
      break;
    case SamplingPattern::CellFace:
      s.faces = o.enumeration<CellFaces>(kCellFaces, "faces", s.faces);
      break;
    case SamplingPattern::VolumeSlicing:
      s.spacing = o.number("spacing", s.spacing);
      s.orientation = o.enumeration<SliceOrientation>(kSliceOrientations, "orientation",
                                                      s.orientation);
      if (s.orientation == SliceOrientation::View)
        s.first_slice = o.enumeration<FirstSlice>(kFirstSlices, "first_slice", s.first_slice);
      break;
    case SamplingPattern::None: break;
  }
  o.finish();
  return s;
}

FootprintSpec read_footprint(const Json& j, const FootprintSpec& base) {
  ObjectReader o(j, "reconstruction.footprint");
  FootprintSpec f;
  f.profile = o.enumeration<FootprintProfile>(kFootprintProfiles, "profile", base.profile);
  if (f.profile == base.profile) f = base;
  if (f.profile == FootprintProfile::Gaussian) {
    f.radius = o.number("radius", f.radius);
    f.sigma = o.number("sigma", f.sigma);
    f.table_size = o.integer("table_size", f.table_size);
    f.sheet_buffer = o.boolean("sheet_buffer", f.sheet_buffer);
    f.low_pass = o.boolean("low_pass", f.low_pass);
  }
  o.finish();
  return f;
}

ReconstructionSpec read_reconstruction(const Json& j, const ReconstructionSpec& base) {
  ObjectReader o(j, "reconstruction");
  ReconstructionSpec r = base;
  r.geometry = o.enumeration<GeometryRule>(kGeometryRules, "geometry", r.geometry);
  r.data_location = o.enumeration<DataLocation>(kDataLocations, "data_location", r.data_location);
  r.boundary = o.enumeration<Boundary>(kBoundaries, "boundary", r.boundary);
  if (const Json* v = o.get("interpolation"))
    r.interpolation = read_filter(*v, "reconstruction.interpolation", r.interpolation);
  if (const Json* v = o.get("sampling")) r.sampling = read_sampling(*v, r.sampling);
  r.termination = o.number("termination", r.termination);
  if (const Json* v = o.get("footprint")) r.footprint = read_footprint(*v, r.footprint);
  r.macrocell_size = o.integer("macrocell_size", r.macrocell_size);
  o.finish();
  return r;
}

SurfaceSpec read_surface(const Json& j, const SurfaceSpec& base) {
  const std::string path = "classification.surface";
  ObjectReader o(j, path);
  SurfaceSpec s;
  s.type = o.enumeration<SurfaceType>(kSurfaceTypes, "type", base.type);
  if (s.type == base.type) s = base;
  switch (s.type) {
    case SurfaceType::None: break;
    case SurfaceType::Binary:
      if (const Json* r = o.get("range")) {
        const auto n = json_numbers(*r, o.key_path("range"), 2, 2);
        s.range = {n[0], n[1]};
      }
      s.color = read_color(o, "color", s.color);
      s.opacity = o.number("opacity", s.opacity);
      break;
    case SurfaceType::IsoValue:
      s.color = read_color(o, "color", s.color);
      if (const Json* c = o.get("contours")) {
        const std::string cp = o.key_path("contours");
        if (!c->is_array() || c->empty()) fail_value(cp, *c, "a non-empty array of contours");
        s.contours.clear();
        for (std::size_t i = 0; i < c->size(); ++i) {
          ObjectReader co((*c)[i], cp + "[" + std::to_string(i) + "]");
          IsoContour iso;
          iso.value = json_number(co.require("value"), co.key_path("value"));
          iso.thickness = co.number("thickness", iso.thickness);
          iso.opacity = co.number("opacity", iso.opacity);
          co.finish();
          s.contours.push_back(iso);
        }
      }
      break;
    case SurfaceType::RegionBoundary:
      if (const Json* b = o.get("boundaries")) {
        const std::string bp = o.key_path("boundaries");
        if (!b->is_array()) fail_value(bp, *b, "an array of region boundaries");
        s.boundaries.clear();
        for (std::size_t i = 0; i < b->size(); ++i) {
          ObjectReader bo((*b)[i], bp + "[" + std::to_string(i) + "]");
          RegionBoundary rb;
          rb.value = json_number(bo.require("value"), bo.key_path("value"));
          rb.opacity = bo.number("opacity", rb.opacity);
          rb.color = read_color(bo, "color", rb.color);
          bo.finish();
          s.boundaries.push_back(rb);
        }
      }
      break;
  }
  o.finish();
  return s;
}

ClassificationSpec read_classification(const Json& j, const ClassificationSpec& base) {
  ObjectReader o(j, "classification");
  ClassificationSpec c = base;
  c.color_domain = o.enumeration<ColorDomain>(kColorDomains, "color_domain", c.color_domain);
  c.opacity = read_points<2>(o, "opacity", c.opacity);
  c.color = read_points<4>(o, "color", c.color);
  if (const Json* v = o.get("surface")) c.surface = read_surface(*v, c.surface);
  c.combine = o.enumeration<SurfaceCombine>(kSurfaceCombines, "combine", c.combine);
  c.gradient_scaling = read_points<2>(o, "gradient_scaling", c.gradient_scaling);
  c.gradient_scaling_target = o.enumeration<ScalingTarget>(kScalingTargets,
                                                           "gradient_scaling_target",
                                                           c.gradient_scaling_target);
  o.finish();
  return c;
}

GradientSpec read_gradient(const Json& j, const GradientSpec& base) {
  ObjectReader o(j, "gradient");
  GradientSpec g;
  g.method = o.enumeration<GradientMethod>(kGradientMethods, "method", base.method);
  if (g.method == base.method) g = base;
  if (g.method == GradientMethod::CentralDifference)
    g.centdiff_scale = o.number("centdiff_scale", g.centdiff_scale);
  if (g.method == GradientMethod::Filter) {
    g.continuity = o.integer("continuity", g.continuity);
    g.ef = o.integer("ef", g.ef);
    g.parameter = o.number("parameter", g.parameter);
  }
  g.boundary = o.enumeration<Boundary>(kBoundaries, "boundary", g.boundary);
  g.units = o.enumeration<GradientUnits>(kGradientUnits, "units", g.units);
  o.finish();
  return g;
}

LightingSpec read_lighting(const Json& j, const LightingSpec& base) {
  const std::string path = "color_lighting.lighting";
  if (j.is_string()) {
    LightingSpec l;
    l.model = parse_enum<LightingModel>(kLightingModels, j.get<std::string>(), path);
    if (l.model == base.model) return base;
    return l;
  }
  ObjectReader o(j, path);
  LightingSpec l;
  l.model = o.enumeration<LightingModel>(kLightingModels, "model", base.model);
  if (l.model == base.model) l = base;
  if (l.model == LightingModel::Phong) {
    l.ambient = o.number("ambient", l.ambient);
    l.diffuse = o.number("diffuse", l.diffuse);
    l.specular = o.number("specular", l.specular);
    l.shininess = o.number("shininess", l.shininess);
    l.two_sided = o.boolean("two_sided", l.two_sided);
    if (const Json* d = o.get("depth_cue")) {
      const auto n = json_numbers(*d, o.key_path("depth_cue"), 2, 2);
      l.depth_cue = {n[0], n[1]};
    }
  }
  o.finish();
  return l;
}

ColorLightingSpec read_color_lighting(const Json& j, const ColorLightingSpec& base) {
  ObjectReader o(j, "color_lighting");
  ColorLightingSpec c = base;
  c.integration = o.enumeration<ColorIntegration>(kColorIntegrations, "integration",
                                                  c.integration);
  if (c.integration == ColorIntegration::Constant) c.constant = o.number("constant", c.constant);
  c.direction = o.enumeration<CompositingDirection>(kCompositingDirections, "direction",
                                                    c.direction);
  c.composite_color = o.enumeration<CompositeColor>(kCompositeColors, "composite_color",
                                                    c.composite_color);
  c.equation = o.enumeration<CompositingEquation>(kCompositingEquations, "equation", c.equation);
  if (const Json* v = o.get("lighting")) c.lighting = read_lighting(*v, c.lighting);
  c.opacity_precision = o.enumeration<OpacityPrecision>(kOpacityPrecisions, "opacity_precision",
                                                        c.opacity_precision);
  if (const Json* v = o.get("opacity_correction")) {
    ObjectReader oc(*v, "color_lighting.opacity_correction");
    c.opacity_correction = oc.enumeration<OpacityCorrection>(kOpacityCorrections, "convention",
                                                             c.opacity_correction);
    if (c.opacity_correction != OpacityCorrection::None)
      c.correction_unit = oc.number("unit", c.correction_unit);
    oc.finish();
  }
  o.finish();
  return c;
}

AlgorithmSpec read_algorithm(const Json& j, const AlgorithmSpec& base) {
  ObjectReader o(j, "algorithm");
  AlgorithmSpec a = base;
  a.engine = o.enumeration<Engine>(kEngines, "engine", a.engine);
  if (const Json* p = o.get("preset")) a.preset = p->is_null() ? "" : json_string(*p, "algorithm.preset");
  a.empty_space_bounds = o.boolean("empty_space_bounds", a.empty_space_bounds);
  if (o.get("volpack_mode") && a.engine != Engine::Volpack) {
    std::string message = "algorithm.volpack_mode: given with algorithm.engine ";
    message += enum_name<Engine>(kEngines, a.engine);
    message += " (expected only with algorithm.engine volpack)";
    throw Error(ErrorKind::Spec, message);
  }
  a.volpack_mode = o.enumeration<VolpackMode>(kVolpackModes, "volpack_mode", a.volpack_mode);
  o.finish();
  return a;
}

}  // namespace

Spec spec_from_json(const Json& json) {
  const Spec base = default_spec();
  Spec s = base;
  ObjectReader o(json, "");
  if (const Json* v = o.get("scene")) s.scene = read_scene(*v, s.scene);
  if (const Json* v = o.get("view")) s.view = read_view(*v, s.view);
  s.optical_model = o.enumeration<OpticalModel>(kOpticalModels, "optical_model", s.optical_model);
  if (const Json* v = o.get("image")) s.image = read_image(*v, s.image);
  if (const Json* v = o.get("reconstruction"))
    s.reconstruction = read_reconstruction(*v, s.reconstruction);
  if (const Json* v = o.get("classification"))
    s.classification = read_classification(*v, s.classification);
  if (const Json* v = o.get("gradient")) s.gradient = read_gradient(*v, s.gradient);
  s.pipeline_order = o.enumeration<PipelineOrder>(kPipelineOrders, "pipeline_order",
                                                  s.pipeline_order);
  if (const Json* v = o.get("color_lighting"))
    s.color_lighting = read_color_lighting(*v, s.color_lighting);
  if (const Json* v = o.get("algorithm")) s.algorithm = read_algorithm(*v, s.algorithm);
  o.finish();
  validate(s);
  return s;
}

}  // namespace dvrdiff
