// Skipping what adds nothing in the object-order engine (docs/splat.md): voxels and cells
// that are empty for the frame's classification, whole macrocells of them, and tiles whose
// pixels have all passed the termination threshold. Every rendering is compared with the
// same rendering without any skipping (detail::render_without_skipping): the same image and
// sample records bit for bit, and the counters show that the skipping ran.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "data/generators.hpp"
#include "splat/every_splat_lanes.hpp"
#include "splat/splat.hpp"

namespace dvrdiff::splat {
namespace {

bool same_bits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) == 0;
}

// Marschner-Lobb 33^3 (float) is transparent below 0.55, and the same field quantised to
// 0..255 (u8) below 140, with grid values exactly at the threshold (where interpolated
// values may round to just above it).
struct Data {
  std::string name;
  Volume volume;
  double threshold, top;
};

std::vector<Data> volumes() {
  std::vector<Data> out;
  out.push_back({"ml33", data::marschner_lobb(33), 0.55, 1.0});
  const Volume& f = out.back().volume;
  std::vector<float> values = f.float_values();
  for (float& v : values) v = float(std::round(double(v) * 255.0));
  out.push_back({"ml33-u8", Volume(f.dims(), std::move(values), f.spacing(), f.origin(), ScalarType::U8), 140, 255});
  return out;
}

// Opacity 0 up to the threshold; AS: colour 0 there too (colour counts without opacity),
// NAS: a colour everywhere (it does not under INTEG).
void transfer_function(Spec& s, const Data& d) {
  const double t = d.threshold, top = d.top;
  s.classification.opacity = {{0, 0}, {t, 0}, {top, 0.6}};
  if (s.classification.color_domain == ColorDomain::Associative)
    s.classification.color = {{0, 0, 0, 0}, {t, 0, 0, 0}, {t + 0.02 * top, 0.3, 0.2, 0}, {top, 0.6, 0.6, 0.6}};
  else
    s.classification.color = {{0, 1, 0.5, 0.2}, {top, 0.2, 0.6, 1}};
  if (s.classification.surface.type == SurfaceType::IsoValue)
    s.classification.surface.contours = {{t + 0.2 * (top - t), 1.0, 0.8}};
}

struct Variant {
  std::string name;
  Spec spec;
  bool skips = true;  // whether the sparse volumes must show skipped voxels or cells
};

Spec base(const std::string& preset) {
  Spec s = preset_spec(preset);
  s.image.width = s.image.height = 24;
  s.view.eye = {1.3, 0.9, 2.4};
  return s;
}

