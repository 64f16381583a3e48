// The default spec and its validation: each key's range from the key table
// (spec_key_table.hpp), then the rules that relate keys to each other.
#include "specs/spec.hpp"

#include <algorithm>
#include <cmath>

#include "specs/presets.hpp"
#include "specs/spec_key_builders.hpp"

namespace dvrdiff {
namespace {

using detail::bad_value;
using detail::check_integer;
using detail::check_number;
using detail::Range;
using detail::number_text_exact;

std::string pair_text(double a, double b) {
  std::string out = "[";  // appended, not "[" + ..., which trips GCC 12's -Wrestrict
  out += number_text_exact(a);
  out += ", ";
  out += number_text_exact(b);
  out += "]";
  return out;
}

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Every value row of the key table that applies, checked against its range.
void check_ranges(const std::string& parent, const std::string& shown, const Spec& s,
                  std::size_t index) {
  for (const detail::KeyRow* r : detail::child_rows(parent)) {
    if (r->applies && !r->applies(s, index)) continue;
    const std::string path = shown.empty() ? r->key : shown + "." + r->key;
    switch (r->kind) {
      case detail::KeyKind::Object: check_ranges(r->path, path, s, index); break;
      case detail::KeyKind::Array:
        for (std::size_t i = 0; i < r->size(s); ++i)
          check_ranges(r->path + "[]", path + "[" + std::to_string(i) + "]", s, i);
        break;
      case detail::KeyKind::Value:
        if (r->check) r->check(s, index, path);
        break;
    }
  }
}

// The rules of a volume file that no single key's range states (before the ranges: a
// file no reader takes is named before its dims).
void validate_volume_file(const VolumeSpec& v) {
  if (v.source != VolumeSource::File) return;
  const FileParams& f = v.file;
  if (f.path.empty()) bad_value("scene.volume.file", "\"\"", "a file path");
  if (resolve_volume_format(f) == VolumeFormat::Raw) {
    const std::string unknown =
        unknown_volume_format_message(f, "scene.volume.type and scene.volume.dims");
    if (!unknown.empty()) throw_input_error(unknown);
  }
}

// A block's steps lie in [1, d] per axis (d checked by its range first).
void validate_blocks(const VolumeSpec& v) {
  const GeneratorParams& g = v.generator;
  if (v.source != VolumeSource::Generator || g.generator != Generator::VfCheckerboard) return;
  for (std::size_t b = 0; b < g.blocks.size(); ++b)
    for (int a = 0; a < 3; ++a)
      check_integer("scene.volume.blocks[" + std::to_string(b) + "].step[" + std::to_string(a) + "]",
                    g.blocks[b].step[a], Range{detail::at_least(1), detail::at_most(g.blocks[b].d[a])});
}

// The rules of the classification that no single key's range states.
void validate_classification(const ClassificationSpec& c) {
  const SurfaceSpec& s = c.surface;
  const std::string sp = "classification.surface";
  if (s.type == SurfaceType::Binary && !(s.range[0] <= s.range[1]))
    bad_value(sp + ".range", pair_text(s.range[0], s.range[1]), "[low, high] with low <= high");
  if (s.type == SurfaceType::RegionBoundary) {
    if (s.boundaries.size() < 2)
      bad_value(sp + ".boundaries", std::to_string(s.boundaries.size()) + " boundaries",
          "at least 2 {value, opacity, color} entries");
    for (std::size_t i = 1; i < s.boundaries.size(); ++i)
      if (!(s.boundaries[i].value > s.boundaries[i - 1].value))
        bad_value(sp + ".boundaries[" + std::to_string(i) + "].value", number_text_exact(s.boundaries[i].value),
            "values in strictly increasing order (previous is " + number_text_exact(s.boundaries[i - 1].value) +
                ")");
  }
}

// PREINT integrates the transfer function of the scalar along each interval: the ray caster,
// a scalar at every sample (DATA), classification by value alone, an extinction to integrate.
void validate_preintegrated(const Spec& s) {
  const std::string why = " with color_lighting.integration PREINT";
  const ColorLightingSpec& c = s.color_lighting;
  if (s.algorithm.engine != Engine::Raycast)
    bad_value("algorithm.engine", std::string(enum_name<Engine>(kEngines, s.algorithm.engine)), "raycast" + why);
  if (s.pipeline_order != PipelineOrder::Data)
    bad_value("pipeline_order", std::string(enum_name<PipelineOrder>(kPipelineOrders, s.pipeline_order)),
        "DATA" + why + ": the scalar is integrated, not classified colours");
  if (s.classification.surface.type != SurfaceType::None)
    bad_value("classification.surface.type",
        std::string(enum_name<SurfaceType>(kSurfaceTypes, s.classification.surface.type)),
        "none" + why + ": only the transfer function of the value is pre-integrated");
  if (c.lighting.model != LightingModel::None)
    bad_value("color_lighting.lighting.model", std::string(enum_name<LightingModel>(kLightingModels, c.lighting.model)),
        "none" + why);
  if (c.opacity_correction == OpacityCorrection::None)
    bad_value("color_lighting.opacity_correction.convention", "none", "power or exponential" + why + ": it defines the extinction");
  if (c.composite_color != CompositeColor::Single)
    bad_value("color_lighting.composite_color", "AVERAGING", "SINGLE" + why + ": both ends are always used");
  if (s.optical_model == OpticalModel::Mip || s.optical_model == OpticalModel::Emission)
    bad_value("optical_model", std::string(enum_name<OpticalModel>(kOpticalModels, s.optical_model)),
        "emission_absorption or absorption" + why);
}

}  // namespace

void check_volume_rules(const Spec& s, const Volume& volume) {
  if (s.reconstruction.geometry == GeometryRule::Regular && volume.grid() == GridKind::Rectilinear)
    bad_value("reconstruction.geometry", "R",
        "RL or auto: the volume's grid is rectilinear, its spacing varies along an axis");
}

void check_engine_rules(const Spec& s, Engine engine) {
  switch (engine) {
    case Engine::Raycast: return;
    case Engine::Splat: {
      const std::string why = " with algorithm.engine splat";
      if (s.optical_model == OpticalModel::Mip)
        bad_value("optical_model", "mip", "emission_absorption, emission or absorption" + why + ": the object-order "
                                    "engine composites, it takes no maximum");
      if (s.image.supersampling != 1)
        bad_value("image.supersampling", std::to_string(s.image.supersampling), "1" + why + ": the object-order "
                                                                            "engine samples pixel centres");
      const FootprintSpec& fp = s.reconstruction.footprint;
      if (fp.profile == FootprintProfile::Gaussian && fp.sheet_buffer) {
        const ColorLightingSpec& c = s.color_lighting;
        if (c.integration != ColorIntegration::Integrated)
          bad_value("color_lighting.integration", std::string(enum_name<ColorIntegration>(kColorIntegrations, c.integration)),
              "INTEG with reconstruction.footprint.sheet_buffer: sheet buffers add optical depths");
        if (c.opacity_correction == OpacityCorrection::None)
          bad_value("color_lighting.opacity_correction.convention", "none",
              "power or exponential with reconstruction.footprint.sheet_buffer: sheet buffers add optical depths");
      }
      return;
    }
    case Engine::Volpack: {
      const std::string why = " with algorithm.engine volpack";
      if (s.reconstruction.sampling.jitter > 0)
        bad_value("reconstruction.sampling.jitter", number_text_exact(s.reconstruction.sampling.jitter),
            "0" + why + ": shear-warp has no per-ray sampling start");
      if (s.view.projection != Projection::Parallel)
        bad_value("view.projection", "perspective", "parallel" + why + ": the shear-warp here renders parallel views");
      if (s.classification.surface.type != SurfaceType::None)
        bad_value("classification.surface.type",
            std::string(enum_name<SurfaceType>(kSurfaceTypes, s.classification.surface.type)),
            "none" + why + ": VolPack classifies by value through one table");
      if (!s.classification.gradient_scaling.empty())
        bad_value("classification.gradient_scaling", "a table", "[]" + why + ": VolPack classifies by value only");
      if (s.color_lighting.lighting.model != LightingModel::None)
        bad_value("color_lighting.lighting.model",
            std::string(enum_name<LightingModel>(kLightingModels, s.color_lighting.lighting.model)), "none" + why);
      if (s.optical_model != OpticalModel::EmissionAbsorption)
        bad_value("optical_model", std::string(enum_name<OpticalModel>(kOpticalModels, s.optical_model)),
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
      bad_value("reconstruction.footprint.profile", std::string(profile),
          "NONE with algorithm.engine " + engine + ": footprints belong to the splat engine");
    if (r.sampling.pattern == SamplingPattern::None)
      bad_value("reconstruction.sampling.pattern", "NONE",
          "REG, CF or VS with algorithm.engine " + engine);
  } else {
    if (r.sampling.pattern != SamplingPattern::None)
      bad_value("reconstruction.sampling.pattern", std::string(pattern),
          "NONE with algorithm.engine splat: object-order engines have no sampling pattern");
    if (r.footprint.profile == FootprintProfile::None)
      bad_value("reconstruction.footprint.profile", "NONE",
          "GAUSSIAN or CELL_PROJECTION with algorithm.engine splat");
    if (r.footprint.profile == FootprintProfile::Gaussian &&
        r.data_location != DataLocation::Voxel)
      bad_value("reconstruction.data_location", "CELL",
          "VOXEL with a GAUSSIAN footprint: Gaussian splats model voxels");
  }
  if (s.color_lighting.direction == CompositingDirection::BackToFront && r.termination < 1.0)
    bad_value("reconstruction.termination", number_text_exact(r.termination),
        "1 with color_lighting.direction BF: back-to-front compositing cannot stop early");
  if (s.color_lighting.integration == ColorIntegration::PreIntegrated) validate_preintegrated(s);
  if (s.optical_model == OpticalModel::Mip &&
      s.color_lighting.composite_color == CompositeColor::Averaging)
    bad_value("color_lighting.composite_color", "AVERAGING",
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
  validate_volume_file(s.scene.volume);
  check_ranges("", "", s, 0);
  validate_blocks(s.scene.volume);
  for (std::size_t i = 0; i < s.scene.lights.size(); ++i)
    if (s.scene.lights[i].direction && !(norm(*s.scene.lights[i].direction) > 0))
      bad_value("scene.lights[" + std::to_string(i) + "].direction", "[0, 0, 0]",
          "a non-zero vector or \"view\"");
  const ViewSpec& v = s.view;
  const Vec3 dir{v.look_at[0] - v.eye[0], v.look_at[1] - v.eye[1], v.look_at[2] - v.eye[2]};
  // The view direction is look_at - eye: when the two points are closer than 1e-9 of their
  // magnitude, rounding decides the direction's digits (and below 1e-150 its square
  // underflows). The distance is the largest coordinate difference, which cannot underflow.
  const double apart = std::max({std::abs(dir[0]), std::abs(dir[1]), std::abs(dir[2])});
  if (!(apart > 0)) bad_value("view.look_at", "the eye position", "a point other than view.eye");
  const double place = std::max(norm(v.eye), norm(v.look_at));
  if (!(apart >= 1e-9 * place) || !(apart >= 1e-150))
    bad_value("view.look_at", number_text_exact(apart) + " from view.eye",
        "a point at least 1e-9 of their magnitude (" + number_text_exact(1e-9 * place) + ") and 1e-150 away");
  const Vec3 cross{dir[1] * v.up[2] - dir[2] * v.up[1], dir[2] * v.up[0] - dir[0] * v.up[2],
                   dir[0] * v.up[1] - dir[1] * v.up[0]};
  if (!(norm(cross) > 1e-12 * norm(dir) * norm(v.up)))
    bad_value("view.up", "a vector parallel to the view direction", "a vector not parallel to it");
  if (v.projection == Projection::Parallel) {
    // Pixels closer than about 1e-9 of the coordinates' magnitude collapse onto the same
    // rays (a double has 16 digits; a 16384-pixel window keeps 4 digits per pixel at this
    // bound). The magnitude is 1 in bbox units (the volume's size) or |eye|, |look_at|.
    const bool bbox = v.units == ViewUnits::Bbox;
    const double smallest = std::max(1e-9 * std::max(bbox ? 1.0 : 0.0, place), 1e-150);
    if (!(v.parallel_extent >= smallest))
      bad_value("view.parallel_extent", number_text_exact(v.parallel_extent),
          "at least " + number_text_exact(smallest) + ": 1e-9 of the larger of |view.eye|, |view.look_at|" +
              (bbox ? " and 1, the volume's size in bbox units" : "") + ", and 1e-150");
  }
  // Rays per frame, as many as the largest image without supersampling: 16384² = 2^28.
  const double rays = double(s.image.width) * s.image.height * s.image.supersampling * s.image.supersampling;
  if (rays > double(1 << 14) * double(1 << 14))
    bad_value("image.supersampling", std::to_string(s.image.supersampling) + " at " + std::to_string(s.image.width) + "x" +
                                   std::to_string(s.image.height) + " (" + number_text_exact(rays) + " rays)",
        "at most 268435456 rays per frame (16384x16384): a smaller image or supersampling");
  validate_classification(s.classification);
  const LightingSpec& l = s.color_lighting.lighting;
  if (l.model == LightingModel::Phong) {
    check_number("color_lighting.lighting.depth_cue[0]", l.depth_cue[0], Range{detail::above(0), detail::kNone});
    check_number("color_lighting.lighting.depth_cue[1]", l.depth_cue[1], Range{detail::at_least(0), detail::kNone});
  }
  if (!s.algorithm.preset.empty()) find_preset(s.algorithm.preset);  // throws if unknown
  validate_combinations(s);
  check_engine_rules(s);
}

}  // namespace dvrdiff
