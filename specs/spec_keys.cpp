// The spec key table (spec_key_table.hpp): every key of a spec, once, group by group in the
// order of the paper's Tables 1 and 2. A row names its member, type, range, enum table,
// variant and meaning; parsing, emitting, the range checks, the variant rules and the
// reference are all read from here.
#include <map>

#include "specs/presets.hpp"
#include "specs/spec_key_builders.hpp"

namespace dvrdiff::detail {
namespace {

const VolumeSpec& volume(const Spec& s) { return s.scene.volume; }
bool generator_is(const Spec& s, Generator g) {
  return volume(s).source == VolumeSource::Generator && volume(s).generator.generator == g;
}

// The variants of the spec's objects.
constexpr Variant kGeneratorSource{"", "{}", [](const Spec& s, std::size_t) {
                                 return volume(s).source == VolumeSource::Generator;
                               }};
constexpr Variant kCheckerboard{"generator checkerboard", "{}", [](const Spec& s, std::size_t) {
                              return generator_is(s, Generator::Checkerboard);
                            }};
constexpr Variant kRamp{"generator ramp", R"({"scene": {"volume": {"generator": "ramp"}}})",
                    [](const Spec& s, std::size_t) { return generator_is(s, Generator::Ramp); }};
constexpr Variant kMarschnerLobb{
    "generator marschner-lobb", R"({"scene": {"volume": {"generator": "marschner-lobb"}}})",
    [](const Spec& s, std::size_t) { return generator_is(s, Generator::MarschnerLobb); }};
constexpr Variant kVfCheckerboard{
    "generator vfcheckerboard", R"({"scene": {"volume": {"generator": "vfcheckerboard"}}})",
    [](const Spec& s, std::size_t) { return generator_is(s, Generator::VfCheckerboard); }};
constexpr Variant kLowHigh{"generator checkerboard, ramp or vfcheckerboard", "{}",
                       [](const Spec& s, std::size_t) {
                         return volume(s).source == VolumeSource::Generator &&
                                volume(s).generator.generator != Generator::MarschnerLobb;
                       }};
constexpr Variant kFile{"file", R"({"scene": {"volume": {"file": "volume.nrrd"}}})",
                    [](const Spec& s, std::size_t) { return volume(s).source == VolumeSource::File; }};
constexpr Variant kRaw{"file, raw format",
                   R"({"scene": {"volume": {"file": "volume.raw", "dims": [2, 2, 2]}}})",
                   [](const Spec& s, std::size_t) {
                     return volume(s).source == VolumeSource::File &&
                            resolve_volume_format(volume(s).file) == VolumeFormat::Raw;
                   }};
constexpr Variant kParallel{"projection parallel", "{}", [](const Spec& s, std::size_t) {
                          return s.view.projection == Projection::Parallel;
                        }};
constexpr Variant kPerspective{"projection perspective", R"({"view": {"projection": "perspective"}})",
                           [](const Spec& s, std::size_t) {
                             return s.view.projection == Projection::Perspective;
                           }};
constexpr Variant kTmf{"filter tmf", R"({"reconstruction": {"interpolation": {"filter": "tmf"}}})",
                   [](const Spec& s, std::size_t) {
                     return s.reconstruction.interpolation.kind == FilterKind::Tmf;
                   }};
constexpr Variant kRegular{"pattern REG", "{}", [](const Spec& s, std::size_t) {
                         return s.reconstruction.sampling.pattern == SamplingPattern::Regular;
                       }};
constexpr Variant kCellFace{"pattern CF", R"({"reconstruction": {"sampling": {"pattern": "CF"}}})",
                        [](const Spec& s, std::size_t) {
                          return s.reconstruction.sampling.pattern == SamplingPattern::CellFace;
                        }};
constexpr Variant kSlicing{"pattern VS", R"({"reconstruction": {"sampling": {"pattern": "VS"}}})",
                       [](const Spec& s, std::size_t) {
                         return s.reconstruction.sampling.pattern == SamplingPattern::VolumeSlicing;
                       }};
constexpr Variant kViewSlicing{"pattern VS, orientation view",
                           R"({"reconstruction": {"sampling": {"pattern": "VS"}}})",
                           [](const Spec& s, std::size_t) {
                             const SamplingSpec& p = s.reconstruction.sampling;
                             return p.pattern == SamplingPattern::VolumeSlicing &&
                                    p.orientation == SliceOrientation::View;
                           }};
constexpr Variant kGaussian{"profile GAUSSIAN",
                        R"({"algorithm": {"engine": "splat"},
                "reconstruction": {"data_location": "VOXEL", "sampling": {"pattern": "NONE"},
                                   "footprint": {"profile": "GAUSSIAN"}}})",
                        [](const Spec& s, std::size_t) {
                          return s.reconstruction.footprint.profile == FootprintProfile::Gaussian;
                        }};
