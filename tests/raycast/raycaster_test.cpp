// The ray caster against analytic values (constant slab, linear ramp), geometric
// properties (CF segments along faces and through corners), and recorded properties
// (deterministic for any thread count, empty-space skipping changes nothing, the plan's
// counters).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "pipeline/camera.hpp"
#include "pipeline/composite.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "raycast/sampling.hpp"

namespace dvrdiff::raycast {
namespace {

Spec base_spec(int size = 8) {
  Spec s = default_spec();
  s.image.width = size;
  s.image.height = size;
  return s;
}

Volume constant_volume(int n, float value) {
  return Volume({n, n, n}, std::vector<float>(std::size_t(n) * n * n, value));
}

bool same_bits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) == 0;
}

// A slab of constant opacity alpha0 per unit length, chord L = 4: 1 - (1 - alpha0)^L.
TEST(RaycastStability, ConstantSlabMatchesTheExponentialLaw) {
  // The classification works in float: the slab's opacity is float(0.3).
  const double alpha0 = double(0.3f), length = 4.0;
  const double expected = 1.0 - std::pow(1.0 - alpha0, length);  // = 1 - exp(-kappa L)
  const Volume v = constant_volume(5, 100.0f);
  for (double step : {1e-4, 1e-3, 0.01, 0.3, 1.0, 2.0}) {
    for (OpacityPrecision precision : {OpacityPrecision::Float64, OpacityPrecision::Float32}) {
      Spec s = base_spec(4);
      s.classification.opacity = {{0, alpha0}, {255, alpha0}};
      s.classification.color = {{0, 1, 1, 1}};
      s.reconstruction.sampling.step = step;
      s.color_lighting.opacity_precision = precision;
      const Frame f = render(s, v);
      // float64 accumulation keeps the error at the float image's rounding (6e-8) for any
      // step; float32 adds one rounding per step, so its bound grows with 4 / step.
      const double bound = precision == OpacityPrecision::Float64 ? 1.2e-7 : 1.2e-7 * (4.0 / step + 1);
      for (const Rgba& p : f.image.pixels()) {
        EXPECT_NEAR(p.a, expected, bound * expected) << "step " << step;
        EXPECT_NEAR(p.r, expected, bound * expected + 1e-7) << "step " << step;
      }
    }
  }
  Spec cf = base_spec(4);
  cf.classification.opacity = {{0, alpha0}, {255, alpha0}};
  cf.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  cf.color_lighting.opacity_precision = OpacityPrecision::Float64;
  const Frame cf_frame = render(cf, v);
  for (const Rgba& p : cf_frame.image.pixels()) EXPECT_NEAR(p.a, expected, 1.2e-7 * expected);
}

// Extinction linear along the ray (a Ramp along z, opacity linear in the value, the
// exponential convention, AVERAGING): averaging is exact, 1 - exp(-L (k_front + k_back)/2).
TEST(RaycastStability, RampWithLinearExtinctionIsIntegratedExactly) {
  const Volume v = data::ramp(5, RampAxis::Z, 0, 255);
  const double k_per_value = 0.8 / 255.0;  // kappa(v) = 0.8 v / 255 per unit length
  const double expected = 1.0 - std::exp(-4.0 * (0.0 + 0.8) / 2.0);
  for (SamplingPattern pattern : {SamplingPattern::Regular, SamplingPattern::CellFace}) {
    for (double step : {0.05, 0.5, 1.0, 3.0}) {
      Spec s = base_spec(4);
      s.classification.opacity = {{0, 0}, {255, k_per_value * 255}};
      s.classification.color = {{0, 1, 1, 1}};
      s.reconstruction.sampling.pattern = pattern;
      s.reconstruction.sampling.step = step;
      s.color_lighting.composite_color = CompositeColor::Averaging;
      s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
      s.color_lighting.opacity_precision = OpacityPrecision::Float64;
      const Frame f = render(s, v);
      for (const Rgba& p : f.image.pixels()) EXPECT_NEAR(p.a, expected, 1e-6);
    }
  }
}

