// The default spec and the validation of value ranges and item combinations.
#include "specs/spec.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>

#include "specs/presets.hpp"

namespace dvrdiff {
namespace {

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string pair_text(double a, double b) {
  std::string out = "[";  // appended, not "[" + ..., which trips GCC 12's -Wrestrict
  out += num(a);
  out += ", ";
  out += num(b);
  out += "]";
  return out;
}

[[noreturn]] void bad(const std::string& path, const std::string& value,
                      const std::string& expected) {
  throw Error(ErrorKind::Spec, path + ": " + value + " (expected " + expected + ")");
}

void positive(const std::string& path, double v) {
  if (!(v > 0) || !std::isfinite(v)) bad(path, num(v), "a finite number > 0");
}

void non_negative(const std::string& path, double v) {
  if (!(v >= 0) || !std::isfinite(v)) bad(path, num(v), "a finite number >= 0");
}

void unit_interval(const std::string& path, double v) {
  if (!(v >= 0 && v <= 1)) bad(path, num(v), "a number in [0, 1]");
}

void int_range(const std::string& path, int v, int lo, int hi) {
  if (v < lo || v > hi)
    bad(path, std::to_string(v),
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void color(const std::string& path, const Vec3& c) {
  for (int i = 0; i < 3; ++i) unit_interval(path + "[" + std::to_string(i) + "]", c[i]);
}

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

template <std::size_t N>
void nondecreasing(const std::string& path, const std::vector<std::array<double, N>>& pts) {
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i][0] < pts[i - 1][0])
      bad(path + "[" + std::to_string(i) + "][0]", num(pts[i][0]),
          "values in nondecreasing order (previous is " + num(pts[i - 1][0]) + ")");
}

void validate_volume(const VolumeSpec& v) {
  const std::string p = "scene.volume";
  if (v.source == VolumeSource::Generator) {
    const GeneratorParams& g = v.generator;
    switch (g.generator) {
      case Generator::Checkerboard:
        int_range(p + ".n", g.n, 1, 4096);
        int_range(p + ".d", g.d, 1, 4096);
        break;
      case Generator::Ramp: int_range(p + ".n", g.n, 2, 4096); break;
      case Generator::MarschnerLobb:
        int_range(p + ".n", g.n, 2, 4096);
        positive(p + ".fm", g.fm);
        non_negative(p + ".alpha", g.alpha);
        break;
      case Generator::VfCheckerboard:
        int_range(p + ".block_size", g.block_size, 1, 1024);
        for (std::size_t b = 0; b < g.blocks.size(); ++b)
          for (int a = 0; a < 3; ++a) {
            const std::string bp = p + ".blocks[" + std::to_string(b) + "]";
            int_range(bp + ".d[" + std::to_string(a) + "]", g.blocks[b].d[a], 1, 1024);
            int_range(bp + ".step[" + std::to_string(a) + "]", g.blocks[b].step[a], 1,
                      g.blocks[b].d[a]);
          }
        break;
    }
    if (!std::isfinite(g.low)) bad(p + ".low", num(g.low), "a finite number");
    if (!std::isfinite(g.high)) bad(p + ".high", num(g.high), "a finite number");
  } else {
    const FileParams& f = v.file;
    if (f.path.empty()) bad(p + ".file", "\"\"", "a file path");
    if (resolve_volume_format(f) == VolumeFormat::Raw) {
      const std::string unknown =
          unknown_volume_format_message(f, "scene.volume.type and scene.volume.dims");
      if (!unknown.empty()) throw_input_error(unknown);
      for (int a = 0; a < 3; ++a)
        if (f.dims[a] < 1)
          bad(p + ".dims[" + std::to_string(a) + "]", std::to_string(f.dims[a]),
              "an integer >= 1 (a raw file needs its dims)");
      if (f.header_bytes < 0) bad(p + ".header_bytes", std::to_string(f.header_bytes), "an integer >= 0");
    }
    if (f.spacing)
      for (int a = 0; a < 3; ++a) positive(p + ".spacing[" + std::to_string(a) + "]", (*f.spacing)[a]);
  }
}

void validate_classification(const ClassificationSpec& c) {
  const std::string p = "classification";
  if (c.opacity.empty()) bad(p + ".opacity", "[]", "at least one [value, alpha] point");
  if (c.color.empty()) bad(p + ".color", "[]", "at least one [value, r, g, b] point");
  nondecreasing(p + ".opacity", c.opacity);
  nondecreasing(p + ".color", c.color);
  for (std::size_t i = 0; i < c.opacity.size(); ++i)
    unit_interval(p + ".opacity[" + std::to_string(i) + "][1]", c.opacity[i][1]);
  for (std::size_t i = 0; i < c.color.size(); ++i)
    for (int k = 1; k < 4; ++k)
      unit_interval(p + ".color[" + std::to_string(i) + "][" + std::to_string(k) + "]",
                    c.color[i][k]);
  nondecreasing(p + ".gradient_scaling", c.gradient_scaling);
  for (std::size_t i = 0; i < c.gradient_scaling.size(); ++i) {
    non_negative(p + ".gradient_scaling[" + std::to_string(i) + "][0]", c.gradient_scaling[i][0]);
    non_negative(p + ".gradient_scaling[" + std::to_string(i) + "][1]", c.gradient_scaling[i][1]);
  }
  const SurfaceSpec& s = c.surface;
  const std::string sp = p + ".surface";
  switch (s.type) {
    case SurfaceType::None: break;
    case SurfaceType::Binary:
      if (!(s.range[0] <= s.range[1]))
        bad(sp + ".range", pair_text(s.range[0], s.range[1]), "[low, high] with low <= high");
      unit_interval(sp + ".opacity", s.opacity);
      color(sp + ".color", s.color);
      break;
    case SurfaceType::IsoValue:
      color(sp + ".color", s.color);
      for (std::size_t i = 0; i < s.contours.size(); ++i) {
        const std::string cp = sp + ".contours[" + std::to_string(i) + "]";
        positive(cp + ".thickness", s.contours[i].thickness);
        unit_interval(cp + ".opacity", s.contours[i].opacity);
      }
      break;
    case SurfaceType::RegionBoundary:
      if (s.boundaries.size() < 2)
        bad(sp + ".boundaries", std::to_string(s.boundaries.size()) + " boundaries",
            "at least 2 {value, opacity, color} entries");
      for (std::size_t i = 0; i < s.boundaries.size(); ++i) {
        const std::string bp = sp + ".boundaries[" + std::to_string(i) + "]";
        if (i > 0 && !(s.boundaries[i].value > s.boundaries[i - 1].value))
          bad(bp + ".value", num(s.boundaries[i].value),
              "values in strictly increasing order (previous is " +
                  num(s.boundaries[i - 1].value) + ")");
        unit_interval(bp + ".opacity", s.boundaries[i].opacity);
        color(bp + ".color", s.boundaries[i].color);
      }
      break;
  }
}

// PREINT integrates the transfer function of the scalar along each interval: the ray caster,
// a scalar at every sample (DATA), classification by value alone, an extinction to integrate.
void validate_preintegrated(const Spec& s) {
  const std::string why = " with color_lighting.integration PREINT";
  const ColorLightingSpec& c = s.color_lighting;
  if (s.algorithm.engine != Engine::Raycast)
    bad("algorithm.engine", std::string(enum_name<Engine>(kEngines, s.algorithm.engine)), "raycast" + why);
  if (s.pipeline_order != PipelineOrder::Data)
    bad("pipeline_order", std::string(enum_name<PipelineOrder>(kPipelineOrders, s.pipeline_order)),
        "DATA" + why + ": the scalar is integrated, not classified colours");
  if (s.classification.surface.type != SurfaceType::None)
    bad("classification.surface.type",
        std::string(enum_name<SurfaceType>(kSurfaceTypes, s.classification.surface.type)),
        "none" + why + ": only the transfer function of the value is pre-integrated");
  if (c.lighting.model != LightingModel::None)
    bad("color_lighting.lighting.model", std::string(enum_name<LightingModel>(kLightingModels, c.lighting.model)),
        "none" + why);
  if (c.opacity_correction == OpacityCorrection::None)
    bad("color_lighting.opacity_correction.convention", "none", "power or exponential" + why + ": it defines the extinction");
  if (c.composite_color != CompositeColor::Single)
    bad("color_lighting.composite_color", "AVERAGING", "SINGLE" + why + ": both ends are always used");
  if (s.optical_model == OpticalModel::Mip || s.optical_model == OpticalModel::Emission)
    bad("optical_model", std::string(enum_name<OpticalModel>(kOpticalModels, s.optical_model)),
        "emission_absorption or absorption" + why);
}

}  // namespace

void check_volume_rules(const Spec& s, const Volume& volume) {
  if (s.reconstruction.geometry == GeometryRule::Regular && volume.grid() == GridKind::Rectilinear)
    bad("reconstruction.geometry", "R",
        "RL or auto: the volume's grid is rectilinear, its spacing varies along an axis");
}

void check_engine_rules(const Spec& s, Engine engine) {
  switch (engine) {
    case Engine::Raycast: return;
    case Engine::Splat: {
      const std::string why = " with algorithm.engine splat";
      if (s.optical_model == OpticalModel::Mip)
        bad("optical_model", "mip", "emission_absorption, emission or absorption" + why + ": the object-order "
                                    "engine composites, it takes no maximum");
      if (s.image.supersampling != 1)
        bad("image.supersampling", std::to_string(s.image.supersampling), "1" + why + ": the object-order "
                                                                            "engine samples pixel centres");
      const FootprintSpec& fp = s.reconstruction.footprint;
      if (fp.profile == FootprintProfile::Gaussian && fp.sheet_buffer) {
        const ColorLightingSpec& c = s.color_lighting;
        if (c.integration != ColorIntegration::Integrated)
          bad("color_lighting.integration", std::string(enum_name<ColorIntegration>(kColorIntegrations, c.integration)),
              "INTEG with reconstruction.footprint.sheet_buffer: sheet buffers add optical depths");
        if (c.opacity_correction == OpacityCorrection::None)
          bad("color_lighting.opacity_correction.convention", "none",
              "power or exponential with reconstruction.footprint.sheet_buffer: sheet buffers add optical depths");
      }
      return;
    }
    case Engine::Volpack: {
      const std::string why = " with algorithm.engine volpack";
      if (s.reconstruction.sampling.jitter > 0)
        bad("reconstruction.sampling.jitter", num(s.reconstruction.sampling.jitter),
            "0" + why + ": shear-warp has no per-ray sampling start");
      if (s.view.projection != Projection::Parallel)
        bad("view.projection", "perspective", "parallel" + why + ": the shear-warp here renders parallel views");
      if (s.classification.surface.type != SurfaceType::None)
        bad("classification.surface.type",
            std::string(enum_name<SurfaceType>(kSurfaceTypes, s.classification.surface.type)),
            "none" + why + ": VolPack classifies by value through one table");
      if (!s.classification.gradient_scaling.empty())
        bad("classification.gradient_scaling", "a table", "[]" + why + ": VolPack classifies by value only");
      if (s.color_lighting.lighting.model != LightingModel::None)
        bad("color_lighting.lighting.model",
            std::string(enum_name<LightingModel>(kLightingModels, s.color_lighting.lighting.model)), "none" + why);
      if (s.optical_model != OpticalModel::EmissionAbsorption)
        bad("optical_model", std::string(enum_name<OpticalModel>(kOpticalModels, s.optical_model)),
            "emission_absorption" + why);
      return;
    }
  }
}

namespace {

void validate_combinations(const Spec& s) {
  const ReconstructionSpec& r = s.reconstruction;
  const auto pattern = enum_name<SamplingPattern>(kSamplingPatterns, r.sampling.pattern);
  const auto profile = enum_name<FootprintProfile>(kFootprintProfiles, r.footprint.profile);
  if (s.algorithm.engine != Engine::Splat) {
    const std::string engine(enum_name<Engine>(kEngines, s.algorithm.engine));
    if (r.footprint.profile != FootprintProfile::None)
      bad("reconstruction.footprint.profile", std::string(profile),
          "NONE with algorithm.engine " + engine + ": footprints belong to the splat engine");
    if (r.sampling.pattern == SamplingPattern::None)
      bad("reconstruction.sampling.pattern", "NONE",
          "REG, CF or VS with algorithm.engine " + engine);
  } else {
    if (r.sampling.pattern != SamplingPattern::None)
      bad("reconstruction.sampling.pattern", std::string(pattern),
          "NONE with algorithm.engine splat: object-order engines have no sampling pattern");
    if (r.footprint.profile == FootprintProfile::None)
      bad("reconstruction.footprint.profile", "NONE",
          "GAUSSIAN or CELL_PROJECTION with algorithm.engine splat");
    if (r.footprint.profile == FootprintProfile::Gaussian &&
        r.data_location != DataLocation::Voxel)
      bad("reconstruction.data_location", "CELL",
          "VOXEL with a GAUSSIAN footprint: Gaussian splats model voxels");
  }
  if (s.color_lighting.direction == CompositingDirection::BackToFront && r.termination < 1.0)
    bad("reconstruction.termination", num(r.termination),
        "1 with color_lighting.direction BF: back-to-front compositing cannot stop early");
  if (s.color_lighting.integration == ColorIntegration::PreIntegrated) validate_preintegrated(s);
  if (s.optical_model == OpticalModel::Mip &&
      s.color_lighting.composite_color == CompositeColor::Averaging)
    bad("color_lighting.composite_color", "AVERAGING",
        "SINGLE with optical_model mip: a maximum is taken over samples, not intervals");
}

}  // namespace

Spec default_spec() {
  Spec s;
  // The paper's Fig. 17 transfer function is only a picture: ours is white at the low value
  // and red at the high value, with opacity rising with the value, fixed from here on.
  s.classification.opacity = {{0.0, 0.1}, {255.0, 0.8}};
  s.classification.color = {{0.0, 1.0, 1.0, 1.0}, {255.0, 1.0, 0.0, 0.0}};
  return s;
}

void validate(const Spec& s) {
  validate_volume(s.scene.volume);
  color("scene.background", s.scene.background);
  for (std::size_t i = 0; i < s.scene.lights.size(); ++i) {
    const std::string lp = "scene.lights[" + std::to_string(i) + "]";
    if (s.scene.lights[i].direction && !(norm(*s.scene.lights[i].direction) > 0))
      bad(lp + ".direction", "[0, 0, 0]", "a non-zero vector or \"view\"");
    for (int k = 0; k < 3; ++k)
      non_negative(lp + ".color[" + std::to_string(k) + "]", s.scene.lights[i].color[k]);
  }
  const ViewSpec& v = s.view;
  const Vec3 dir{v.look_at[0] - v.eye[0], v.look_at[1] - v.eye[1], v.look_at[2] - v.eye[2]};
  // The view direction is look_at - eye: when the two points are closer than 1e-9 of their
  // magnitude, rounding decides the direction's digits (and below 1e-150 its square
  // underflows). The distance is the largest coordinate difference, which cannot underflow.
  const double apart = std::max({std::abs(dir[0]), std::abs(dir[1]), std::abs(dir[2])});
  if (!(apart > 0)) bad("view.look_at", "the eye position", "a point other than view.eye");
  const double place = std::max(norm(v.eye), norm(v.look_at));
  if (!(apart >= 1e-9 * place) || !(apart >= 1e-150))
    bad("view.look_at", num(apart) + " from view.eye",
        "a point at least 1e-9 of their magnitude (" + num(1e-9 * place) + ") and 1e-150 away");
  const Vec3 cross{dir[1] * v.up[2] - dir[2] * v.up[1], dir[2] * v.up[0] - dir[0] * v.up[2],
                   dir[0] * v.up[1] - dir[1] * v.up[0]};
  if (!(norm(cross) > 1e-12 * norm(dir) * norm(v.up)))
    bad("view.up", "a vector parallel to the view direction", "a vector not parallel to it");
  positive("view.parallel_extent", v.parallel_extent);
  if (v.projection == Projection::Parallel) {
    // Pixels closer than about 1e-9 of the coordinates' magnitude collapse onto the same
    // rays (a double has 16 digits; a 16384-pixel window keeps 4 digits per pixel at this
    // bound). The magnitude is 1 in bbox units (the volume's size) or |eye|, |look_at|.
    const bool bbox = v.units == ViewUnits::Bbox;
    const double smallest = std::max(1e-9 * std::max(bbox ? 1.0 : 0.0, place), 1e-150);
    if (!(v.parallel_extent >= smallest))
      bad("view.parallel_extent", num(v.parallel_extent),
          "at least " + num(smallest) + ": 1e-9 of the larger of |view.eye|, |view.look_at|" +
              (bbox ? " and 1, the volume's size in bbox units" : "") + ", and 1e-150");
  }
  if (!(v.fov > 0 && v.fov < 180)) bad("view.fov", num(v.fov), "degrees in (0, 180)");
  int_range("image.width", s.image.width, 1, 16384);
  int_range("image.height", s.image.height, 1, 16384);
  int_range("image.supersampling", s.image.supersampling, 1, 16);
  // Rays per frame, as many as the largest image without supersampling: 16384² = 2^28.
  const double rays = double(s.image.width) * s.image.height * s.image.supersampling * s.image.supersampling;
  if (rays > double(1 << 14) * double(1 << 14))
    bad("image.supersampling", std::to_string(s.image.supersampling) + " at " + std::to_string(s.image.width) + "x" +
                                   std::to_string(s.image.height) + " (" + num(rays) + " rays)",
        "at most 268435456 rays per frame (16384x16384): a smaller image or supersampling");

  const ReconstructionSpec& r = s.reconstruction;
  if (r.interpolation.kind == FilterKind::Tmf) {
    int_range("reconstruction.interpolation.continuity", r.interpolation.continuity, -1, 3);
    int_range("reconstruction.interpolation.ef", r.interpolation.ef, 1, 4);
  }
  if (r.sampling.pattern == SamplingPattern::Regular) {
    positive("reconstruction.sampling.step", r.sampling.step);
    if (!(r.sampling.jitter >= 0 && r.sampling.jitter <= 1))
      bad("reconstruction.sampling.jitter", num(r.sampling.jitter),
          "a fraction of the step in [0, 1]; 0 = no jitter");
    if (r.sampling.jitter_seed < 0)
      bad("reconstruction.sampling.jitter_seed", std::to_string(r.sampling.jitter_seed), "an integer >= 0");
  }
  if (r.sampling.pattern == SamplingPattern::VolumeSlicing)
    positive("reconstruction.sampling.spacing", r.sampling.spacing);
  if (!(r.termination > 0 && r.termination <= 1))
    bad("reconstruction.termination", num(r.termination), "an opacity in (0, 1]; 1 = none");
  if (r.footprint.profile == FootprintProfile::Gaussian) {
    positive("reconstruction.footprint.radius", r.footprint.radius);
    positive("reconstruction.footprint.sigma", r.footprint.sigma);
    int_range("reconstruction.footprint.table_size", r.footprint.table_size, 2, 1 << 20);
  }
  int_range("reconstruction.macrocell_size", r.macrocell_size, 1, 256);
  validate_classification(s.classification);
  if (s.gradient.method == GradientMethod::CentralDifference)
    positive("gradient.centdiff_scale", s.gradient.centdiff_scale);
  if (s.gradient.method == GradientMethod::Filter) {
    int_range("gradient.continuity", s.gradient.continuity, -1, 3);
    int_range("gradient.ef", s.gradient.ef, 1, 4);
  }
  const ColorLightingSpec& c = s.color_lighting;
  if (c.integration == ColorIntegration::Constant) positive("color_lighting.constant", c.constant);
  if (c.lighting.model == LightingModel::Phong) {
    const std::string lp = "color_lighting.lighting";
    non_negative(lp + ".ambient", c.lighting.ambient);
    non_negative(lp + ".diffuse", c.lighting.diffuse);
    non_negative(lp + ".specular", c.lighting.specular);
    non_negative(lp + ".shininess", c.lighting.shininess);
    positive(lp + ".depth_cue[0]", c.lighting.depth_cue[0]);
    non_negative(lp + ".depth_cue[1]", c.lighting.depth_cue[1]);
  }
  if (c.opacity_correction != OpacityCorrection::None)
    positive("color_lighting.opacity_correction.unit", c.correction_unit);
  if (!s.algorithm.preset.empty()) find_preset(s.algorithm.preset);  // throws if unknown
  validate_combinations(s);
  check_engine_rules(s);
}

}  // namespace dvrdiff