constexpr Variant kBinary{"type BIN", R"({"classification": {"surface": {"type": "BIN"}}})",
                      [](const Spec& s, std::size_t) {
                        return s.classification.surface.type == SurfaceType::Binary;
                      }};
constexpr Variant kIso{"type ISO", R"({"classification": {"surface": {"type": "ISO"}}})",
                   [](const Spec& s, std::size_t) {
                     return s.classification.surface.type == SurfaceType::IsoValue;
                   }};
constexpr Variant kRegionBoundary{"type RB", R"({"classification": {"surface": {"type": "RB",
                              "boundaries": [{"value": 0}, {"value": 255}]}}})",
                              [](const Spec& s, std::size_t) {
                                return s.classification.surface.type == SurfaceType::RegionBoundary;
                              }};
constexpr Variant kCentralDifference{"method CENTDIFF", "{}", [](const Spec& s, std::size_t) {
                                   return s.gradient.method == GradientMethod::CentralDifference;
                                 }};
constexpr Variant kGradientFilter{"method FILTER", R"({"gradient": {"method": "FILTER"}})",
                              [](const Spec& s, std::size_t) {
                                return s.gradient.method == GradientMethod::Filter;
                              }};
constexpr Variant kConstant{"integration CONST", R"({"color_lighting": {"integration": "CONST"}})",
                        [](const Spec& s, std::size_t) {
                          return s.color_lighting.integration == ColorIntegration::Constant;
                        }};
constexpr Variant kPhong{"model phong", R"({"color_lighting": {"lighting": "phong"}})",
                     [](const Spec& s, std::size_t) {
                       return s.color_lighting.lighting.model == LightingModel::Phong;
                     }};
constexpr Variant kCorrected{"convention power or exponential", "{}", [](const Spec& s, std::size_t) {
                           return s.color_lighting.opacity_correction != OpacityCorrection::None;
                         }};
constexpr Variant kVolpack{"engine volpack", R"({"algorithm": {"engine": "volpack"}})",
                       [](const Spec& s, std::size_t) {
                         return s.algorithm.engine == Engine::Volpack;
                       }};

constexpr Range kUnit{at_least(0), at_most(1)};
constexpr Range kPositive{above(0), kNone};
constexpr Range kNonNegative{at_least(0), kNone};