TEST(RaycastStability, OpacityCorrectionIsFiniteAndAccurate) {
  for (double alpha : {0.0, 1e-300, 1e-12, 1e-6, 0.3, 0.999999, 1.0 - 1e-15, 1.0})
    for (double ratio : {0.0, 1e-300, 1e-12, 1e-4, 0.5, 1.0, 7.0, 1e6}) {
      const double a = corrected_opacity(alpha, ratio, OpacityCorrection::Power);
      ASSERT_TRUE(std::isfinite(a));
      ASSERT_GE(a, 0.0);
      ASSERT_LE(a, 1.0);
      const long double exact =
          alpha >= 1.0 ? (ratio > 0 ? 1.0L : 0.0L)
                       : -std::expm1l(static_cast<long double>(ratio) *
                                      std::log1pl(-static_cast<long double>(alpha)));
      EXPECT_NEAR(a, double(exact), 4e-16 * double(exact) + 1e-300) << alpha << " " << ratio;
      const double phi = opacity_ratio(alpha, ratio, OpacityCorrection::Power);
      ASSERT_TRUE(std::isfinite(phi));
    }
  // The reference's check values.
  EXPECT_NEAR(corrected_opacity(0.5, 0.5, OpacityCorrection::Power), 0.292893, 1e-6);
  EXPECT_NEAR(corrected_opacity(0.45, 1.0 / std::cos(M_PI / 6), OpacityCorrection::Power), 0.498586, 1e-6);
  // 1 - (1 - a)^r = r a + r (1 - r) a^2 / 2 + ... = 5e-11 + 1.25e-21 (the reference's
  // printed 5.0000000000125e-11 drops a digit); the naive 1 - (1 - a)^r loses 7 digits here.
  EXPECT_NEAR(corrected_opacity(1e-10, 0.5, OpacityCorrection::Power), 5e-11 + 1.25e-21, 1e-26);
  // A million tiny samples against 1 - exp(-sum kappa).
  double t = 1.0;
  for (int i = 0; i < 1000000; ++i) t *= 1.0 - corrected_opacity(0.3, 1e-6, OpacityCorrection::Power);
  EXPECT_NEAR(1.0 - t, 1.0 - std::pow(0.7, 1.0), 1e-9);
}

// CF through grid corners and along cell faces: the segments cover the chord exactly once.
TEST(RaycastStability, CellFaceSegmentsAlongFacesAndThroughCorners) {
  const Volume v = constant_volume(5, 100.0f);
  Spec s = base_spec(1);
  s.classification.opacity = {{0, 0.2}, {255, 0.2}};
  s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  s.view.units = ViewUnits::World;
  s.view.eye = {10, 10, 10};
  s.view.look_at = {2, 2, 2};
  s.view.up = {0, 0, 1};
  RenderOptions options;
  options.records = true;
  const Frame diagonal = render(s, v, options);
  const auto recs = diagonal.records->pixel(0, 0);
  ASSERT_EQ(recs.size(), 4u);  // through the corners (4,4,4), (3,3,3), ..., (0,0,0)
  double total = 0;
  for (const SampleRecord& r : recs) {
    EXPECT_NEAR(r.t1 - r.t0, std::sqrt(3.0), 1e-5);
    total += r.t1 - r.t0;
  }
  EXPECT_NEAR(total, 4 * std::sqrt(3.0), 1e-5);

  // Rays lying in the planes x = 0..4 and y = 0..4 (pixel centres on grid lines).
  Spec faces = base_spec(5);
  faces.classification.opacity = {{0, 0.2}, {255, 0.2}};
  faces.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  faces.view.parallel_extent = 5.0 / 4.0;
  const Frame f = render(faces, v, options);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const auto px = f.records->pixel(x, y);
      ASSERT_EQ(px.size(), 4u) << x << "," << y;
      double sum = 0;
      for (const SampleRecord& r : px) {
        EXPECT_GT(r.t1 - r.t0, 0.99f);
        sum += r.t1 - r.t0;
      }
      EXPECT_NEAR(sum, 4.0, 1e-5);
    }
}