std::vector<Variant> variants(const std::string& preset) {
  const bool gaussian = preset == "splatting";
  std::vector<Variant> out;
  auto add = [&](const std::string& name, const Spec& s, bool skips = true) {
    validate(s);
    out.push_back({preset + " " + name, s, skips});
  };
  // The products of sheet buffers, colour domains, visibility order and termination, each
  // with one of the opacity precisions in turn (each composites in its own arithmetic, and
  // skipping must change no bit of any).
  const OpacityPrecision precisions[] = {OpacityPrecision::Float32, OpacityPrecision::Float64, OpacityPrecision::Uint8};
  int turn = 0;
  for (bool sheets : gaussian ? std::vector<bool>{false, true} : std::vector<bool>{false})
    for (ColorDomain domain : {ColorDomain::Associative, ColorDomain::NonAssociative})
      for (int order = 0; order < 3; ++order, ++turn) {
        const OpacityPrecision precision = precisions[(turn / 3 + turn) % 3];
        Spec s = base(preset);
        s.reconstruction.footprint.sheet_buffer = sheets;
        s.classification.color_domain = domain;
        s.color_lighting.direction = order == 2 ? CompositingDirection::BackToFront : CompositingDirection::FrontToBack;
        s.reconstruction.termination = order == 1 ? 0.6 : 1.0;
        s.color_lighting.opacity_precision = precision;
        add(std::string(sheets ? "sheets" : "every") + (domain == ColorDomain::Associative ? " AS" : " NAS") +
                (order == 0 ? " FB t=1" : order == 1 ? " FB t=0.6" : " BF") + " precision " +
                std::to_string(int(precision)),
            s);
      }
  for (ColorDomain domain : {ColorDomain::Associative, ColorDomain::NonAssociative}) {
    const std::string d = domain == ColorDomain::Associative ? " AS" : " NAS";
    for (PipelineOrder order : {PipelineOrder::Color, PipelineOrder::ColorOpacityWeighted}) {
      Spec s = base(preset);
      s.classification.color_domain = domain;
      s.pipeline_order = order;
      add(std::string(order == PipelineOrder::Color ? "COLOR" : "COLOR_OW") + d, s);
      s.color_lighting.lighting.model = LightingModel::Phong;
      add(std::string(order == PipelineOrder::Color ? "COLOR lit" : "COLOR_OW lit") + d, s);
    }
    Spec s = base(preset);
    s.classification.color_domain = domain;
    s.color_lighting.lighting.model = LightingModel::Phong;
    s.color_lighting.lighting.depth_cue = {1.0, 0.2};
    add("lit, depth cue" + d, s);
    s = base(preset);
    s.classification.color_domain = domain;
    s.view.projection = Projection::Perspective;
    s.view.eye = {1.6, 1.2, 2.9};
    add("perspective" + d, s);
    s = base(preset);
    s.classification.color_domain = domain;
    s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
    add("exponential" + d, s);
    for (OpticalModel model : {OpticalModel::Emission, OpticalModel::Absorption}) {
      s = base(preset);
      s.classification.color_domain = domain;
      s.optical_model = model;
      add(model == OpticalModel::Emission ? "emission" + d : "absorption" + d, s);
    }
    if (gaussian) {
      s = base(preset);
      s.classification.color_domain = domain;
      s.color_lighting.opacity_correction = OpacityCorrection::None;
      add("no correction" + d, s);
    }
    // DISC and CONST with either equation: Eq. 3 (AS) composites a zero-opacity colour.
    for (ColorIntegration integration : {ColorIntegration::Discrete, ColorIntegration::Constant})
      for (CompositingEquation equation : {CompositingEquation::Associated, CompositingEquation::NonAssociated}) {
        s = base(preset);
        s.classification.color_domain = domain;
        s.color_lighting.integration = integration;
        s.color_lighting.equation = equation;
        s.color_lighting.constant = 0.7;
        // NAS colours everywhere under Eq. 3: the air is coloured, nothing is empty.
        const bool coloured_air = domain == ColorDomain::NonAssociative && equation == CompositingEquation::Associated;
        add(std::string(integration == ColorIntegration::Discrete ? "DISC" : "CONST") +
                (equation == CompositingEquation::Associated ? " eq AS" : " eq NAS") + d,
            s, !coloured_air);
      }
  }
  // Phong with unassociated colours under DISC and Eq. 3: the specular term (the light's
  // colour) makes transparent, colourless points coloured, and that colour is composited
  // without opacity. Nothing transparent may be skipped before it is shaded.
  for (PipelineOrder order : {PipelineOrder::Data, PipelineOrder::Color}) {
    Spec s = base(preset);
    s.classification.color_domain = ColorDomain::NonAssociative;
    s.pipeline_order = order;
    s.color_lighting.lighting.model = LightingModel::Phong;
    s.color_lighting.integration = ColorIntegration::Discrete;
    s.color_lighting.equation = CompositingEquation::Associated;
    add(std::string("lit specular DISC eq AS NAS ") + (order == PipelineOrder::Data ? "DATA" : "COLOR"), s, false);
  }
  // Surfaces: the classification reads |grad f|; Catmull-Rom COLOR reads beyond the cell.
  {
    Spec s = base(preset);
    s.classification.color_domain = ColorDomain::NonAssociative;
    s.classification.surface.type = SurfaceType::IsoValue;
    s.classification.combine = SurfaceCombine::Multiply;
    add("ISO multiply", s);
    if (!gaussian) {
      s = base(preset);
      s.pipeline_order = PipelineOrder::Color;
      s.reconstruction.interpolation.kind = FilterKind::CatmullRom;
      add("COLOR catmull-rom", s, false);
    }
  }
  return out;
}