void scene_keys(KeyTable& t) {
  t.group(kAlways, "scene");
  KeyRow& v = t.object(kAlways, "scene.volume", "object",
                       "`{\"generator\": ...}` or `{\"file\": ...}`",
                       "the volume: one of the paper's test volumes, or a volume file");
  v.begin = [](ObjectReader& o, Spec& s) {
    const bool is_file = o.has("file");
    if (is_file == o.has("generator"))
      throw Error(ErrorKind::Spec, o.path() + ": give exactly one of \"generator\" or \"file\"");
    s.scene.volume = VolumeSpec{};
    s.scene.volume.source = is_file ? VolumeSource::File : VolumeSource::Generator;
  };
  t.enumeration(kGeneratorSource, "scene.volume.generator", kGenerators,
                DVRDIFF_FIELD(s.scene.volume.generator.generator),
                "which test volume to generate (docs/data.md); give exactly one of "
                "`generator` and `file`",
                [](Spec& s, std::size_t) {
                  GeneratorParams& g = s.scene.volume.generator;
                  restart_object(g, &GeneratorParams::generator);
                  g.n = g.generator == Generator::Ramp ? 4 : g.generator == Generator::MarschnerLobb ? 41 : 3;
                });
  t.integer(kCheckerboard, "scene.volume.n", DVRDIFF_FIELD(s.scene.volume.generator.n),
            {at_least(1), at_most(4096)}, "samples per axis (n³ samples)");
  t.integer(kCheckerboard, "scene.volume.d", DVRDIFF_FIELD(s.scene.volume.generator.d),
            {at_least(1), at_most(4096)}, "check width, in samples");
  t.enumeration(kCheckerboard, "scene.volume.rule", kCheckerRules,
                DVRDIFF_FIELD(s.scene.volume.generator.rule), "how Eq. 5 is read");
  t.integer(kRamp, "scene.volume.n", DVRDIFF_FIELD(s.scene.volume.generator.n),
            {at_least(2), at_most(4096)}, "samples per axis (n³ samples)");
  t.enumeration(kRamp, "scene.volume.axis", kRampAxes, DVRDIFF_FIELD(s.scene.volume.generator.axis),
                "the direction the ramp rises in");
  t.integer(kMarschnerLobb, "scene.volume.n", DVRDIFF_FIELD(s.scene.volume.generator.n),
            {at_least(2), at_most(4096)}, "samples per axis over [-1, 1]³");
  t.number(kMarschnerLobb, "scene.volume.fm", DVRDIFF_FIELD(s.scene.volume.generator.fm), kPositive,
           "f_M, the frequency of the radial modulation");
  t.number(kMarschnerLobb, "scene.volume.alpha", DVRDIFF_FIELD(s.scene.volume.generator.alpha),
           kNonNegative, "α, the weight of the modulation");
  t.enumeration(kMarschnerLobb, "scene.volume.lattice", kLattices,
                DVRDIFF_FIELD(s.scene.volume.generator.lattice), "where the n samples of an axis sit");
  t.integer(kVfCheckerboard, "scene.volume.block_size",
            DVRDIFF_FIELD(s.scene.volume.generator.block_size), {at_least(1), at_most(1024)},
            "edge of each of the 3×3 blocks, in samples: the volume is 3bs × 3bs × bs");
  KeyRow& blocks = t.array(kVfCheckerboard, "scene.volume.blocks",
                           DVRDIFF_FIELD(s.scene.volume.generator.blocks), "array of 9 blocks",
                           "exactly 9 `{\"d\", \"step\"}` objects",
                           "per block (numbered 3 row + column, row 0 at the bottom) the "
                           "triangle wave of each axis",
                           "an array of 9 blocks");
  blocks.min_items = blocks.max_items = 9;
  blocks.reference.default_text = "the nine blocks of the paper's Fig. 19";
  t.integers3(kVfCheckerboard, "scene.volume.blocks[].d",
              DVRDIFF_FIELD(s.scene.volume.generator.blocks[i].d), "[dx, dy, dz]",
              "integers in [1, 1024]", "half period of the triangle wave per axis, in samples",
              {at_least(1), at_most(1024)})
      .reference.required = true;
  t.integers3(kVfCheckerboard, "scene.volume.blocks[].step",
              DVRDIFF_FIELD(s.scene.volume.generator.blocks[i].step), "[sx, sy, sz]",
              "integers, 1 ≤ step ≤ d per axis", "quantisation step of the triangle wave per axis")
      .reference.required = true;
  t.number(kLowHigh, "scene.volume.low", DVRDIFF_FIELD(s.scene.volume.generator.low),
           {kNone, kNone, nullptr, true}, "L, the low data value")
      .reference.range = "finite";
  t.number(kLowHigh, "scene.volume.high", DVRDIFF_FIELD(s.scene.volume.generator.high),
           {kNone, kNone, nullptr, true}, "H, the high data value")
      .reference.range = "finite";

  t.string(kFile, "scene.volume.file", DVRDIFF_FIELD(s.scene.volume.file.path), "string",
           "a file path (relative to the working directory)",
           "the volume file to read; give exactly one of `generator` and `file`")
      .reference.required = true;
  t.enumeration(kFile, "scene.volume.format", kVolumeFormats, DVRDIFF_FIELD(s.scene.volume.file.format),
                "how the file is read");
  t.enumeration(kRaw, "scene.volume.type", kScalarTypes, DVRDIFF_FIELD(s.scene.volume.file.type),
                "sample type of the file");
  t.enumeration(kRaw, "scene.volume.endian", kEndians, DVRDIFF_FIELD(s.scene.volume.file.endian),
                "byte order of multi-byte samples");
  KeyRow& dims = t.integers3(kRaw, "scene.volume.dims", DVRDIFF_FIELD(s.scene.volume.file.dims),
                             "[nx, ny, nz]", "integers ≥ 1", "samples per axis, x fastest",
                             {at_least(1), kNone, "an integer >= 1 (a raw file needs its dims)"});
  dims.reference.required = true;
  // Without dims, a file no reader takes is an input error, not a missing key.
  dims.on_missing = [](const Spec& s) {
    const std::string unknown =
        unknown_volume_format_message(s.scene.volume.file, "scene.volume.type and scene.volume.dims");
    if (!unknown.empty()) throw_input_error(unknown);
  };
  t.integer(kRaw, "scene.volume.header_bytes", DVRDIFF_FIELD(s.scene.volume.file.header_bytes),
            kNonNegative, "bytes skipped at the start of the file; the rest must be exactly the samples");
  t.vec3(kFile, "scene.volume.spacing", DVRDIFF_FIELD(s.scene.volume.file.spacing), "[sx, sy, sz]",
         "each > 0", "grid spacing in world units, overriding the file's", kPositive)
      .reference.default_text = "the file's (raw: [1, 1, 1])";
  t.vec3(kFile, "scene.volume.origin", DVRDIFF_FIELD(s.scene.volume.file.origin), "[x, y, z]",
         "numbers", "world position of sample (0, 0, 0), overriding the file's")
      .reference.default_text = "the file's (raw: [0, 0, 0])";
  t.boolean(kFile, "scene.volume.allow_nonfinite", DVRDIFF_FIELD(s.scene.volume.file.allow_nonfinite),
            "accept NaN and ±Inf samples instead of failing");

  t.color(kAlways, "scene.background", DVRDIFF_FIELD(s.scene.background),
          "background colour, behind the volume (linear)");
  t.array(kAlways, "scene.lights", DVRDIFF_FIELD(s.scene.lights), "array of lights",
          "objects below; [] for none", "the light sources of Phong shading", "an array of lights");
  KeyRow& direction = t.add(kAlways, "scene.lights[].direction", KeyKind::Value,
                            "[x, y, z] or \"view\"",
                            "world direction toward the light (need not be unit length); \"view\" "
                            "is a headlight along the viewing direction");
  direction.reference.range = "a non-zero vector";
  direction.read = [](const Json& j, const std::string& p, Spec& s, std::size_t i) {
    std::optional<Vec3>& d = s.scene.lights[i].direction;
    d.reset();
    if (j.is_string() && j.get<std::string>() == "view") return;
    const auto n = json_numbers(j, p, 3, 3);
    d = Vec3{n[0], n[1], n[2]};
  };
  direction.write = [](const Spec& s, std::size_t i) {
    const std::optional<Vec3>& d = s.scene.lights[i].direction;
    return d ? Json::array({(*d)[0], (*d)[1], (*d)[2]}) : Json("view");
  };
  t.vec3(kAlways, "scene.lights[].color", DVRDIFF_FIELD(s.scene.lights[i].color), "[r, g, b]",
         "each ≥ 0; one number g means [g, g, g]", "light colour and intensity", kNonNegative, true);
}

