// The spec reference (docs/spec-reference.md): one row per key. The names and descriptions
// of enum values are the enum tables' own; every default is computed by parsing the key's
// context with spec_from_json() and reading the key back from to_json(), so the reference
// states what the parser does. Ranges restate validate(); tests check each bound against it.
#include "specs/spec_reference.hpp"

#include <charconv>
#include <limits>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

template <class E>
std::vector<SpecEnumValue> values_of(std::span<const EnumEntry<E>> table) {
  std::vector<SpecEnumValue> out;
  for (const auto& e : table)
    out.push_back({std::string(e.name), std::string(e.alias), std::string(e.description)});
  return out;
}

std::optional<SpecBound> at_least(double v) { return SpecBound{v, false}; }
std::optional<SpecBound> above(double v) { return SpecBound{v, true}; }
std::optional<SpecBound> at_most(double v) { return SpecBound{v, false}; }
std::optional<SpecBound> below(double v) { return SpecBound{v, true}; }
constexpr std::nullopt_t kNone = std::nullopt;

// The key list, written group by group; `variant` sets the context of the keys after it.
class KeyList {
 public:
  void variant(std::string when, const char* context_json) {
    when_ = std::move(when);
    context_ = Json::parse(context_json);
  }
  SpecKey& add(std::string path, std::string type, std::string meaning) {
    SpecKey k;
    k.path = std::move(path);
    k.group = k.path.substr(0, k.path.find('.'));
    k.type = std::move(type);
    k.when = when_;
    k.meaning = std::move(meaning);
    k.context = context_;
    keys_.push_back(std::move(k));
    return keys_.back();
  }
  template <class E, std::size_t N>
  SpecKey& enumeration(std::string path, const EnumEntry<E> (&table)[N], std::string meaning) {
    SpecKey& k = add(std::move(path), "enum", std::move(meaning));
    k.values = values_of<E>(table);
    return k;
  }
  SpecKey& number(std::string path, std::optional<SpecBound> min, std::optional<SpecBound> max,
                  std::string meaning) {
    SpecKey& k = add(std::move(path), "number", std::move(meaning));
    k.min = min;
    k.max = max;
    return k;
  }
  SpecKey& integer(std::string path, std::optional<SpecBound> min, std::optional<SpecBound> max,
                   std::string meaning) {
    SpecKey& k = add(std::move(path), "integer", std::move(meaning));
    k.min = min;
    k.max = max;
    return k;
  }
  SpecKey& other(std::string path, std::string type, std::string range, std::string meaning) {
    SpecKey& k = add(std::move(path), std::move(type), std::move(meaning));
    k.range = std::move(range);
    return k;
  }
  std::vector<SpecKey> take() { return std::move(keys_); }

 private:
  std::vector<SpecKey> keys_;
  std::string when_;
  Json context_ = Json::object();
};

const char* const kColor = "each in [0, 1]; one number g means [g, g, g]";

