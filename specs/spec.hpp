// The Spec: every rendering parameter of the paper's Table 1 and every algorithm
// specification item of its Table 2, grouped as the paper groups them (Kim, Wittenbrink &
// Pang, "Extended specifications and test data sets for data level comparisons of direct
// volume rendering algorithms"). A Spec fully describes one rendering; a preset is a Spec.
// The names, aliases and descriptions of every enum live in the tables below.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "base/enum_table.hpp"
#include "specs/volume_spec.hpp"

namespace dvrdiff {

// A point, vector or RGB colour (colours linear, each channel in [0, 1] unless stated).
using Vec3 = std::array<double, 3>;

// ---- Table 1: rendering parameters ------------------------------------------------------

// A directional light of Phong shading (scene.lights[]).
struct Light {
  // World direction toward the light, non-zero (normalised when used); empty = headlight,
  // along the viewing direction ("view" in a spec).
  std::optional<Vec3> direction;
  Vec3 color{1, 1, 1};  // colour and intensity, each channel >= 0 (may exceed 1)
  friend bool operator==(const Light&, const Light&) = default;
};

// Table 1, scene: the volume, the background and the lights.
struct SceneSpec {
  VolumeSpec volume;
  Vec3 background{0, 0, 0};            // colour behind the volume, each channel in [0, 1]
  std::vector<Light> lights{Light{}};  // one white headlight by default; may be empty
  friend bool operator==(const SceneSpec&, const SceneSpec&) = default;
};

// Table 1, view: the camera model.
enum class Projection { Parallel, Perspective };
inline constexpr EnumEntry<Projection> kProjections[] = {
    {Projection::Parallel, "parallel", "orthographic: parallel rays, one per pixel centre",
     "orthographic"},
    {Projection::Perspective, "perspective", "pinhole camera at the eye"},
};

// Units of the view's points and lengths.
enum class ViewUnits { Bbox, World };
inline constexpr EnumEntry<ViewUnits> kViewUnits[] = {
    {ViewUnits::Bbox, "bbox",
     "relative to the grid's bounding box: world = centre + (p - 0.5) * longest edge"},
    {ViewUnits::World, "world", "world coordinates of the grid"},
};

// Table 1, view. The default looks at the front face (z = max) of the grid along -z, with x
// to the right and y up.
struct ViewSpec {
  Projection projection = Projection::Parallel;
  ViewUnits units = ViewUnits::Bbox;  // units of eye, look_at and parallel_extent
  Vec3 eye{0.5, 0.5, 2.5};            // eye position (parallel: only its direction matters)
  Vec3 look_at{0.5, 0.5, 0.5};        // the point imaged at the image centre; != eye
  Vec3 up{0, 1, 0};                   // up in the image; not parallel to look_at - eye
  double parallel_extent = 1.0;  // parallel: height of the view window (in `units`), > 0
  double fov = 30.0;             // perspective: vertical field of view, degrees, in (0, 180)
  friend bool operator==(const ViewSpec&, const ViewSpec&) = default;
};

// Table 1: what a ray accumulates (Max 1995).
enum class OpticalModel { EmissionAbsorption, Emission, Absorption, Mip };
inline constexpr EnumEntry<OpticalModel> kOpticalModels[] = {
    {OpticalModel::EmissionAbsorption, "emission_absorption",
     "Max's absorption plus emission (the usual over compositing)"},
    {OpticalModel::Emission, "emission", "emission only: colours add, nothing occludes"},
    {OpticalModel::Absorption, "absorption", "absorption only: the background is attenuated"},
    {OpticalModel::Mip, "mip", "maximum intensity projection", "MIP"},
};

// Table 1, image.
struct ImageSpec {
  int width = 256;        // pixels, [1, 16384]
  int height = 256;       // pixels, [1, 16384]
  int supersampling = 1;  // N x N rays per pixel on a fixed regular pattern, N in [1, 16]
  friend bool operator==(const ImageSpec&, const ImageSpec&) = default;
};

// ---- Table 2: algorithm specifications -----------------------------------------------------

// Table 2, reconstruction: the paper's data models.
enum class DataLocation { Cell, Voxel };
inline constexpr EnumEntry<DataLocation> kDataLocations[] = {
    {DataLocation::Cell, "CELL", "cell model: 8 samples blend inside each cell"},
    {DataLocation::Voxel, "VOXEL", "voxel model: material centred on each sample"},
};

// A reconstruction filter. The named ones are members of Moller et al.'s family, written
// as Teem's tmf:D,C,A (D = n approximating or 0 interpolating, C continuity, A EF order).
enum class FilterKind { Nearest, Trilinear, CatmullRom, BSpline, Tmf };
inline constexpr EnumEntry<FilterKind> kFilterKinds[] = {
    {FilterKind::Nearest, "nearest", "nearest sample (box)"},
    {FilterKind::Trilinear, "trilinear", "tent, C0, 2EF (tmf:0,0,2)", "TL"},
    {FilterKind::CatmullRom, "catmull-rom", "Catmull-Rom cubic, C1, 3EF (tmf:0,1,3)"},
    {FilterKind::BSpline, "bspline", "uniform cubic B-spline, C2, 2EF (tmf:n,2,2)", "cubic"},
    {FilterKind::Tmf, "tmf", "Moller filter by continuity and EF order"},
};

// reconstruction.interpolation: the filter that reconstructs the data between samples.
struct FilterSpec {
  FilterKind kind = FilterKind::Trilinear;
  // Tmf only: C^continuity (-1 = discontinuous, up to 3), EF order 1..4, whether the filter
  // interpolates (D = 0) or approximates (D = n), and Teem's free parameter a.
  int continuity = 0;          // [-1, 3]
  int ef = 2;                  // [1, 4]
  bool interpolating = true;
  double parameter = 0.0;      // any finite number
  friend bool operator==(const FilterSpec&, const FilterSpec&) = default;
};

// Table 2: where a ray samples the volume.
enum class SamplingPattern { Regular, CellFace, VolumeSlicing, None };
inline constexpr EnumEntry<SamplingPattern> kSamplingPatterns[] = {
    {SamplingPattern::Regular, "REG", "regular sampling at a fixed step along each ray", "R"},
    {SamplingPattern::CellFace, "CF", "a sample at every cell-face crossing (3D DDA)"},
    {SamplingPattern::VolumeSlicing, "VS", "samples on parallel slices of equal spacing"},
    {SamplingPattern::None, "NONE", "no sampling pattern (object-order engines)"},
};

// REG: where the first sample of a ray sits.
enum class RegularOrigin { Entry, Global };
inline constexpr EnumEntry<RegularOrigin> kRegularOrigins[] = {
    {RegularOrigin::Entry, "entry", "first sample at each ray's volume entry"},
    {RegularOrigin::Global, "global",
     "samples on planes at fixed global depths, shared by neighbouring rays"},
};

// CF: which cell-face crossings are samples.
enum class CellFaces { All, Principal };
inline constexpr EnumEntry<CellFaces> kCellFaces[] = {
    {CellFaces::All, "all", "crossings of every cell face"},
    {CellFaces::Principal, "principal",
     "only crossings of faces perpendicular to the principal view axis (shear-warp)"},
};

// VS: how the slices are oriented.
enum class SliceOrientation { Object, View };
inline constexpr EnumEntry<SliceOrientation> kSliceOrientations[] = {
    {SliceOrientation::Object, "object",
     "slices perpendicular to the principal axis (shear-warp, 2D textures)"},
    {SliceOrientation::View, "view", "slices parallel to the image plane (3D textures)"},
};

// VS, view-aligned: where the stack of slices starts.
enum class FirstSlice { NearestCorner, Lattice };
inline constexpr EnumEntry<FirstSlice> kFirstSlices[] = {
    {FirstSlice::NearestCorner, "nearest_corner",
     "the first slice touches the bounding-box corner nearest the viewer"},
    {FirstSlice::Lattice, "lattice", "slices at integer multiples of the spacing in eye depth"},
};

// reconstruction.sampling: only the chosen pattern's fields are read.
struct SamplingSpec {
  SamplingPattern pattern = SamplingPattern::Regular;
  double step = 1.0;  // REG: voxel units (multiples of the smallest spacing), > 0
  RegularOrigin origin = RegularOrigin::Entry;
  // REG: a deterministic per-ray offset of the lattice, jitter * u * step with u in [0, 1)
  // a hash of (jitter_seed, pixel, subpixel): against wood-grain artefacts. 0 = off.
  double jitter = 0.0;                                     // in [0, 1]
  int jitter_seed = 0;                                     // >= 0
  CellFaces faces = CellFaces::All;                        // CF
  double spacing = 1.0;                                    // VS: voxel units, > 0
  SliceOrientation orientation = SliceOrientation::View;   // VS
  FirstSlice first_slice = FirstSlice::NearestCorner;      // VS view-aligned
  friend bool operator==(const SamplingSpec&, const SamplingSpec&) = default;
};

// Table 2: the footprint of the object-order engine.
enum class FootprintProfile { None, Gaussian, CellProjection };
inline constexpr EnumEntry<FootprintProfile> kFootprintProfiles[] = {
    {FootprintProfile::None, "NONE", "no footprint (image-order engine)"},
    {FootprintProfile::Gaussian, "GAUSSIAN", "Gaussian voxel footprints (splatting)"},
    {FootprintProfile::CellProjection, "CELL_PROJECTION",
     "projected-cell polygons (coherent projection)", "CELL"},
};

// reconstruction.footprint: only the chosen profile's fields are read.
struct FootprintSpec {
  FootprintProfile profile = FootprintProfile::None;
  double radius = 2.0;    // GAUSSIAN: kernel radius, voxel units, > 0
  double sigma = 0.7;     // GAUSSIAN: standard deviation, voxel units, > 0
  int table_size = 256;   // GAUSSIAN: footprint table entries (radial, indexed by r^2), [2, 2^20]
  bool sheet_buffer = false;  // GAUSSIAN: axis-aligned sheet buffers instead of every splat
  bool low_pass = true;       // GAUSSIAN: EWA screen-space low-pass filter
  friend bool operator==(const FootprintSpec&, const FootprintSpec&) = default;
};

// reconstruction.geometry: the grid the spec asks of its volume (the paper's "grid
// geometry", Table 2). A regular grid is a rectilinear one whose coordinates are evenly
// spaced, so RL takes either; R refuses a volume with uneven spacing.
enum class GeometryRule { Auto, Regular, Rectilinear };
inline constexpr EnumEntry<GeometryRule> kGeometryRules[] = {
    {GeometryRule::Auto, "auto", "the volume's own grid, regular or rectilinear"},
    {GeometryRule::Regular, "R", "regular grid (origin and one spacing per axis); a rectilinear volume is refused",
     "REGULAR"},
    {GeometryRule::Rectilinear, "RL", "rectilinear grid (one coordinate array per axis); takes a regular one too",
     "RECTILINEAR"},
};

// Table 2, reconstruction.
struct ReconstructionSpec {
  GeometryRule geometry = GeometryRule::Auto;  // checked against the volume (check_volume_rules)
  DataLocation data_location = DataLocation::Cell;
  Boundary boundary = Boundary::Clamp;  // reads outside the grid
  FilterSpec interpolation;
  SamplingSpec sampling;
  double termination = 1.0;  // accumulated-opacity threshold in (0, 1]; 1 = none
  FootprintSpec footprint;
  int macrocell_size = 8;  // empty-space bounds: macrocell edge, in cells, [1, 256]
  friend bool operator==(const ReconstructionSpec&, const ReconstructionSpec&) = default;
};

// AS: colour intensities depend on opacity (colour and opacity share one scalar domain);
// NAS: colour is a material property independent of opacity.
enum class ColorDomain { Associative, NonAssociative };
inline constexpr EnumEntry<ColorDomain> kColorDomains[] = {
    {ColorDomain::Associative, "AS", "associative transfer function"},
    {ColorDomain::NonAssociative, "NAS", "non-associative transfer function"},
};

// Table 2, classification: Levoy's surface classifications.
enum class SurfaceType { None, Binary, IsoValue, RegionBoundary };
inline constexpr EnumEntry<SurfaceType> kSurfaceTypes[] = {
    {SurfaceType::None, "none", "transfer function only"},
    {SurfaceType::Binary, "BIN", "binary: a material where the value lies in a range"},
    {SurfaceType::IsoValue, "ISO", "Levoy's iso-value contour surface"},
    {SurfaceType::RegionBoundary, "RB", "Levoy's region boundary surface"},
};

// One iso-value contour (Levoy 1988, Eq. 3).
struct IsoContour {
  double value = 127.5;     // f_v, a data value
  double thickness = 1.0;   // r, in the gradient's length unit (gradient.units), > 0
  double opacity = 1.0;     // alpha_v, in [0, 1]
  friend bool operator==(const IsoContour&, const IsoContour&) = default;
};

// One material of a region-boundary classification (Levoy 1988, Eq. 4).
struct RegionBoundary {
  double value = 0;      // f_vn, a data value (strictly increasing along the list)
  double opacity = 0;    // alpha_vn, in [0, 1]
  Vec3 color{0, 0, 0};   // colour intensity of the region, each channel in [0, 1]
  friend bool operator==(const RegionBoundary&, const RegionBoundary&) = default;
};

// How a surface classification relates to the transfer function.
enum class SurfaceCombine { Replace, Multiply };
inline constexpr EnumEntry<SurfaceCombine> kSurfaceCombines[] = {
    {SurfaceCombine::Replace, "replace", "the surface classification alone gives colour and opacity"},
    {SurfaceCombine::Multiply, "multiply",
     "colour and opacity are the transfer function's times the surface's"},
};

// What Levoy's gradient-magnitude table G scales.
enum class ScalingTarget { Opacity, OpacityAndColor };
inline constexpr EnumEntry<ScalingTarget> kScalingTargets[] = {
    {ScalingTarget::Opacity, "opacity", "the gradient-magnitude table scales opacity"},
    {ScalingTarget::OpacityAndColor, "opacity_and_color", "it scales opacity and colour"},
};

// classification.surface: only the chosen type's fields are read.
struct SurfaceSpec {
  SurfaceType type = SurfaceType::None;
  std::array<double, 2> range{127, 255};  // BIN: closed data range [low, high], low <= high
  Vec3 color{1, 1, 1};                    // BIN and ISO: material colour, in [0, 1]
  double opacity = 0.45;                  // BIN: in [0, 1]
  std::vector<IsoContour> contours{IsoContour{}};  // ISO: at least one
  std::vector<RegionBoundary> boundaries;          // RB: at least two
  friend bool operator==(const SurfaceSpec&, const SurfaceSpec&) = default;
};

// Table 2, classification: the transfer function and the surface classification.
struct ClassificationSpec {
  ColorDomain color_domain = ColorDomain::NonAssociative;
  // Piecewise-linear in the data value, constant beyond the end points; at least one
  // point each, values nondecreasing, alpha and r, g, b in [0, 1]. default_spec() fills them.
  std::vector<std::array<double, 2>> opacity;  // [value, alpha]
  std::vector<std::array<double, 4>> color;    // [value, r, g, b]
  SurfaceSpec surface;
  SurfaceCombine combine = SurfaceCombine::Replace;
  // Levoy's gradient-magnitude multiplier G(|grad f|) as piecewise-linear [m, scale]
  // points (m nondecreasing, both >= 0, m in the gradient's units); empty = no scaling
  // (G = 1) for ISO and BIN, raw |grad f| for RB.
  std::vector<std::array<double, 2>> gradient_scaling;
  ScalingTarget gradient_scaling_target = ScalingTarget::Opacity;
  friend bool operator==(const ClassificationSpec&, const ClassificationSpec&) = default;
};

// Table 2, gradient: how the gradient is estimated.
enum class GradientMethod { CentralDifference, IntermediateDifference, Filter };
inline constexpr EnumEntry<GradientMethod> kGradientMethods[] = {
    {GradientMethod::CentralDifference, "CENTDIFF",
     "central differences at grid points, interpolated to the sample"},
    {GradientMethod::IntermediateDifference, "INTERDIFF",
     "differences between neighbours, placed half-way between them"},
    {GradientMethod::Filter, "FILTER", "Moller first-derivative filter by continuity and EF"},
};

// The length unit of gradients (and so of gradient magnitudes and ISO thicknesses).
enum class GradientUnits { Index, World };
inline constexpr EnumEntry<GradientUnits> kGradientUnits[] = {
    {GradientUnits::Index, "index", "per sample spacing"},
    {GradientUnits::World, "world", "per world unit (divided by the spacing)"},
};

// Table 2, gradient: only the chosen method's fields are read.
struct GradientSpec {
  GradientMethod method = GradientMethod::CentralDifference;
  double centdiff_scale = 0.5;  // CENTDIFF: (f[i+1] - f[i-1]) * scale, > 0; Eq. 1 literally is 1
  int continuity = 1;           // FILTER: C of tmf:1,C,A, [-1, 3]
  int ef = 4;                   // FILTER: A of tmf:1,C,A, [1, 4]
  double parameter = 0.0;       // FILTER: Teem's free parameter a
  Boundary boundary = Boundary::Clamp;  // stencil reads outside the grid
  GradientUnits units = GradientUnits::Index;
  friend bool operator==(const GradientSpec&, const GradientSpec&) = default;
};

// Table 2: whether data or classified colours are interpolated.
enum class PipelineOrder { Data, Color, ColorOpacityWeighted };
inline constexpr EnumEntry<PipelineOrder> kPipelineOrders[] = {
    {PipelineOrder::Data, "DATA", "interpolate data, then classify"},
    {PipelineOrder::Color, "COLOR", "classify at grid points, interpolate colours"},
    {PipelineOrder::ColorOpacityWeighted, "COLOR_OW", "opacity-weighted colour interpolation",
     "COLOR-OW"},
};

// Table 2, colour and lighting: how a sample's colour becomes an interval's contribution.
enum class ColorIntegration { Discrete, Integrated, Constant, PreIntegrated };
inline constexpr EnumEntry<ColorIntegration> kColorIntegrations[] = {
    {ColorIntegration::Discrete, "DISC", "sample colour used as is, no interval length",
     "DISCRETE"},
    {ColorIntegration::Integrated, "INTEG", "colour integrated over the interval length"},
    {ColorIntegration::Constant, "CONST", "colour multiplied by a constant"},
    {ColorIntegration::PreIntegrated, "PREINT",
     "transfer function integrated exactly along a linear segment (Engel et al. 2001)",
     "PREINTEGRATED"},
};

// Table 2: the compositing order along a ray.
enum class CompositingDirection { FrontToBack, BackToFront };
inline constexpr EnumEntry<CompositingDirection> kCompositingDirections[] = {
    {CompositingDirection::FrontToBack, "FB", "front to back"},
    {CompositingDirection::BackToFront, "BF", "back to front"},
};

// Table 2: which colour represents an interval.
enum class CompositeColor { Single, Averaging };
inline constexpr EnumEntry<CompositeColor> kCompositeColors[] = {
    {CompositeColor::Single, "SINGLE", "the colour of one sample represents the interval"},
    {CompositeColor::Averaging, "AVERAGING", "the average of the interval's two end colours"},
};

// Table 2: the compositing equation (C~ are associated colours, a opacities).
enum class CompositingEquation { Associated, NonAssociated };
inline constexpr EnumEntry<CompositingEquation> kCompositingEquations[] = {
    {CompositingEquation::Associated, "AS", "Eq. 3: C~new = (1 - a_front) C~back + C~front"},
    {CompositingEquation::NonAssociated, "NAS",
     "Eq. 4: C~new = (1 - a_front) C_back a_back + C~front"},
};

// Table 2: the lighting model.
enum class LightingModel { None, Phong };
inline constexpr EnumEntry<LightingModel> kLightingModels[] = {
    {LightingModel::None, "none", "no lighting: classified colour as is"},
    {LightingModel::Phong, "phong", "Phong with optional depth cueing (Levoy 1988)"},
};

// color_lighting.lighting: Phong's coefficients (read only when model is Phong). See
// pipeline/shading.hpp for the formula.
struct LightingSpec {
  LightingModel model = LightingModel::None;
  double ambient = 0.3;     // k_a, >= 0
  double diffuse = 0.6;     // k_d, >= 0
  double specular = 0.3;    // k_s, >= 0
  double shininess = 20.0;  // the specular exponent n, >= 0
  bool two_sided = false;          // |N.L| instead of max(0, N.L)
  // k1 > 0, k2 >= 0 of the depth cue 1/(k1 + k2 d), d the depth from the image plane in
  // world units; {1, 0} is no depth cueing.
  std::array<double, 2> depth_cue{1.0, 0.0};
  friend bool operator==(const LightingSpec&, const LightingSpec&) = default;
};

// Table 2: the precision the accumulated opacity is kept in.
enum class OpacityPrecision { Float32, Float64, Uint8 };
inline constexpr EnumEntry<OpacityPrecision> kOpacityPrecisions[] = {
    {OpacityPrecision::Float32, "float32", "accumulate opacity in single precision"},
    {OpacityPrecision::Float64, "float64", "accumulate opacity in double precision"},
    {OpacityPrecision::Uint8, "uint8", "quantize accumulated opacity to 8 bits"},
};

// Opacity correction for an interval of length delta against the unit distance u.
enum class OpacityCorrection { None, Power, Exponential };
inline constexpr EnumEntry<OpacityCorrection> kOpacityCorrections[] = {
    {OpacityCorrection::None, "none", "alpha as classified, whatever the interval length"},
    {OpacityCorrection::Power, "power", "1 - (1 - alpha)^(delta/u)"},
    {OpacityCorrection::Exponential, "exponential", "1 - exp(-alpha delta/u)"},
};

// Table 2, colour and lighting.
struct ColorLightingSpec {
  ColorIntegration integration = ColorIntegration::Integrated;
  double constant = 1.0;  // CONST: the factor colours are multiplied by, > 0
  CompositingDirection direction = CompositingDirection::FrontToBack;
  CompositeColor composite_color = CompositeColor::Single;
  CompositingEquation equation = CompositingEquation::Associated;
  LightingSpec lighting;
  OpacityPrecision opacity_precision = OpacityPrecision::Float32;
  OpacityCorrection opacity_correction = OpacityCorrection::Power;
  double correction_unit = 1.0;  // u, voxel units, > 0 (unless the correction is None)
  friend bool operator==(const ColorLightingSpec&, const ColorLightingSpec&) = default;
};

// Which engine renders a spec.
enum class Engine { Raycast, Splat, Volpack };
inline constexpr EnumEntry<Engine> kEngines[] = {
    {Engine::Raycast, "raycast", "image-order ray caster"},
    {Engine::Splat, "splat", "object-order splatting / cell projection"},
    {Engine::Volpack, "volpack",
     "VolPack's shear-warp (libvolpack1-dev), for comparison: parallel views, classification "
     "by value only"},
};

// algorithm.volpack_mode: which VolPack render call (engine volpack only).
enum class VolpackMode { Raw, Classified };
inline constexpr EnumEntry<VolpackMode> kVolpackModes[] = {
    {VolpackMode::Raw, "raw", "vpRenderRawVolume: classify while rendering, every frame"},
    {VolpackMode::Classified, "classified",
     "vpClassifyVolume once (setup), then vpRenderClassifiedVolume (run-length encoded)"},
};

// algorithm: the engine, and where the spec came from.
struct AlgorithmSpec {
  Engine engine = Engine::Raycast;
  std::string preset;  // the preset this spec started from (a preset_infos() name), or empty
  bool empty_space_bounds = true;  // skip empty macrocells (never changes the image)
  VolpackMode volpack_mode = VolpackMode::Raw;  // engine volpack only
  friend bool operator==(const AlgorithmSpec&, const AlgorithmSpec&) = default;
};

// A complete rendering description. Build one with default_spec(), preset_spec() or
// load_spec() (specs/presets.hpp) and check it with validate(); to_json()/spec_from_json()
// (specs/spec_json.hpp) write and read it. docs/spec-reference.md lists every item.
struct Spec {
  // Table 1
  SceneSpec scene;
  ViewSpec view;
  OpticalModel optical_model = OpticalModel::EmissionAbsorption;
  ImageSpec image;
  // Table 2
  ReconstructionSpec reconstruction;
  ClassificationSpec classification;
  GradientSpec gradient;
  PipelineOrder pipeline_order = PipelineOrder::Data;
  ColorLightingSpec color_lighting;
  // which engine renders it
  AlgorithmSpec algorithm;
  friend bool operator==(const Spec&, const Spec&) = default;
};

// The default spec: the paper's 3^3 3DCheckerBoard (0..255), 256x256, parallel view
// orthogonal to the front face, the red/white transfer function, trilinear ray casting.
Spec default_spec();

// Checks value ranges and combinations and returns normally when the spec is valid. Throws
// a Spec error naming the first bad key path, its value and what is allowed, e.g.
// "reconstruction.sampling.step: -1 (expected a finite number > 0)". Reads no samples: a
// file volume is checked for a path and, read as raw, for dims; its first bytes decide its
// format (resolve_volume_format), and a file no reader takes is an Input error saying what it
// looks like.
void validate(const Spec& spec);

// The rules an engine puts on the spec alone (validate() applies them; each engine applies
// them again at render time, for specs that did not pass through validate()): the splat
// engine composites (no MIP) at pixel centres (no supersampling), and its sheet buffers add
// optical depths (INTEG with an opacity correction); VolPack's shear-warp renders parallel
// views classified by value alone, unlit, with emission and absorption, and has no ray to
// jitter. What depends on the
// volume (a regular grid, VolPack's 8-bit values) is checked at render time only. Throws a
// Spec error naming the key. `engine`: the engine that is to render the spec (by default the
// one it names).
void check_engine_rules(const Spec& spec, Engine engine);
// The rules a spec sets its volume: reconstruction.geometry R refuses a rectilinear volume.
// Throws a Spec error naming the key and the volume's grid. Every engine applies it where it
// starts a frame, beside check_engine_rules.
void check_volume_rules(const Spec& spec, const Volume& volume);
inline void check_engine_rules(const Spec& spec) { check_engine_rules(spec, spec.algorithm.engine); }

}  // namespace dvrdiff