void view_keys(KeyTable& t) {
  t.group(kAlways, "view");
  t.enumeration(kAlways, "view.projection", kProjections, DVRDIFF_FIELD(s.view.projection),
                "the camera model")
      .selector = true;
  t.enumeration(kAlways, "view.units", kViewUnits, DVRDIFF_FIELD(s.view.units),
                "units of view.eye, view.look_at and view.parallel_extent");
  t.vec3(kAlways, "view.eye", DVRDIFF_FIELD(s.view.eye), "[x, y, z]", "≠ view.look_at",
         "the eye position, in view.units");
  t.vec3(kAlways, "view.look_at", DVRDIFF_FIELD(s.view.look_at), "[x, y, z]",
         "at least 1e-9 · max(|eye|, |look_at|) and 1e-150 from view.eye",
         "the point at the centre of the image, in view.units");
  t.vec3(kAlways, "view.up", DVRDIFF_FIELD(s.view.up), "[x, y, z]", "not parallel to look_at − eye",
         "the direction that is up in the image (made orthogonal to the view direction)");
  t.number(kParallel, "view.parallel_extent", DVRDIFF_FIELD(s.view.parallel_extent), kPositive,
           "height of the view window, in view.units (its width follows the image's aspect); at "
           "least 1e-9 · max(|eye|, |look_at|, 1 in bbox units) and 1e-150, so that pixels are "
           "distinct rays");
  t.number(kPerspective, "view.fov", DVRDIFF_FIELD(s.view.fov),
           {above(0), below(180), "degrees in (0, 180)"}, "vertical field of view, degrees");
}

void image_keys(KeyTable& t) {
  t.enumeration(kAlways, "optical_model", kOpticalModels, DVRDIFF_FIELD(s.optical_model),
                "what a ray accumulates");
  t.group(kAlways, "image");
  t.integer(kAlways, "image.width", DVRDIFF_FIELD(s.image.width), {at_least(1), at_most(16384)},
            "image width, pixels");
  t.integer(kAlways, "image.height", DVRDIFF_FIELD(s.image.height), {at_least(1), at_most(16384)},
            "image height, pixels");
  t.integer(kAlways, "image.supersampling", DVRDIFF_FIELD(s.image.supersampling),
            {at_least(1), at_most(16)},
            "N: N×N rays per pixel on a regular pattern, averaged; width × height × N² at most "
            "16384² rays");
}