void scene_keys(KeyList& l) {
  l.variant("", "{}");
  l.other("scene.volume", "object", "`{\"generator\": ...}` or `{\"file\": ...}`",
          "the volume: one of the paper's test volumes, or a volume file");
  l.enumeration("scene.volume.generator", kGenerators,
                "which test volume to generate (docs/data.md); give exactly one of "
                "`generator` and `file`");
  l.variant("generator checkerboard", "{}");
  l.integer("scene.volume.n", at_least(1), at_most(4096), "samples per axis (n³ samples)");
  l.integer("scene.volume.d", at_least(1), at_most(4096), "check width, in samples");
  l.enumeration("scene.volume.rule", kCheckerRules, "how Eq. 5 is read");
  l.variant("generator checkerboard, ramp or vfcheckerboard", "{}");
  l.other("scene.volume.low", "number", "finite", "L, the low data value");
  l.other("scene.volume.high", "number", "finite", "H, the high data value");
  l.variant("generator ramp", R"({"scene": {"volume": {"generator": "ramp"}}})");
  l.integer("scene.volume.n", at_least(2), at_most(4096), "samples per axis (n³ samples)");
  l.enumeration("scene.volume.axis", kRampAxes, "the direction the ramp rises in");
  l.variant("generator marschner-lobb", R"({"scene": {"volume": {"generator": "marschner-lobb"}}})");
  l.integer("scene.volume.n", at_least(2), at_most(4096), "samples per axis over [-1, 1]³");
  l.number("scene.volume.fm", above(0), kNone, "f_M, the frequency of the radial modulation");
  l.number("scene.volume.alpha", at_least(0), kNone, "α, the weight of the modulation");
  l.enumeration("scene.volume.lattice", kLattices, "where the n samples of an axis sit");
  l.variant("generator vfcheckerboard", R"({"scene": {"volume": {"generator": "vfcheckerboard"}}})");
  l.integer("scene.volume.block_size", at_least(1), at_most(1024),
            "edge of each of the 3×3 blocks, in samples: the volume is 3bs × 3bs × bs");
  l.other("scene.volume.blocks", "array of 9 blocks", "exactly 9 `{\"d\", \"step\"}` objects",
          "per block (numbered 3 row + column, row 0 at the bottom) the triangle wave of each "
          "axis")
      .default_text = "the nine blocks of the paper's Fig. 19";
  l.other("scene.volume.blocks[].d", "[dx, dy, dz]", "integers in [1, 1024]",
          "half period of the triangle wave per axis, in samples")
      .required = true;
  l.other("scene.volume.blocks[].step", "[sx, sy, sz]", "integers, 1 ≤ step ≤ d per axis",
          "quantisation step of the triangle wave per axis")
      .required = true;

  l.variant("file", R"({"scene": {"volume": {"file": "volume.nrrd"}}})");
  l.other("scene.volume.file", "string", "a file path (relative to the working directory)",
          "the volume file to read; give exactly one of `generator` and `file`")
      .required = true;
  l.enumeration("scene.volume.format", kVolumeFormats, "how the file is read");
  l.other("scene.volume.spacing", "[sx, sy, sz]", "each > 0",
          "grid spacing in world units, overriding the file's")
      .default_text = "the file's (raw: [1, 1, 1])";
  l.other("scene.volume.origin", "[x, y, z]", "numbers",
          "world position of sample (0, 0, 0), overriding the file's")
      .default_text = "the file's (raw: [0, 0, 0])";
  l.other("scene.volume.allow_nonfinite", "boolean", "", "accept NaN and ±Inf samples instead of failing");
  l.variant("file, raw format",
            R"({"scene": {"volume": {"file": "volume.raw", "dims": [2, 2, 2]}}})");
  l.other("scene.volume.dims", "[nx, ny, nz]", "integers ≥ 1", "samples per axis, x fastest")
      .required = true;
  l.enumeration("scene.volume.type", kScalarTypes, "sample type of the file");
  l.enumeration("scene.volume.endian", kEndians, "byte order of multi-byte samples");
  l.integer("scene.volume.header_bytes", at_least(0), kNone,
            "bytes skipped at the start of the file; the rest must be exactly the samples");

  l.variant("", "{}");
  l.other("scene.background", "[r, g, b]", kColor,
          "background colour, behind the volume (linear)");
  l.other("scene.lights", "array of lights", "objects below; [] for none",
          "the light sources of Phong shading");
  l.other("scene.lights[].direction", "[x, y, z] or \"view\"", "a non-zero vector",
          "world direction toward the light (need not be unit length); \"view\" is a headlight "
          "along the viewing direction");
  l.other("scene.lights[].color", "[r, g, b]", "each ≥ 0; one number g means [g, g, g]",
          "light colour and intensity");
}

void view_keys(KeyList& l) {
  l.variant("", "{}");
  l.enumeration("view.projection", kProjections, "the camera model");
  l.enumeration("view.units", kViewUnits,
                "units of view.eye, view.look_at and view.parallel_extent");
  l.other("view.eye", "[x, y, z]", "≠ view.look_at", "the eye position, in view.units");
  l.other("view.look_at", "[x, y, z]", "at least 1e-9 · max(|eye|, |look_at|) and 1e-150 from view.eye",
          "the point at the centre of the image, in view.units");
  l.other("view.up", "[x, y, z]", "not parallel to look_at − eye",
          "the direction that is up in the image (made orthogonal to the view direction)");
  l.variant("projection parallel", "{}");
  l.number("view.parallel_extent", above(0), kNone,
           "height of the view window, in view.units (its width follows the image's aspect); at "
           "least 1e-9 · max(|eye|, |look_at|, 1 in bbox units) and 1e-150, so that pixels are distinct rays");
  l.variant("projection perspective", R"({"view": {"projection": "perspective"}})");
  l.number("view.fov", above(0), below(180), "vertical field of view, degrees");
}