std::vector<Spec> variant_specs(int size) {
  std::vector<Spec> specs;
  for (const char* preset : {"levoy", "shear-warp", "voltx", "opacity-weighting"}) {
    Spec s = preset_spec(preset);
    s.image.width = s.image.height = size;
    specs.push_back(s);
  }
  Spec s = base_spec(size);
  specs.push_back(s);  // DATA, REG from entry
  s.reconstruction.sampling.step = 0.37;
  s.color_lighting.composite_color = CompositeColor::Averaging;
  specs.push_back(s);
  s.color_lighting.integration = ColorIntegration::Discrete;
  s.color_lighting.composite_color = CompositeColor::Single;
  s.reconstruction.sampling.step = 2.3;
  specs.push_back(s);
  s = base_spec(size);
  s.reconstruction.sampling.origin = RegularOrigin::Global;
  s.color_lighting.composite_color = CompositeColor::Averaging;
  specs.push_back(s);
  s.reconstruction.sampling = {};
  s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  specs.push_back(s);
  s.reconstruction.sampling.pattern = SamplingPattern::VolumeSlicing;
  s.reconstruction.sampling.orientation = SliceOrientation::Object;
  specs.push_back(s);
  s.reconstruction.sampling.orientation = SliceOrientation::View;
  s.pipeline_order = PipelineOrder::ColorOpacityWeighted;
  specs.push_back(s);
  s = base_spec(size);
  s.color_lighting.lighting.model = LightingModel::Phong;
  s.reconstruction.interpolation.kind = FilterKind::CatmullRom;
  s.view.projection = Projection::Perspective;
  specs.push_back(s);
  return specs;
}

// Marschner-Lobb with the low half of its range transparent: plenty of empty macrocells.
Volume sparse_volume() { return data::marschner_lobb(41); }
void sparse_transfer_function(Spec& s) {
  s.classification.opacity = {{0, 0}, {0.55, 0}, {1, 0.6}};
  s.classification.color = {{0, 0, 0, 0}, {0.55, 0, 0, 0}, {0.56, 1, 0.5, 0}, {1, 1, 1, 1}};
  if (s.classification.surface.type == SurfaceType::IsoValue) s.classification.surface.contours = {{0.7, 1.0, 0.8}};
  if (s.classification.surface.type == SurfaceType::Binary) s.classification.surface.range = {0.6, 1.0};
  if (s.classification.surface.type == SurfaceType::RegionBoundary)
    s.classification.surface.boundaries = {{0.55, 0, {1, 1, 1}}, {0.6, 0.5, {1, 1, 1}}, {1, 0.5, {1, 1, 1}}};
  s.classification.gradient_scaling.clear();
}

TEST(Raycast, EmptySpaceSkippingChangesNoPixelAndNoRecord) {
  const Volume v = sparse_volume();
  RenderOptions options;
  options.records = true;
  for (Spec s : variant_specs(48)) {
    sparse_transfer_function(s);
    s.reconstruction.macrocell_size = 4;
    s.algorithm.empty_space_bounds = true;
    const Frame on = render(s, v, options);
    s.algorithm.empty_space_bounds = false;
    const Frame off = render(s, v, options);
    const std::string name = s.algorithm.preset + " " + dump_spec(s).substr(0, 0);
    EXPECT_TRUE(same_bits(on.image, off.image)) << s.algorithm.preset;
    EXPECT_TRUE(bitwise_equal(*on.records, *off.records)) << s.algorithm.preset;
    EXPECT_GT(on.stats.samples_skipped, 0u) << s.algorithm.preset;
    EXPECT_EQ(off.stats.samples_skipped, 0u);
    EXPECT_LT(on.stats.samples, off.stats.samples);
  }
}

// The sparse volume quantised to integers of a 1-byte (scale 255) or 2-byte (scale 1000)
// type, so that COLOR pipelines classify through the value table (voxels_u8, voxels_u16);
// and the transfer function's abscissae scaled to match.
Volume quantised_volume(double scale, ScalarType type) {
  const Volume f = sparse_volume();
  std::vector<float> values = f.float_values();
  for (float& v : values) v = float(std::round(double(v) * scale));
  return Volume(f.dims(), std::move(values), f.spacing(), f.origin(), type);
}
void scale_transfer_function(Spec& s, double scale) {
  for (auto& p : s.classification.opacity) p[0] *= scale;
  for (auto& p : s.classification.color) p[0] *= scale;
  for (auto& c : s.classification.surface.contours) c.value *= scale;
  for (auto& r : s.classification.surface.range) r *= scale;
  for (auto& b : s.classification.surface.boundaries) b.value *= scale;
}