void reconstruction_keys(KeyTable& t) {
  const std::string r = "reconstruction.";
  t.group(kAlways, "reconstruction");
  t.enumeration(kAlways, r + "geometry", kGeometryRules, DVRDIFF_FIELD(s.reconstruction.geometry),
                "grid geometry the spec asks of its volume; checked against the volume before a "
                "render");
  t.enumeration(kAlways, r + "data_location", kDataLocations,
                DVRDIFF_FIELD(s.reconstruction.data_location),
                "the paper's data models: where the material of a sample sits");
  t.enumeration(kAlways, r + "boundary", kBoundaries, DVRDIFF_FIELD(s.reconstruction.boundary),
                "how reads outside the grid are answered");
  t.group(kAlways, r + "interpolation");
  t.enumeration(kAlways, r + "interpolation.filter", kFilterKinds,
                DVRDIFF_FIELD(s.reconstruction.interpolation.kind), "the reconstruction filter",
                [](Spec& s, std::size_t) { restart_object(s.reconstruction.interpolation, &FilterSpec::kind); })
      .selector = true;
  t.integer(kTmf, r + "interpolation.continuity", DVRDIFF_FIELD(s.reconstruction.interpolation.continuity),
            {at_least(-1), at_most(3)},
            "C of Teem's tmf:D,C,A: the filter is C^continuity (−1: discontinuous)");
  t.integer(kTmf, r + "interpolation.ef", DVRDIFF_FIELD(s.reconstruction.interpolation.ef),
            {at_least(1), at_most(4)}, "A of tmf:D,C,A: the filter's error-filter order (accuracy)");
  t.boolean(kTmf, r + "interpolation.interpolating",
            DVRDIFF_FIELD(s.reconstruction.interpolation.interpolating),
            "true: an interpolating filter (Teem's D = 0); false: approximating (D = n)");
  t.number(kTmf, r + "interpolation.parameter", DVRDIFF_FIELD(s.reconstruction.interpolation.parameter),
           {}, "Teem's free parameter a of the filter");
  t.group(kAlways, r + "sampling");
  t.enumeration(kAlways, r + "sampling.pattern", kSamplingPatterns,
                DVRDIFF_FIELD(s.reconstruction.sampling.pattern),
                "where samples are taken along a ray (NONE for the splat engine)",
                [](Spec& s, std::size_t) { restart_object(s.reconstruction.sampling, &SamplingSpec::pattern); })
      .selector = true;
  t.number(kRegular, r + "sampling.step", DVRDIFF_FIELD(s.reconstruction.sampling.step), kPositive,
           "distance between samples, voxel units (multiples of the smallest grid spacing)");
  t.enumeration(kRegular, r + "sampling.origin", kRegularOrigins,
                DVRDIFF_FIELD(s.reconstruction.sampling.origin), "where the first sample sits");
  t.number(kRegular, r + "sampling.jitter", DVRDIFF_FIELD(s.reconstruction.sampling.jitter),
           {at_least(0), at_most(1), "a fraction of the step in [0, 1]; 0 = no jitter"},
           "per-ray offset of the lattice, jitter x u x step, u in [0, 1) a hash of the seed, the "
           "pixel and the subpixel (deterministic; against wood-grain); 0 = off");
  t.integer(kRegular, r + "sampling.jitter_seed", DVRDIFF_FIELD(s.reconstruction.sampling.jitter_seed),
            {at_least(0), at_most(2147483647), "an integer >= 0"}, "the seed of the jitter");
  t.enumeration(kCellFace, r + "sampling.faces", kCellFaces, DVRDIFF_FIELD(s.reconstruction.sampling.faces),
                "which cell-face crossings are samples");
  t.number(kSlicing, r + "sampling.spacing", DVRDIFF_FIELD(s.reconstruction.sampling.spacing), kPositive,
           "distance between slices, voxel units");
  t.enumeration(kSlicing, r + "sampling.orientation", kSliceOrientations,
                DVRDIFF_FIELD(s.reconstruction.sampling.orientation), "how the slices are oriented");
  t.enumeration(kViewSlicing, r + "sampling.first_slice", kFirstSlices,
                DVRDIFF_FIELD(s.reconstruction.sampling.first_slice), "where the slices start");
  t.number(kAlways, r + "termination", DVRDIFF_FIELD(s.reconstruction.termination),
           {above(0), at_most(1), "an opacity in (0, 1]; 1 = none"},
           "early ray termination: stop once the accumulated opacity reaches it; 1 = never");
  t.group(kAlways, r + "footprint");
  t.enumeration(kAlways, r + "footprint.profile", kFootprintProfiles,
                DVRDIFF_FIELD(s.reconstruction.footprint.profile),
                "the footprint of the splat engine (NONE for the ray caster)",
                [](Spec& s, std::size_t) { restart_object(s.reconstruction.footprint, &FootprintSpec::profile); })
      .selector = true;
  t.number(kGaussian, r + "footprint.radius", DVRDIFF_FIELD(s.reconstruction.footprint.radius),
           kPositive, "kernel radius R, voxel units");
  t.number(kGaussian, r + "footprint.sigma", DVRDIFF_FIELD(s.reconstruction.footprint.sigma),
           kPositive, "Gaussian standard deviation σ, voxel units");
  t.integer(kGaussian, r + "footprint.table_size", DVRDIFF_FIELD(s.reconstruction.footprint.table_size),
            {at_least(2), at_most(1 << 20)}, "entries of the radial footprint table (indexed by r²)");
  t.boolean(kGaussian, r + "footprint.sheet_buffer", DVRDIFF_FIELD(s.reconstruction.footprint.sheet_buffer),
            "composite axis-aligned sheet buffers instead of every splat");
  t.boolean(kGaussian, r + "footprint.low_pass", DVRDIFF_FIELD(s.reconstruction.footprint.low_pass),
            "apply EWA's screen-space low-pass filter");
  t.integer(kAlways, r + "macrocell_size", DVRDIFF_FIELD(s.reconstruction.macrocell_size),
            {at_least(1), at_most(256)}, "edge of the macrocells of the empty-space bounds, in cells");
}