void image_keys(KeyList& l) {
  l.variant("", "{}");
  l.enumeration("optical_model", kOpticalModels, "what a ray accumulates");
  l.integer("image.width", at_least(1), at_most(16384), "image width, pixels");
  l.integer("image.height", at_least(1), at_most(16384), "image height, pixels");
  l.integer("image.supersampling", at_least(1), at_most(16),
            "N: N×N rays per pixel on a regular pattern, averaged; width × height × N² at most "
            "16384² rays");
}

void reconstruction_keys(KeyList& l) {
  const std::string r = "reconstruction.";
  l.variant("", "{}");
  l.enumeration(r + "geometry", kGeometryRules,
                "grid geometry the spec asks of its volume; checked against the volume before a render");
  l.enumeration(r + "data_location", kDataLocations,
                "the paper's data models: where the material of a sample sits");
  l.enumeration(r + "boundary", kBoundaries, "how reads outside the grid are answered");
  l.enumeration(r + "interpolation.filter", kFilterKinds, "the reconstruction filter");
  l.variant("filter tmf", R"({"reconstruction": {"interpolation": {"filter": "tmf"}}})");
  l.integer(r + "interpolation.continuity", at_least(-1), at_most(3),
            "C of Teem's tmf:D,C,A: the filter is C^continuity (−1: discontinuous)");
  l.integer(r + "interpolation.ef", at_least(1), at_most(4),
            "A of tmf:D,C,A: the filter's error-filter order (accuracy)");
  l.other(r + "interpolation.interpolating", "boolean", "",
          "true: an interpolating filter (Teem's D = 0); false: approximating (D = n)");
  l.number(r + "interpolation.parameter", kNone, kNone, "Teem's free parameter a of the filter");
  l.variant("", "{}");
  l.enumeration(r + "sampling.pattern", kSamplingPatterns,
                "where samples are taken along a ray (NONE for the splat engine)");
  l.variant("pattern REG", "{}");
  l.number(r + "sampling.step", above(0), kNone,
           "distance between samples, voxel units (multiples of the smallest grid spacing)");
  l.enumeration(r + "sampling.origin", kRegularOrigins, "where the first sample sits");
  l.number(r + "sampling.jitter", at_least(0), at_most(1),
           "per-ray offset of the lattice, jitter x u x step, u in [0, 1) a hash of the seed, the "
           "pixel and the subpixel (deterministic; against wood-grain); 0 = off");
  l.integer(r + "sampling.jitter_seed", at_least(0), at_most(2147483647), "the seed of the jitter");
  l.variant("pattern CF", R"({"reconstruction": {"sampling": {"pattern": "CF"}}})");
  l.enumeration(r + "sampling.faces", kCellFaces, "which cell-face crossings are samples");
  l.variant("pattern VS", R"({"reconstruction": {"sampling": {"pattern": "VS"}}})");
  l.number(r + "sampling.spacing", above(0), kNone, "distance between slices, voxel units");
  l.enumeration(r + "sampling.orientation", kSliceOrientations,
                "how the slices are oriented");
  l.variant("pattern VS, orientation view", R"({"reconstruction": {"sampling": {"pattern": "VS"}}})");
  l.enumeration(r + "sampling.first_slice", kFirstSlices, "where the slices start");
  l.variant("", "{}");
  l.number(r + "termination", above(0), at_most(1),
           "early ray termination: stop once the accumulated opacity reaches it; 1 = never");
  l.enumeration(r + "footprint.profile", kFootprintProfiles,
                "the footprint of the splat engine (NONE for the ray caster)");
  l.variant("profile GAUSSIAN",
            R"({"algorithm": {"engine": "splat"},
                "reconstruction": {"data_location": "VOXEL", "sampling": {"pattern": "NONE"},
                                   "footprint": {"profile": "GAUSSIAN"}}})");
  l.number(r + "footprint.radius", above(0), kNone, "kernel radius R, voxel units");
  l.number(r + "footprint.sigma", above(0), kNone, "Gaussian standard deviation σ, voxel units");
  l.integer(r + "footprint.table_size", at_least(2), at_most(1 << 20),
            "entries of the radial footprint table (indexed by r²)");
  l.other(r + "footprint.sheet_buffer", "boolean", "",
          "composite axis-aligned sheet buffers instead of every splat");
  l.other(r + "footprint.low_pass", "boolean", "", "apply EWA's screen-space low-pass filter");
  l.variant("", "{}");
  l.integer(r + "macrocell_size", at_least(1), at_most(256),
            "edge of the macrocells of the empty-space bounds, in cells");
}