// The images and records of an object-order preset and its variants, with and without
// skipping, on the sparse volumes: bit-identical, the same contributions, and skipping seen.
// `typed` counts the renders that ran a typed per-pixel loop (FrameStats::kernel other than
// "general"); the references always run the general one.
int compare_with_and_without_skipping(const std::string& preset, int* typed = nullptr) {
  RenderOptions options;
  options.records = true;
  options.threads = 2;
  int rendered = 0;
  for (const Data& d : volumes())
    for (Variant& v : variants(preset)) {
      transfer_function(v.spec, d);
      const std::string what = d.name + " " + v.name + " " + dump_spec(v.spec);
      const Frame with = render(v.spec, d.volume, options);
      const Frame without = detail::render_without_skipping(v.spec, d.volume, options);
      EXPECT_TRUE(same_bits(with.image, without.image)) << what;
      EXPECT_TRUE(with.records && without.records && bitwise_equal(*with.records, *without.records)) << what;
      EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
      EXPECT_GT(with.stats.intervals_composited, 0u) << what;
      EXPECT_LE(with.stats.samples, without.stats.samples) << what;
      EXPECT_LE(with.stats.gradient_evaluations, without.stats.gradient_evaluations) << what;
      EXPECT_EQ(without.stats.items_skipped, 0u) << what;
      EXPECT_EQ(without.stats.macrocells, 0u) << what;
      EXPECT_EQ(without.stats.tiles_terminated, 0u) << what;
      if (typed) {
        EXPECT_EQ(without.stats.kernel, "general") << what;
        if (with.stats.kernel != "general") ++*typed;
      }
      if (v.skips) {
        EXPECT_GT(with.stats.items_skipped, 0u) << what;
        EXPECT_GT(with.stats.macrocells_empty, 0u) << what;
      } else {
        EXPECT_EQ(with.stats.macrocells_empty, 0u) << what;
      }
      ++rendered;
    }
  return rendered;
}

TEST(SplatSkipping, GaussianSplattingChangesNoPixelAndNoRecord) {
  // The renders with skipping also run the typed per-pixel loop where it applies (composite
  // every splat, INTEG, "over"): compared here with the general loop of the references.
  int typed = 0;
  EXPECT_EQ(compare_with_and_without_skipping("splatting", &typed), 2 * 43);  // volumes x variants
  EXPECT_EQ(typed, 2 * 19);  // the variants it applies to
}

// With records too, composite-every-splat runs in SIMD lanes, and the records are kept from
// what the lanes composited: 1 and 4 lanes give the general loop's image and records, bit
// for bit, with records cut at an opacity and windowed past it (records_until) as compare
// asks for them. (Complete records at the widest lanes: GaussianSplattingChangesNoPixelAndNoRecord.)
TEST(SplatSkipping, LaneKernelsWithRecordsKeepTheGeneralLoopsRecords) {
  const bool avx2 = lanes::avx2_available();
  int checked = 0;
  for (const Data& d : volumes())
    for (Variant& v : variants("splatting")) {
      transfer_function(v.spec, d);
      RenderOptions options;
      options.threads = 2;
      options.records = true;
      {
        options.records_alpha = 0.3;
        {
          const int w = v.spec.image.width, h = v.spec.image.height;
          options.records_until.assign(std::size_t(w) * std::size_t(h), -INFINITY);
          for (std::size_t p = 0; p < options.records_until.size(); p += 3) options.records_until[p] = 1e30f;
          for (std::size_t p = 1; p < options.records_until.size(); p += 3)
            options.records_until[p] = std::numeric_limits<float>::lowest();
        }
        options.simd_lanes = 0;
        const Frame without = detail::render_without_skipping(v.spec, d.volume, options);
        ASSERT_EQ(without.stats.kernel, "general");
        for (int count : {1, 4}) {
          options.simd_lanes = count;
          const Frame with = render(v.spec, d.volume, options);
          const std::string what = d.name + " " + v.name + " lanes " + std::to_string(count) + " " + with.stats.kernel;
          if (with.stats.kernel.find("/lanes") == std::string::npos) break;  // not a lane variant
          const std::string isa = count == 4 && avx2 ? "avx2" : "baseline";
          EXPECT_NE(with.stats.kernel.find("/records/lanes" + std::to_string(count) + "_" + isa), std::string::npos)
              << what;
          EXPECT_TRUE(same_bits(with.image, without.image)) << what;
          ASSERT_TRUE(with.records && without.records);
          EXPECT_TRUE(bitwise_equal(*with.records, *without.records)) << what;
          EXPECT_EQ(with.records_complete_to.size(), without.records_complete_to.size());
          EXPECT_EQ(0, std::memcmp(with.records_complete_to.data(), without.records_complete_to.data(),
                                   with.records_complete_to.size() * sizeof(float))) << what;
          EXPECT_EQ(with.records_prefix, without.records_prefix) << what;
          EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
          if (count == 4) ++checked;
        }
      }
    }
  EXPECT_EQ(checked, 2 * 18);  // the variants the lanes apply to, on both volumes
}