void classification_keys(KeyTable& t) {
  const std::string c = "classification.";
  t.group(kAlways, "classification");
  t.enumeration(kAlways, c + "color_domain", kColorDomains, DVRDIFF_FIELD(s.classification.color_domain),
                "AS: colour depends on opacity; NAS: colour is a material property");
  t.points<2>(kAlways, c + "opacity", DVRDIFF_FIELD(s.classification.opacity), "[[value, alpha], ...]",
              "at least one point; values nondecreasing; alpha in [0, 1]",
              "the opacity transfer function, piecewise linear in the data value", 1, kUnit,
              "at least one [value, alpha] point");
  t.points<4>(kAlways, c + "color", DVRDIFF_FIELD(s.classification.color), "[[value, r, g, b], ...]",
              "at least one point; values nondecreasing; r, g, b in [0, 1]",
              "the colour transfer function, piecewise linear in the data value", 1, kUnit,
              "at least one [value, r, g, b] point");
  t.group(kAlways, c + "surface");
  t.enumeration(kAlways, c + "surface.type", kSurfaceTypes, DVRDIFF_FIELD(s.classification.surface.type),
                "Levoy's surface classification, if any",
                [](Spec& s, std::size_t) { restart_object(s.classification.surface, &SurfaceSpec::type); })
      .selector = true;
  t.pair(kBinary, c + "surface.range", DVRDIFF_FIELD(s.classification.surface.range), "[low, high]",
         "low ≤ high", "the closed data range of the material");
  t.color(kBinary, c + "surface.color", DVRDIFF_FIELD(s.classification.surface.color),
          "the material's colour");
  t.number(kBinary, c + "surface.opacity", DVRDIFF_FIELD(s.classification.surface.opacity), kUnit,
           "the material's opacity");
  t.color(kIso, c + "surface.color", DVRDIFF_FIELD(s.classification.surface.color),
          "the surface's colour");
  KeyRow& contours = t.array(kIso, c + "surface.contours", DVRDIFF_FIELD(s.classification.surface.contours),
                             "array of contours", "at least one",
                             "iso-value contours (Levoy 1988, Eq. 3)", "a non-empty array of contours");
  contours.min_items = 1;
  t.number(kIso, c + "surface.contours[].value", DVRDIFF_FIELD(s.classification.surface.contours[i].value),
           {}, "f_v, the iso-value")
      .reference.required = true;
  t.number(kIso, c + "surface.contours[].thickness",
           DVRDIFF_FIELD(s.classification.surface.contours[i].thickness), kPositive,
           "r, the transition thickness, in the gradient's length unit (gradient.units)");
  t.number(kIso, c + "surface.contours[].opacity",
           DVRDIFF_FIELD(s.classification.surface.contours[i].opacity), kUnit, "α_v, the surface opacity");
  t.array(kRegionBoundary, c + "surface.boundaries", DVRDIFF_FIELD(s.classification.surface.boundaries),
          "array of boundaries", "at least 2", "region boundaries between materials (Levoy 1988, Eq. 4)",
          "an array of region boundaries")
      .reference.required = true;
  KeyRow& value = t.number(kRegionBoundary, c + "surface.boundaries[].value",
                           DVRDIFF_FIELD(s.classification.surface.boundaries[i].value), {},
                           "f_vn, the data value of the material");
  value.reference.range = "strictly increasing along the list";
  value.reference.required = true;
  t.number(kRegionBoundary, c + "surface.boundaries[].opacity",
           DVRDIFF_FIELD(s.classification.surface.boundaries[i].opacity), kUnit, "α_vn, its opacity");
  t.color(kRegionBoundary, c + "surface.boundaries[].color",
          DVRDIFF_FIELD(s.classification.surface.boundaries[i].color), "its colour");
  t.enumeration(kAlways, c + "combine", kSurfaceCombines, DVRDIFF_FIELD(s.classification.combine),
                "how a surface classification relates to the transfer function");
  t.points<2>(kAlways, c + "gradient_scaling", DVRDIFF_FIELD(s.classification.gradient_scaling),
              "[[magnitude, scale], ...]", "magnitudes nondecreasing; both ≥ 0",
              "Levoy's gradient-magnitude table G(|∇f|), piecewise linear; [] means G = 1 for ISO "
              "and BIN and G = |∇f| for RB",
              0, kNonNegative, nullptr);
  t.enumeration(kAlways, c + "gradient_scaling_target", kScalingTargets,
                DVRDIFF_FIELD(s.classification.gradient_scaling_target), "what G scales");
}