// Every typed loop (raycast/trace_stages_impl.hpp) against the general per-sample loop: the same
// pixels and records bit for bit and the same counters, for every ray-caster preset and
// the variants of variant_specs(), on float data (stored classified colours, or evaluate
// for DATA and non-trilinear filters) and on 1- and 2-byte integer data (the value-table
// sources), with and without empty-space bounds, for every opacity precision. The frame's
// stats name the loop that ran, so the test also proves that the typed loops ran: every
// front-to-back emission-absorption spec without pre-integration must take one, and the
// set of loops seen must cover each stage.
TEST(Raycast, TypedLoopsMatchTheGeneralLoop) {
  RenderOptions options;
  options.records = true;
  std::vector<Spec> specs = variant_specs(24);
  Spec s = specs.front();  // levoy: COLOR, DISC, SINGLE
  s.color_lighting.integration = ColorIntegration::Constant;
  s.color_lighting.constant = 0.7;
  specs.push_back(s);
  s.color_lighting.opacity_precision = OpacityPrecision::Uint8;
  specs.push_back(s);
  s.classification.surface.type = SurfaceType::None;  // no gradients: the value table
  specs.push_back(s);
  s.color_lighting.opacity_precision = OpacityPrecision::Float64;
  specs.push_back(s);
  s.reconstruction.interpolation = {};
  s.reconstruction.interpolation.kind = FilterKind::CatmullRom;
  s.reconstruction.termination = 0.6;
  specs.push_back(s);
  s.algorithm.empty_space_bounds = false;
  specs.push_back(s);
  s = specs.front();
  s.classification.surface.type = SurfaceType::None;
  s.reconstruction.termination = 0.3;  // rays stop inside the lattice walk's runs
  specs.push_back(s);
  s.algorithm.empty_space_bounds = false;
  specs.push_back(s);
  s = specs[3];  // opacity-weighting: COLOR_OW, AS
  s.color_lighting.opacity_precision = OpacityPrecision::Uint8;
  specs.push_back(s);
  s.color_lighting.composite_color = CompositeColor::Averaging;  // DISC AVERAGING
  specs.push_back(s);
  // Loops without a typed form yet: they must run the general loop.
  s = base_spec(24);
  s.color_lighting.direction = CompositingDirection::BackToFront;
  specs.push_back(s);
  s = base_spec(24);
  s.optical_model = OpticalModel::Mip;
  specs.push_back(s);
  s = base_spec(24);
  s.optical_model = OpticalModel::Emission;
  specs.push_back(s);
  s = base_spec(24);
  s.color_lighting.integration = ColorIntegration::PreIntegrated;
  specs.push_back(s);

  struct Data {
    Volume volume;
    double scale;
  };
  const Data volumes[] = {{sparse_volume(), 1.0},
                          {quantised_volume(255, ScalarType::U8), 255.0},
                          {quantised_volume(1000, ScalarType::U16), 1000.0}};
  std::vector<std::string> kernels;
  for (const Data& d : volumes)
    for (Spec spec : specs) {
      sparse_transfer_function(spec);
      scale_transfer_function(spec, d.scale);
      const Frame fast = render(spec, d.volume, options);
      const Frame general = detail::render_general_loop(spec, d.volume, options);
      const std::string what = fast.stats.kernel + " " + dump_spec(spec);
      EXPECT_TRUE(same_bits(fast.image, general.image)) << what;
      EXPECT_TRUE(bitwise_equal(*fast.records, *general.records)) << what;
      EXPECT_EQ(fast.stats.samples, general.stats.samples) << what;
      EXPECT_EQ(fast.stats.intervals_composited, general.stats.intervals_composited) << what;
      EXPECT_EQ(fast.stats.samples_skipped, general.stats.samples_skipped) << what;
      EXPECT_EQ(fast.stats.early_terminations, general.stats.early_terminations) << what;
      EXPECT_EQ(fast.stats.gradient_evaluations, general.stats.gradient_evaluations) << what;
      EXPECT_EQ(general.stats.kernel, "general");
      const bool typed = spec.optical_model == OpticalModel::EmissionAbsorption &&
                         spec.color_lighting.direction == CompositingDirection::FrontToBack &&
                         spec.color_lighting.integration != ColorIntegration::PreIntegrated;
      if (typed) {
        EXPECT_NE(fast.stats.kernel, "general") << what;
        kernels.push_back(fast.stats.kernel);
      } else {
        EXPECT_EQ(fast.stats.kernel, "general") << what;
      }
      double alpha = 0;
      for (const Rgba& p : fast.image.pixels()) alpha += p.a;
      EXPECT_GT(alpha, 0.0) << "the sparse volume is visible: " << what;
    }
  auto seen = [&](const std::string& part) {
    return std::any_of(kernels.begin(), kernels.end(),
                       [&](const std::string& k) { return k.find(part) != std::string::npos; });
  };
  for (const char* part :
       {"lattice/voxels_u8/point_nas/", "lattice/voxels_u16/", "lattice/voxels_rgba/", "lattice/evaluate/",
        "list/voxels_u8/", "list/voxels_rgba/", "list/evaluate/", "/point_as/", "/point_nas_const/",
        "/integ/", "/integ_avg/",
        "/disc_avg/", "/fb_float32", "/fb_float64", "/fb_uint8"})
    EXPECT_TRUE(seen(part)) << "no typed loop with " << part << " ran";
}