// Without records, composite-every-splat runs its per-pixel loop in SIMD lanes, and the
// sheet-buffer variants a typed loop of their own.
// (splat/every_splat_lanes.hpp). Each lane count (1 and 2 for the x86-64 baseline, 4 with
// AVX2 where the CPU has it, else 4 of the baseline) gives the general loop's image, bit for
// bit, and its counters.
TEST(SplatSkipping, TypedLoopsWithoutRecordsGiveTheGeneralLoopsImage) {
  const bool avx2 = lanes::avx2_available();
  int checked = 0, sheets = 0, quantized = 0;
  for (const Data& d : volumes())
    for (Variant& v : variants("splatting")) {
      transfer_function(v.spec, d);
      RenderOptions options;
      options.threads = 2;
      const Frame without = detail::render_without_skipping(v.spec, d.volume, options);
      ASSERT_EQ(without.stats.kernel, "general");
      for (int count : {1, 2, 4}) {
        options.simd_lanes = count;
        const Frame with = render(v.spec, d.volume, options);
        const std::string what = d.name + " " + v.name + " lanes " + std::to_string(count) + " " + with.stats.kernel;
        if (with.stats.kernel.find("/lanes") == std::string::npos) {
          // Not a variant the lanes apply to: the general loop, or the typed sheet-buffer loop,
          // which must give the general loop's image too.
          if (v.spec.reconstruction.footprint.sheet_buffer) {
            const bool perspective = v.spec.view.projection == Projection::Perspective;
            EXPECT_EQ(with.stats.kernel, perspective ? "sheets/perspective" : "sheets/parallel") << what;
            EXPECT_TRUE(same_bits(with.image, without.image)) << what;
            EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
            ++sheets;
          } else if (v.spec.color_lighting.opacity_precision == OpacityPrecision::Uint8 &&
                     with.stats.kernel != "general") {
            // Quantized opacity has no lane kernel: the scalar typed loop runs.
            EXPECT_EQ(with.stats.kernel.rfind("every_splat/", 0), 0u) << what;
            EXPECT_NE(with.stats.kernel.find("/over_uint8"), std::string::npos) << what;
            EXPECT_TRUE(same_bits(with.image, without.image)) << what;
            EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
            ++quantized;
          } else {
            EXPECT_EQ(with.stats.kernel, "general") << what;
          }
          break;
        }
        const std::string isa = count == 4 && avx2 ? "avx2" : "baseline";
        EXPECT_NE(with.stats.kernel.find("/lanes" + std::to_string(count) + "_" + isa), std::string::npos) << what;
        EXPECT_TRUE(same_bits(with.image, without.image)) << what;
        EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
        if (count == 4) ++checked;
      }
    }
  EXPECT_EQ(checked, 2 * 18);  // the variants the lanes apply to, on both volumes
  EXPECT_EQ(quantized, 2);     // uint8 opacity: the scalar typed loop
  EXPECT_GT(sheets, 0);        // and the sheet-buffer variants
  // Any thread count, the same bits (the lanes and the sheet-buffer loop).
  for (bool sheet : {false, true}) {
    const Data d = volumes().front();
    Spec s = base("splatting");
    s.reconstruction.footprint.sheet_buffer = sheet;
    transfer_function(s, d);
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Frame a = render(s, d.volume, one), b = render(s, d.volume, two);
    EXPECT_EQ(a.stats.kernel, b.stats.kernel);
    EXPECT_NE(a.stats.kernel, "general");
    EXPECT_TRUE(same_bits(a.image, b.image)) << a.stats.kernel;
  }
  // The sheet-buffer loop under a perspective view.
  for (const Data& d : volumes()) {
    Spec s = base("splatting");
    s.reconstruction.footprint.sheet_buffer = true;
    s.classification.color_domain = ColorDomain::NonAssociative;
    s.view.projection = Projection::Perspective;
    s.view.eye = {1.6, 1.2, 2.9};
    transfer_function(s, d);
    const Frame without = detail::render_without_skipping(s, d.volume, {});
    const Frame with = render(s, d.volume, {});
    EXPECT_EQ(with.stats.kernel, "sheets/perspective") << d.name;
    EXPECT_TRUE(same_bits(with.image, without.image)) << d.name;
    EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << d.name;
  }
  // The default (0) is the widest: 4 AVX2 lanes where the CPU has them, else 2.
  const lanes::Choice widest = lanes::choose(0, false, true, true, false);
  EXPECT_EQ(widest.lanes, avx2 ? 4 : 2);
  EXPECT_EQ(widest.isa, avx2 ? "avx2" : "baseline");
}