void gradient_keys(KeyTable& t) {
  t.group(kAlways, "gradient");
  t.enumeration(kAlways, "gradient.method", kGradientMethods, DVRDIFF_FIELD(s.gradient.method),
                "how gradients are estimated",
                [](Spec& s, std::size_t) { restart_object(s.gradient, &GradientSpec::method); })
      .selector = true;
  t.number(kCentralDifference, "gradient.centdiff_scale", DVRDIFF_FIELD(s.gradient.centdiff_scale),
           kPositive, "(f[i+1] − f[i−1]) × scale; the paper's Eq. 1 literally is 1");
  t.integer(kGradientFilter, "gradient.continuity", DVRDIFF_FIELD(s.gradient.continuity),
            {at_least(-1), at_most(3)}, "C of Möller's derivative filter tmf:1,C,A");
  t.integer(kGradientFilter, "gradient.ef", DVRDIFF_FIELD(s.gradient.ef), {at_least(1), at_most(4)},
            "A of tmf:1,C,A: the error-filter order");
  t.number(kGradientFilter, "gradient.parameter", DVRDIFF_FIELD(s.gradient.parameter), {},
           "Teem's free parameter a of the filter");
  t.enumeration(kAlways, "gradient.boundary", kBoundaries, DVRDIFF_FIELD(s.gradient.boundary),
                "how stencil reads outside the grid are answered");
  t.enumeration(kAlways, "gradient.units", kGradientUnits, DVRDIFF_FIELD(s.gradient.units),
                "the length unit of gradients");
  t.enumeration(kAlways, "pipeline_order", kPipelineOrders, DVRDIFF_FIELD(s.pipeline_order),
                "whether data or classified colours are interpolated");
}