TEST(Raycast, BitIdenticalForAnyThreadCount) {
  const Volume v = sparse_volume();
  for (Spec s : variant_specs(40)) {
    sparse_transfer_function(s);
    RenderOptions options;
    options.records = true;
    options.threads = 1;
    const Frame one = render(s, v, options);
    for (int threads : {2, 8}) {
      options.threads = threads;
      const Frame many = render(s, v, options);
      EXPECT_TRUE(same_bits(one.image, many.image)) << s.algorithm.preset << " " << threads;
      EXPECT_TRUE(bitwise_equal(*one.records, *many.records));
    }
  }
}

TEST(Raycast, PlanComputesOnlyWhatTheSpecCallsFor) {
  const Volume v = sparse_volume();
  Spec s = base_spec(16);
  const Frame plain = render(s, v);
  EXPECT_EQ(plain.stats.gradient_evaluations, 0u);  // no lighting, no surface classification
  EXPECT_EQ(plain.stats.records, 0u);
  EXPECT_FALSE(plain.records);
  s.color_lighting.lighting.model = LightingModel::Phong;
  EXPECT_GT(render(s, v).stats.gradient_evaluations, 0u);
  s = base_spec(16);
  s.reconstruction.termination = 0.5;
  s.classification.opacity = {{0, 0.9}, {1, 0.9}};
  const Frame stopped = render(s, v);
  EXPECT_GT(stopped.stats.early_terminations, 0u);
  for (const Rgba& p : stopped.image.pixels()) EXPECT_GE(p.a, 0.5f);
}

TEST(Raycast, RecordsFlattenToTheImage) {
  const Volume v = sparse_volume();
  for (Spec s : variant_specs(24)) {
    if (s.optical_model != OpticalModel::EmissionAbsorption) continue;
    sparse_transfer_function(s);
    RenderOptions options;
    options.records = true;
    const Frame f = render(s, v, options);
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        double r = 0, a = 0;
        float last = -INFINITY;
        for (const SampleRecord& rec : f.records->pixel(x, y)) {
          EXPECT_GE(rec.t0, last);  // front to back
          EXPECT_LE(rec.t0, rec.t1);
          last = rec.t0;
          r += (1 - a) * rec.r;
          a += (1 - a) * rec.alpha;
          EXPECT_NEAR(rec.accumulated_alpha, a, 1e-5);
        }
        EXPECT_NEAR(f.image.at(x, y).r, r, 1e-5);
        EXPECT_NEAR(f.image.at(x, y).a, a, 1e-5);
      }
  }
}