TEST(SplatSkipping, CoherentProjectionChangesNoPixelAndNoRecord) {
  EXPECT_EQ(compare_with_and_without_skipping("coherent-projection"), 2 * 36);
}

// Why the specular case must not skip: without skipping, rays through nothing but
// transparent, colourless air pick up the shaded colour (alpha 0, colour > 0). The air is
// Marschner-Lobb below 0.9 (most of the volume, with non-zero gradients).
TEST(SplatSkipping, SpecularColourOfTransparentPointsIsKept) {
  const Volume v = data::marschner_lobb(33);
  for (const char* preset : {"splatting", "coherent-projection"}) {
    Spec s = base(preset);
    s.classification.color_domain = ColorDomain::NonAssociative;
    s.color_lighting.lighting.model = LightingModel::Phong;
    s.color_lighting.integration = ColorIntegration::Discrete;
    s.color_lighting.equation = CompositingEquation::Associated;
    s.classification.opacity = {{0, 0}, {0.9, 0}, {1, 0.6}};
    s.classification.color = {{0, 0, 0, 0}, {0.9, 0, 0, 0}, {1, 1, 1, 1}};  // colourless air
    const Data d{"ml33", v, 0.9, 1.0};
    const Frame without = detail::render_without_skipping(s, d.volume);
    const Frame with = render(s, d.volume);
    EXPECT_TRUE(same_bits(with.image, without.image)) << preset;
    int glowing = 0;
    for (const Rgba& p : without.image.pixels()) glowing += p.a == 0 && p.r > 0;
    EXPECT_GT(glowing, 0) << preset;
  }
}

// Coherent projection interpolates in double: a cell whose corners all sit at the last
// transparent value (40) gets values that round to just above it (one ulp, 7e-15: an
// opacity of 6e-18), so its corner range alone does not prove it empty. A constant 40 field, in three
// views, with and without perspective: nothing may be skipped by the range [40, 40].
TEST(SplatSkipping, InterpolationRoundingAboveTheCornerRangeIsKept) {
  const int n = 10;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 40.0f), {1, 1, 1}, {0, 0, 0}, ScalarType::U8);
  RenderOptions options;
  options.records = true;
  std::uint64_t tiny = 0;
  for (const Vec3& eye : {Vec3{0.5, 0.5, 2.5}, Vec3{1.3, 0.9, 2.4}, Vec3{-0.9, 2.0, 1.9}})
    for (Projection projection : {Projection::Parallel, Projection::Perspective}) {
      Spec s = base("coherent-projection");
      s.image.width = s.image.height = 48;
      s.view.eye = eye;
      s.view.projection = projection;
      s.classification.opacity = {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}};
      s.classification.color = {{0, 1, 1, 1}};
      const Frame with = render(s, v, options);
      const Frame without = detail::render_without_skipping(s, v, options);
      EXPECT_TRUE(same_bits(with.image, without.image));
      EXPECT_TRUE(bitwise_equal(*with.records, *without.records));
      EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited);
      tiny += without.stats.intervals_composited;
    }
  EXPECT_GT(tiny, 0u);  // the rounding happens
}

// COLOR pipelines: a point on a cell's face is mapped to world coordinates and back, which
// can land an ulp into the neighbouring cell and read the grid points beyond the face with
// a weight of about 1e-16. On an anisotropic grid with an offset origin (where that mapping
// is inexact), cells whose 8 corners are invisible next to visible planes: only cells with
// no visible grid point within one point of their corners are skipped.
TEST(SplatSkipping, ColorCellsReadingAcrossTheirFacesAreKept) {
  const int n = 10;
  std::vector<float> values(std::size_t(n) * n * n, 40.0f);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (i == 5 || j == 6 || k == 3) values[std::size_t(i + n * (j + n * k))] = 100.0f;
  const Volume v({n, n, n}, std::move(values), {0.7, 1.3, 0.1}, {0.1, -0.3, 0.25}, ScalarType::U8);
  RenderOptions options;
  options.records = true;
  for (const Vec3& eye : {Vec3{0.5, 0.5, 2.5}, Vec3{1.3, 0.9, 2.4}, Vec3{-0.9, 2.0, 1.9}, Vec3{0.3, 2.5, 0.7}})
    for (Projection projection : {Projection::Parallel, Projection::Perspective}) {
      Spec s = base("coherent-projection");
      s.image.width = s.image.height = 48;
      s.view.eye = eye;
      s.view.projection = projection;
      s.pipeline_order = PipelineOrder::Color;
      s.classification.opacity = {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}};
      s.classification.color = {{0, 1, 1, 1}};
      const Frame with = render(s, v, options);
      const Frame without = detail::render_without_skipping(s, v, options);
      EXPECT_TRUE(same_bits(with.image, without.image));
      EXPECT_TRUE(bitwise_equal(*with.records, *without.records));
      EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited);
      EXPECT_GT(with.stats.items_skipped, 0u);
    }
}