void color_lighting_keys(KeyTable& t) {
  const std::string c = "color_lighting.";
  t.group(kAlways, "color_lighting");
  t.enumeration(kAlways, c + "integration", kColorIntegrations,
                DVRDIFF_FIELD(s.color_lighting.integration),
                "how a sample's colour becomes an interval's contribution")
      .selector = true;
  t.number(kConstant, c + "constant", DVRDIFF_FIELD(s.color_lighting.constant), kPositive,
           "the constant colours are multiplied by");
  t.enumeration(kAlways, c + "direction", kCompositingDirections, DVRDIFF_FIELD(s.color_lighting.direction),
                "compositing order");
  t.enumeration(kAlways, c + "composite_color", kCompositeColors,
                DVRDIFF_FIELD(s.color_lighting.composite_color), "which colour represents an interval");
  t.enumeration(kAlways, c + "equation", kCompositingEquations, DVRDIFF_FIELD(s.color_lighting.equation),
                "the compositing equation");
  t.object(kAlways, c + "lighting", "string or object", "\"none\", \"phong\" or `{\"model\": ...}`",
           "the lighting model; a string names the model with its default parameters")
      .string_form = true;
  t.enumeration(kAlways, c + "lighting.model", kLightingModels, DVRDIFF_FIELD(s.color_lighting.lighting.model),
                "the lighting model",
                [](Spec& s, std::size_t) { restart_object(s.color_lighting.lighting, &LightingSpec::model); })
      .selector = true;
  t.number(kPhong, c + "lighting.ambient", DVRDIFF_FIELD(s.color_lighting.lighting.ambient), kNonNegative,
           "k_a, the ambient coefficient");
  t.number(kPhong, c + "lighting.diffuse", DVRDIFF_FIELD(s.color_lighting.lighting.diffuse), kNonNegative,
           "k_d, the diffuse coefficient");
  t.number(kPhong, c + "lighting.specular", DVRDIFF_FIELD(s.color_lighting.lighting.specular), kNonNegative,
           "k_s, the specular coefficient");
  t.number(kPhong, c + "lighting.shininess", DVRDIFF_FIELD(s.color_lighting.lighting.shininess),
           kNonNegative, "n, the specular exponent");
  t.boolean(kPhong, c + "lighting.two_sided", DVRDIFF_FIELD(s.color_lighting.lighting.two_sided),
            "|N·L| instead of max(0, N·L)");
  t.pair(kPhong, c + "lighting.depth_cue", DVRDIFF_FIELD(s.color_lighting.lighting.depth_cue), "[k1, k2]",
         "k1 > 0, k2 ≥ 0",
         "depth cueing 1 / (k1 + k2 d), d the distance from the image plane (world units)");
  t.enumeration(kAlways, c + "opacity_precision", kOpacityPrecisions,
                DVRDIFF_FIELD(s.color_lighting.opacity_precision), "precision of the accumulated opacity");
  t.group(kAlways, c + "opacity_correction");
  t.enumeration(kAlways, c + "opacity_correction.convention", kOpacityCorrections,
                DVRDIFF_FIELD(s.color_lighting.opacity_correction),
                "opacity correction for an interval of length Δ; always explicit, since "
                "renderers differ silently here")
      .selector = true;
  t.number(kCorrected, c + "opacity_correction.unit", DVRDIFF_FIELD(s.color_lighting.correction_unit),
           kPositive, "u, the interval length at which alpha is used as classified, voxel units");
}

void algorithm_keys(KeyTable& t) {
  t.group(kAlways, "algorithm");
  t.enumeration(kAlways, "algorithm.engine", kEngines, DVRDIFF_FIELD(s.algorithm.engine),
                "which engine renders the spec");
  KeyRow& preset = t.string(kAlways, "algorithm.preset", DVRDIFF_FIELD(s.algorithm.preset),
                            "string or null", "",
                            "the preset this spec starts from (its items are overridden by the "
                            "file's and by --set); null: none",
                            true);
  for (const PresetInfo& p : preset_infos())
    preset.reference.values.push_back({std::string(p.name), "", std::string(p.citation)});
  t.boolean(kAlways, "algorithm.empty_space_bounds", DVRDIFF_FIELD(s.algorithm.empty_space_bounds),
            "skip empty macrocells (ray caster); never changes an image");
  KeyRow& mode = t.enumeration(kVolpack, "algorithm.volpack_mode", kVolpackModes,
                               DVRDIFF_FIELD(s.algorithm.volpack_mode),
                               "which VolPack render call (docs/volpack.md)");
  mode.misplaced = [](const Spec& s) {
    std::string message = "algorithm.volpack_mode: given with algorithm.engine ";
    message += enum_name<Engine>(kEngines, s.algorithm.engine);
    message += " (expected only with algorithm.engine volpack)";
    return message;
  };
}

struct Index {
  std::vector<KeyRow> rows;
  std::map<std::string, std::vector<const KeyRow*>, std::less<>> children;
  std::map<std::string, const KeyRow*, std::less<>> by_path;
};

const Index& index() {
  static const Index built = [] {
    KeyTable t;
    scene_keys(t);
    view_keys(t);
    image_keys(t);
    reconstruction_keys(t);
    classification_keys(t);
    gradient_keys(t);
    color_lighting_keys(t);
    algorithm_keys(t);
    Index out;
    out.rows = t.take();
    for (const KeyRow& r : out.rows) {
      out.children[r.parent].push_back(&r);
      if (r.kind != KeyKind::Value) out.by_path.emplace(r.path, &r);
    }
    return out;
  }();
  return built;
}

}  // namespace

const std::vector<KeyRow>& key_rows() { return index().rows; }

const std::vector<const KeyRow*>& child_rows(const std::string& parent) {
  static const std::vector<const KeyRow*> kNoRows;
  const auto it = index().children.find(parent);
  return it == index().children.end() ? kNoRows : it->second;
}

const KeyRow* find_row(const std::string& path) {
  const auto it = index().by_path.find(path);
  return it == index().by_path.end() ? nullptr : it->second;
}

}  // namespace dvrdiff::detail