TEST(Raycast, BackToFrontAgreesWithFrontToBack) {
  const Volume v = sparse_volume();
  for (OpticalModel model : {OpticalModel::EmissionAbsorption, OpticalModel::Emission, OpticalModel::Absorption}) {
    Spec s = base_spec(24);
    s.optical_model = model;
    sparse_transfer_function(s);
    const Frame fb = render(s, v);
    s.color_lighting.direction = CompositingDirection::BackToFront;
    const Frame bf = render(s, v);
    double brightest = 0;
    for (std::size_t i = 0; i < fb.image.pixels().size(); ++i) {
      EXPECT_NEAR(fb.image.pixels()[i].r, bf.image.pixels()[i].r, 1e-5) << int(model);
      EXPECT_NEAR(fb.image.pixels()[i].a, bf.image.pixels()[i].a, 1e-5) << int(model);
      brightest = std::max(brightest, double(fb.image.pixels()[i].r));
    }
    if (model != OpticalModel::Absorption) {
      EXPECT_GT(brightest, 0.01) << int(model);  // not vacuous
    }
  }
}

}  // namespace
}  // namespace dvrdiff::raycast

namespace dvrdiff::raycast {
namespace {

// A perspective eye at the centre of a constant slab sees only what is in front of it:
// each ray's chord is the distance to the exit, so alpha = 1 - (1 - alpha0)^distance.
TEST(RaycastStability, EyeInsideTheVolume) {
  const Volume v = constant_volume(9, 50.0f);  // domain [0, 8]^3, eye at (4, 4, 4)
  Spec s = base_spec(9);
  s.view.projection = Projection::Perspective;
  s.view.eye = {0.5, 0.5, 0.5};
  s.view.look_at = {0.5, 0.5, 0.0};
  s.view.fov = 60;
  s.classification.opacity = {{0, 0.2}, {255, 0.2}};
  s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  s.color_lighting.opacity_precision = OpacityPrecision::Float64;
  const Frame f = render(s, v);
  const Camera camera(s.view, grid_box(v), 9, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) {
      const dvrdiff::Ray r = camera.ray(x + 0.5, y + 0.5);
      double exit = INFINITY;  // distance from the eye to the box [0, 8]^3
      for (int a = 0; a < 3; ++a) {
        if (r.direction[a] > 0) exit = std::min(exit, (8.0 - r.origin[a]) / r.direction[a]);
        if (r.direction[a] < 0) exit = std::min(exit, (0.0 - r.origin[a]) / r.direction[a]);
      }
      const double expected = 1.0 - std::pow(1.0 - double(0.2f), exit);
      EXPECT_NEAR(f.image.at(x, y).a, expected, 2e-7) << x << "," << y;
    }
}

TEST(Raycast, RecordsStopAtTheRecordsAlpha) {
  const Volume v = constant_volume(9, 50.0f);
  Spec s = base_spec(4);
  s.classification.opacity = {{0, 0.3}, {255, 0.3}};
  RenderOptions options;
  options.records = true;
  const Frame all = render(s, v, options);
  options.records_alpha = 0.5;
  const Frame some = render(s, v, options);
  EXPECT_TRUE(same_bits(all.image, some.image));  // the image does not depend on it
  for (int p = 0; p < 16; ++p) {
    ASSERT_EQ(all.records->count(std::size_t(p)), 8u);  // 8 unit intervals
    const auto recs = some.records->pixel(std::size_t(p));
    // 0.3, 0.51: the record that reaches 0.5 is the last one kept.
    ASSERT_EQ(recs.size(), 2u);
    EXPECT_GE(recs.back().accumulated_alpha, 0.5f);
    EXPECT_LT(recs[0].accumulated_alpha, 0.5f);
  }
}

}  // namespace
}  // namespace dvrdiff::raycast