// Skipping is part of the deterministic work: any thread count gives the same bits and the
// same counters.
TEST(SplatSkipping, SkippingIsTheSameForAnyThreadCount) {
  const Data d = volumes().back();
  for (const char* preset : {"splatting", "coherent-projection"}) {
    Spec s = base(preset);
    s.color_lighting.direction = CompositingDirection::FrontToBack;
    s.reconstruction.termination = 0.6;
    transfer_function(s, d);
    RenderOptions options;
    options.records = true;
    options.threads = 1;
    const Frame one = render(s, d.volume, options);
    EXPECT_GT(one.stats.items_skipped, 0u);
    for (int threads : {2, 3, 8}) {
      options.threads = threads;
      const Frame many = render(s, d.volume, options);
      EXPECT_TRUE(same_bits(one.image, many.image)) << preset << threads;
      EXPECT_TRUE(bitwise_equal(*one.records, *many.records)) << preset << threads;
      EXPECT_EQ(one.stats.items_skipped, many.stats.items_skipped) << preset << threads;
      EXPECT_EQ(one.stats.macrocells_empty, many.stats.macrocells_empty) << preset << threads;
      EXPECT_EQ(one.stats.tiles_terminated, many.stats.tiles_terminated) << preset << threads;
      EXPECT_EQ(one.stats.samples, many.stats.samples) << preset << threads;
      EXPECT_EQ(one.stats.intervals_composited, many.stats.intervals_composited) << preset << threads;
    }
  }
}

// Front to back with termination < 1 on a dense, nearly opaque field: tiles whose pixels
// have all passed the threshold take no more splats or cells, with the same output bits.
// Lit coherent projection computes gradients per cell and tile: fewer of them show it.
TEST(SplatSkipping, FinishedTilesTakeNoMoreWork) {
  const int n = 12;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 100.0f));
  RenderOptions options;
  options.records = true;
  for (const char* preset : {"splatting", "coherent-projection"})
    for (bool sheets : {false, true}) {
      if (sheets && std::string(preset) != "splatting") continue;
      Spec s = base(preset);
      s.image.width = s.image.height = 48;
      s.view.eye = {0.5, 0.5, 2.5};
      s.view.parallel_extent = 0.6;  // the volume fills the image
      s.reconstruction.footprint.sheet_buffer = sheets;
      s.color_lighting.direction = CompositingDirection::FrontToBack;
      s.reconstruction.termination = 0.9;
      s.classification.opacity = {{0, 0.6}, {255, 0.6}};
      s.classification.color = {{0, 0.6, 0.3, 0.1}};
      const bool cells = std::string(preset) == "coherent-projection";
      if (cells) s.color_lighting.lighting.model = LightingModel::Phong;
      const Frame with = render(s, v, options);
      const Frame without = detail::render_without_skipping(s, v, options);
      const std::string what = std::string(preset) + (sheets ? " sheets" : "");
      EXPECT_TRUE(same_bits(with.image, without.image)) << what;
      EXPECT_TRUE(bitwise_equal(*with.records, *without.records)) << what;
      EXPECT_EQ(with.stats.intervals_composited, without.stats.intervals_composited) << what;
      EXPECT_EQ(with.stats.tiles_terminated, 9u) << what;  // all 3 x 3 tiles
      if (cells) {
        EXPECT_LT(with.stats.gradient_evaluations, without.stats.gradient_evaluations / 2) << what;
      }
      for (const Rgba& p : with.image.pixels()) EXPECT_GE(p.a, 0.9f) << what;
    }
}

}  // namespace
}  // namespace dvrdiff::splat