void classification_keys(KeyList& l) {
  const std::string c = "classification.";
  l.variant("", "{}");
  l.enumeration(c + "color_domain", kColorDomains,
                "AS: colour depends on opacity; NAS: colour is a material property");
  l.other(c + "opacity", "[[value, alpha], ...]",
          "at least one point; values nondecreasing; alpha in [0, 1]",
          "the opacity transfer function, piecewise linear in the data value");
  l.other(c + "color", "[[value, r, g, b], ...]",
          "at least one point; values nondecreasing; r, g, b in [0, 1]",
          "the colour transfer function, piecewise linear in the data value");
  l.enumeration(c + "surface.type", kSurfaceTypes, "Levoy's surface classification, if any");
  l.variant("type BIN", R"({"classification": {"surface": {"type": "BIN"}}})");
  l.other(c + "surface.range", "[low, high]", "low ≤ high", "the closed data range of the material");
  l.other(c + "surface.color", "[r, g, b]", kColor, "the material's colour");
  l.number(c + "surface.opacity", at_least(0), at_most(1), "the material's opacity");
  l.variant("type ISO", R"({"classification": {"surface": {"type": "ISO"}}})");
  l.other(c + "surface.color", "[r, g, b]", kColor, "the surface's colour");
  l.other(c + "surface.contours", "array of contours", "at least one",
          "iso-value contours (Levoy 1988, Eq. 3)");
  l.other(c + "surface.contours[].value", "number", "", "f_v, the iso-value").required = true;
  l.number(c + "surface.contours[].thickness", above(0), kNone,
           "r, the transition thickness, in the gradient's length unit (gradient.units)");
  l.number(c + "surface.contours[].opacity", at_least(0), at_most(1), "α_v, the surface opacity");
  l.variant("type RB", R"({"classification": {"surface": {"type": "RB",
                              "boundaries": [{"value": 0}, {"value": 255}]}}})");
  l.other(c + "surface.boundaries", "array of boundaries", "at least 2",
          "region boundaries between materials (Levoy 1988, Eq. 4)")
      .required = true;
  l.other(c + "surface.boundaries[].value", "number", "strictly increasing along the list",
          "f_vn, the data value of the material")
      .required = true;
  l.number(c + "surface.boundaries[].opacity", at_least(0), at_most(1), "α_vn, its opacity");
  l.other(c + "surface.boundaries[].color", "[r, g, b]", kColor, "its colour");
  l.variant("", "{}");
  l.enumeration(c + "combine", kSurfaceCombines,
                "how a surface classification relates to the transfer function");
  l.other(c + "gradient_scaling", "[[magnitude, scale], ...]",
          "magnitudes nondecreasing; both ≥ 0",
          "Levoy's gradient-magnitude table G(|∇f|), piecewise linear; [] means G = 1 for ISO "
          "and BIN and G = |∇f| for RB");
  l.enumeration(c + "gradient_scaling_target", kScalingTargets, "what G scales");
}

void gradient_keys(KeyList& l) {
  l.variant("", "{}");
  l.enumeration("gradient.method", kGradientMethods, "how gradients are estimated");
  l.variant("method CENTDIFF", "{}");
  l.number("gradient.centdiff_scale", above(0), kNone,
           "(f[i+1] − f[i−1]) × scale; the paper's Eq. 1 literally is 1");
  l.variant("method FILTER", R"({"gradient": {"method": "FILTER"}})");
  l.integer("gradient.continuity", at_least(-1), at_most(3), "C of Möller's derivative filter tmf:1,C,A");
  l.integer("gradient.ef", at_least(1), at_most(4), "A of tmf:1,C,A: the error-filter order");
  l.number("gradient.parameter", kNone, kNone, "Teem's free parameter a of the filter");
  l.variant("", "{}");
  l.enumeration("gradient.boundary", kBoundaries, "how stencil reads outside the grid are answered");
  l.enumeration("gradient.units", kGradientUnits, "the length unit of gradients");
  l.enumeration("pipeline_order", kPipelineOrders,
                "whether data or classified colours are interpolated");
}