namespace dvrdiff::raycast {
namespace {

// REG's jitter (reconstruction.sampling.jitter): each ray's lattice moves by jitter * u *
// step, u = jitter_unit(seed, pixel, subpixel). Typed and general loops take the same
// positions (bit for bit, with and without empty-space bounds, point and interval rules,
// from the entry and on global planes), any thread count gives the same frame, and the
// records show the move ray by ray.
TEST(RaycastJitter, MovesEachRaysLatticeTheSameInEveryLoop) {
  RenderOptions options;
  options.records = true;
  std::vector<Spec> specs;
  for (Spec s : {variant_specs(20)[0], variant_specs(20)[4], variant_specs(20)[5]}) {  // levoy, INTEG, AVERAGING
    s.reconstruction.sampling.jitter = 1.0;
    s.reconstruction.sampling.jitter_seed = 7;
    specs.push_back(s);
    s.algorithm.empty_space_bounds = false;
    specs.push_back(s);
    s.reconstruction.sampling.origin = RegularOrigin::Global;
    specs.push_back(s);
  }
  const Volume v = sparse_volume();
  for (Spec spec : specs) {
    sparse_transfer_function(spec);
    const Frame fast = render(spec, v, options);
    const Frame general = detail::render_general_loop(spec, v, options);
    const std::string what = fast.stats.kernel + " " + dump_spec(spec);
    EXPECT_TRUE(same_bits(fast.image, general.image)) << what;
    EXPECT_TRUE(bitwise_equal(*fast.records, *general.records)) << what;
    EXPECT_EQ(fast.stats.samples, general.stats.samples) << what;
    EXPECT_EQ(fast.stats.samples_skipped, general.stats.samples_skipped) << what;
    RenderOptions one = options, two = options;
    one.threads = 1;
    two.threads = 2;
    EXPECT_TRUE(same_bits(render(spec, v, one).image, render(spec, v, two).image)) << what;
    Spec plain = spec;
    plain.reconstruction.sampling.jitter = 0;
    EXPECT_FALSE(same_bits(render(plain, v, options).image, fast.image)) << what;
    Spec reseeded = spec;
    reseeded.reconstruction.sampling.jitter_seed = 8;
    EXPECT_FALSE(same_bits(render(reseeded, v, options).image, fast.image)) << what;
  }
}

TEST(RaycastJitter, TheFirstSampleOfEveryRayMovesByItsOwnOffset) {
  // Straight onto a face of a constant cube: every ray enters at the same t, so without
  // jitter every pixel's first record starts there, and with it at that t + jitter u step.
  // Point samples (DISC, SINGLE), so that a record starts at each lattice position (an
  // interval rule's first record would run from the entry to the moved lattice).
  Spec s = base_spec(16);
  s.color_lighting.integration = ColorIntegration::Discrete;
  s.color_lighting.composite_color = CompositeColor::Single;
  s.classification.opacity = {{0, 0.1}, {255, 0.1}};
  s.reconstruction.sampling.step = 0.5;
  s.algorithm.empty_space_bounds = false;
  const Volume v = constant_volume(5, 100.0f);
  RenderOptions o;
  o.records = true;
  const Frame plain = render(s, v, o);
  s.reconstruction.sampling.jitter = 0.8;
  s.reconstruction.sampling.jitter_seed = 3;
  const Frame jittered = render(s, v, o);
  const double step = 0.5 * v.spacing()[0];
  std::set<float> starts;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const std::size_t p = std::size_t(y) * 16 + std::size_t(x);
      ASSERT_FALSE(plain.records->pixel(p).empty());
      const double t_in = plain.records->pixel(p).front().t0;
      const double t0 = jittered.records->pixel(p).front().t0;
      const double offset = 0.8 * jitter_unit(3, x, y, 0, 0) * step;
      EXPECT_NEAR(t0 - t_in, offset, 1e-6) << x << ", " << y;
      EXPECT_GE(t0 - t_in, 0.0);
      EXPECT_LT(t0 - t_in, 0.8 * step + 1e-6);
      starts.insert(jittered.records->pixel(p).front().t0);
    }
  EXPECT_GT(starts.size(), 200u);  // per pixel, not one offset for the frame
}

TEST(RaycastJitter, JitterUnitIsInTheUnitIntervalAndSpreadsOverIt) {
  double lo = 1, hi = 0, sum = 0;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    const double u = jitter_unit(1, i % 64, i / 64, 0, 0);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 0.01);
  EXPECT_GT(hi, 0.99);
  EXPECT_NEAR(sum / n, 0.5, 0.02);
  EXPECT_EQ(jitter_unit(1, 2, 3, 0, 0), jitter_unit(1, 2, 3, 0, 0));
  EXPECT_NE(jitter_unit(1, 2, 3, 0, 0), jitter_unit(2, 2, 3, 0, 0));
  EXPECT_NE(jitter_unit(1, 2, 3, 0, 0), jitter_unit(1, 3, 2, 0, 0));
}

}  // namespace
}  // namespace dvrdiff::raycast