void color_lighting_keys(KeyList& l) {
  const std::string c = "color_lighting.";
  l.variant("", "{}");
  l.enumeration(c + "integration", kColorIntegrations,
                "how a sample's colour becomes an interval's contribution");
  l.variant("integration CONST", R"({"color_lighting": {"integration": "CONST"}})");
  l.number(c + "constant", above(0), kNone, "the constant colours are multiplied by");
  l.variant("", "{}");
  l.enumeration(c + "direction", kCompositingDirections, "compositing order");
  l.enumeration(c + "composite_color", kCompositeColors,
                "which colour represents an interval");
  l.enumeration(c + "equation", kCompositingEquations, "the compositing equation");
  l.other(c + "lighting", "string or object", "\"none\", \"phong\" or `{\"model\": ...}`",
          "the lighting model; a string names the model with its default parameters");
  l.enumeration(c + "lighting.model", kLightingModels, "the lighting model");
  l.variant("model phong", R"({"color_lighting": {"lighting": "phong"}})");
  l.number(c + "lighting.ambient", at_least(0), kNone, "k_a, the ambient coefficient");
  l.number(c + "lighting.diffuse", at_least(0), kNone, "k_d, the diffuse coefficient");
  l.number(c + "lighting.specular", at_least(0), kNone, "k_s, the specular coefficient");
  l.number(c + "lighting.shininess", at_least(0), kNone, "n, the specular exponent");
  l.other(c + "lighting.two_sided", "boolean", "", "|N·L| instead of max(0, N·L)");
  l.other(c + "lighting.depth_cue", "[k1, k2]", "k1 > 0, k2 ≥ 0",
          "depth cueing 1 / (k1 + k2 d), d the distance from the image plane (world units)");
  l.variant("", "{}");
  l.enumeration(c + "opacity_precision", kOpacityPrecisions,
                "precision of the accumulated opacity");
  l.enumeration(c + "opacity_correction.convention", kOpacityCorrections,
                "opacity correction for an interval of length Δ; always explicit, since "
                "renderers differ silently here");
  l.variant("convention power or exponential", "{}");
  l.number(c + "opacity_correction.unit", above(0), kNone,
           "u, the interval length at which alpha is used as classified, voxel units");
}

void algorithm_keys(KeyList& l) {
  l.variant("", "{}");
  l.enumeration("algorithm.engine", kEngines, "which engine renders the spec");
  SpecKey& preset = l.other("algorithm.preset", "string or null", "",
                            "the preset this spec starts from (its items are overridden by "
                            "the file's and by --set); null: none");
  for (const PresetInfo& p : preset_infos())
    preset.values.push_back({std::string(p.name), "", std::string(p.citation)});
  l.other("algorithm.empty_space_bounds", "boolean", "",
          "skip empty macrocells (ray caster); never changes an image");
  l.variant("engine volpack", R"({"algorithm": {"engine": "volpack"}})");
  l.enumeration("algorithm.volpack_mode", kVolpackModes,
                "which VolPack render call (docs/volpack.md)");
}


// JSON on one line with spaces: [1.0, 2.0], {"d": [1, 1, 1]}.
std::string inline_json(const Json& j) {
  if (j.is_array() || j.is_object()) {
    std::string out = j.is_array() ? "[" : "{";
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it != j.begin()) out += ", ";
      if (j.is_object()) out += Json(it.key()).dump() + ": ";
      out += inline_json(*it);
    }
    return out + (j.is_array() ? "]" : "}");
  }
  return j.dump(-1, ' ', true);
}

std::vector<SpecKey> build_keys() {
  KeyList list;
  scene_keys(list);
  view_keys(list);
  image_keys(list);
  reconstruction_keys(list);
  classification_keys(list);
  gradient_keys(list);
  color_lighting_keys(list);
  algorithm_keys(list);
  std::vector<SpecKey> keys = list.take();
  for (SpecKey& k : keys) {
    if (k.required) {
      k.default_value = nullptr;
      k.default_text = "required";
      continue;
    }
    const Json full = to_json(spec_from_json(k.context));
    auto ptr = spec_key_pointer(k.path);
    // An object written as a string names its selector: "lighting": "none".
    if (!full.contains(ptr) && full.contains(ptr.parent_pointer()) &&
        full.at(ptr.parent_pointer()).is_string())
      ptr = ptr.parent_pointer();
    if (full.contains(ptr)) k.default_value = full.at(ptr);
    if (k.default_text.empty()) {
      if (!full.contains(ptr))
        throw Error(ErrorKind::Internal, "spec reference: no default for " + k.path);
      k.default_text = inline_json(k.default_value);
    }
  }
  return keys;
}

std::string number_text(double v) {
  if (v == static_cast<double>(static_cast<long long>(v))) return std::to_string(static_cast<long long>(v));
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string escape_cell(std::string_view text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

// JSON defaults as code; a summary in words, and "required", as text.
std::string default_cell(const SpecKey& k) {
  if (k.required) return "*required*";
  if (k.default_text == inline_json(k.default_value)) return "`" + escape_cell(k.default_text) + "`";
  return escape_cell(k.default_text);
}

}  // namespace

Json::json_pointer spec_key_pointer(const std::string& path) {
  std::string p = "/";
  for (char ch : path) {
    if (ch == '.') p += '/';
    else if (ch == '[') p += "/0";
    else if (ch != ']') p += ch;
  }
  return Json::json_pointer(p);
}

const std::vector<SpecKey>& spec_keys() {
  static const std::vector<SpecKey> keys = build_keys();
  return keys;
}

std::string spec_key_values(const SpecKey& k) {
  if (!k.values.empty()) {
    std::string out;
    for (const auto& v : k.values) out += (out.empty() ? "`" : " | `") + v.name + "`";
    if (k.type != "enum") out = k.type + ": " + out;
    return out;
  }
  std::string out = k.type;
  if (k.min && k.max)
    out += std::string(" in ") + (k.min->open ? "(" : "[") + number_text(k.min->value) + ", " +
           number_text(k.max->value) + (k.max->open ? ")" : "]");
  else if (k.min)
    out += std::string(k.min->open ? " > " : " ≥ ") + number_text(k.min->value);
  else if (k.max)
    out += std::string(k.max->open ? " < " : " ≤ ") + number_text(k.max->value);
  if (!k.range.empty()) out += ", " + k.range;
  return out;
}

std::string spec_reference_markdown() {
  std::string out =
      "# Spec reference\n\n"
      "Every key a spec may hold, with its values, default and meaning. This file is "
      "generated\nby `dvrdiff spec reference` from the enum tables and the defaults the spec "
      "parser uses;\ndo not edit it: regenerate it with\n\n"
      "    build/cli/dvrdiff spec reference > docs/spec-reference.md\n\n"
      "[spec.md](spec.md) explains how specs are layered (default, preset, file, `--set`), "
      "how\nerrors are reported and which items may not be combined. Lengths are in voxel "
      "units\n(multiples of the smallest grid spacing) unless a key says otherwise. A key "
      "with a\n*when* applies only in that variant of its object: with another variant it is "
      "an\nunknown key. Enum values are matched exactly, then case-insensitively; the "
      "aliases\nlisted are accepted too.\n";
  const std::vector<SpecKey>& keys = spec_keys();
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin;
    while (end < keys.size() && keys[end].group == keys[begin].group) ++end;
    out += "\n## " + keys[begin].group + "\n\n| key | when | values | default | meaning |\n"
           "|---|---|---|---|---|\n";
    for (std::size_t i = begin; i < end; ++i) {
      const SpecKey& k = keys[i];
      out += "| `" + k.path + "` | " + escape_cell(k.when) + " | " +
             escape_cell(spec_key_values(k)) + " | " +
             default_cell(k) +
             " | " + escape_cell(k.meaning) + " |\n";
    }
    bool heading = false;
    for (std::size_t i = begin; i < end; ++i) {
      const SpecKey& k = keys[i];
      if (k.values.empty()) continue;
      if (!heading) out += "\nValues:\n";
      heading = true;
      out += "\n`" + k.path + "`" + (k.when.empty() ? "" : " (" + k.when + ")") + "\n\n";
      for (const auto& v : k.values)
        out += "- `" + v.name + "`" + (v.alias.empty() ? "" : " (also `" + v.alias + "`)") +
               ": " + v.description + "\n";
    }
    begin = end;
  }
  return out;
}

Json spec_reference_json() {
  Json out = Json::array();
  auto bound = [](const std::optional<SpecBound>& b) {
    return b ? Json{{"value", b->value}, {"open", b->open}} : Json(nullptr);
  };
  for (const SpecKey& k : spec_keys()) {
    Json values = Json::array();
    for (const auto& v : k.values)
      values.push_back({{"name", v.name}, {"alias", v.alias}, {"description", v.description}});
    out.push_back({{"path", k.path},
                   {"type", k.type},
                   {"when", k.when},
                   {"values", values},
                   {"allowed", spec_key_values(k)},
                   {"min", bound(k.min)},
                   {"max", bound(k.max)},
                   {"required", k.required},
                   {"default", k.default_value},
                   {"default_text", k.default_text},
                   {"meaning", k.meaning}});
  }
  return out;
}

}  // namespace dvrdiff
