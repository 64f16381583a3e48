// Classification where gradients vanish (Levoy's ISO and RB surfaces, Phong normals) and
// data at the ends of its range: L = H, H - L = 1e-6, values near the float maximum.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <tuple>

#include "pipeline/classify.hpp"
#include "data/generators.hpp"
#include "tests/stability/stability_util.hpp"

namespace dvrdiff::stability {
namespace {

// Gradient magnitudes from zero to infinite (float data overflowing a difference).
const double kGradients[] = {0.0, 1e-300, 1e-30, 1e-9, 1.0, 1e300, INFINITY};

void expect_material(const Material& m, const std::string& what) {
  EXPECT_TRUE(std::isfinite(m.r) && std::isfinite(m.g) && std::isfinite(m.b) && std::isfinite(m.a))
      << what;
  EXPECT_GE(m.a, 0.0f) << what;
  EXPECT_LE(m.a, 1.0f) << what;
}

// Levoy's iso-value contour at |grad f| = 0: opacity alpha_v exactly on the value, 0 off it;
// a tiny or infinite gradient gives no NaN.
TEST(ClassifyStability, IsoValueWithZeroGradient) {
  Spec s = default_spec();
  s.classification.surface.type = SurfaceType::IsoValue;
  s.classification.surface.contours = {{100.0, 1.0, 0.8}, {200.0, 0.5, 0.6}};
  const Classifier c(s);
  EXPECT_FLOAT_EQ(c.classify(100.0, 0.0).a, 0.8f);
  EXPECT_FLOAT_EQ(c.classify(200.0, 0.0).a, 0.6f);
  EXPECT_EQ(c.classify(100.0 + 1e-12, 0.0).a, 0.0f);
  EXPECT_EQ(c.classify(150.0, 0.0).a, 0.0f);
  // Levoy's formula: alpha_n (1 - |f_n - f| / (r_n |grad f|)) where |f_n - f| <= r_n |grad f|,
  // contours combined as 1 - prod(1 - alpha_n).
  auto levoy = [](double f, double g) {
    double transparency = 1;
    for (const auto& [value, r, alpha] : {std::tuple{100.0, 1.0, 0.8}, std::tuple{200.0, 0.5, 0.6}}) {
      const double d = std::fabs(value - f);
      const double a = g == 0 ? (d == 0 ? alpha : 0.0)
                              : (d <= r * g ? alpha * (1 - (std::isinf(g) ? 0.0 : d / (r * g))) : 0.0);
      transparency *= 1 - a;
    }
    return 1 - transparency;
  };
  for (double g : kGradients)
    for (double f : {-1e300, 0.0, 99.999, 100.0, 100.5, 200.0, 1e300}) {
      const Material m = c.classify(f, g);
      const std::string what = "ISO f " + std::to_string(f) + " g " + std::to_string(g);
      expect_material(m, what);
      EXPECT_NEAR(m.a, levoy(f, g), 1e-7) << what;
    }
}

// r |grad f| underflowing to 0 while |grad f| > 0 (a denormal gradient, or a tiny thickness):
// on the contour that is 0 / 0.
TEST(ClassifyStability, IsoValueWhereThicknessTimesGradientUnderflows) {
  Spec s = default_spec();
  s.classification.surface.type = SurfaceType::IsoValue;
  s.classification.surface.contours = {{100.0, 1.0, 0.8}, {200.0, 1e-300, 0.6}};
  const Classifier c(s);
  for (double g : {4.9e-324, 1e-310, 1e-30}) {
    expect_material(c.classify(100.0, g), "ISO on the value, g " + std::to_string(g));
    expect_material(c.classify(200.0, g), "ISO thickness 1e-300, g " + std::to_string(g));
  }
}

// Region boundaries: without a scaling table Levoy's raw |grad f| multiplies the opacity, so
// a zero gradient is transparent; with one, G(0) decides.
TEST(ClassifyStability, RegionBoundaryWithZeroGradient) {
  Spec s = preset_spec("shear-warp");
  s.classification.combine = SurfaceCombine::Replace;
  s.classification.gradient_scaling.clear();
  const Classifier raw(s);
  for (double f : {0.0, 127.0, 127.5, 128.0, 255.0}) {
    EXPECT_EQ(raw.classify(f, 0.0).a, 0.0f) << f;
    for (double g : kGradients) {
      if (std::isfinite(g)) expect_material(raw.classify(f, g), "RB raw g " + std::to_string(g));
    }
  }
  s.classification.gradient_scaling = {{0, 0.25}, {10, 1}};
  const Classifier scaled(s);
  EXPECT_FLOAT_EQ(scaled.classify(200.0, 0.0).a, 0.45f * 0.25f);
  for (double g : kGradients)
    for (double f : {0.0, 127.5, 255.0}) expect_material(scaled.classify(f, g), "RB scaled");
}

// An infinite gradient magnitude (float differences overflow for data near the float maximum)
// times a zero region opacity.
TEST(ClassifyStability, RegionBoundaryWithInfiniteGradient) {
  Spec s = preset_spec("shear-warp");
  s.classification.combine = SurfaceCombine::Replace;
  s.classification.gradient_scaling.clear();
  const Classifier raw(s);
  for (double f : {0.0, 127.0, 127.5, 128.0, 255.0, 300.0})
    expect_material(raw.classify(f, INFINITY), "RB raw, f " + std::to_string(f) + ", g inf");
}

// The engines on a constant field, where every gradient is zero: ISO on the field's value is
// the transfer function times alpha_v; ISO off it and RB are fully transparent; Phong shading
// of a zero normal is the ambient term alone.
TEST(ClassifyStability, ZeroGradientsThroughTheEngines) {
  const Volume v = constant_volume({6, 6, 6}, 100.0f);
  auto small = [](Spec s) {
    s.image.width = 12;
    s.image.height = 10;
    s.view.eye = {1.3, 0.9, 2.2};  // oblique
    return s;
  };
  for (GradientMethod method : {GradientMethod::CentralDifference,
                                GradientMethod::IntermediateDifference, GradientMethod::Filter}) {
    Spec iso = small(preset_spec("levoy"));
    iso.gradient.method = method;
    iso.classification.surface.contours = {{100.0, 1.0, 0.8}};
    const Frame on = render(iso, v);
    expect_bounded(on.image, "ISO on the value");
    Spec plain = iso;
    plain.classification.surface.type = SurfaceType::None;
    for (auto& p : plain.classification.opacity) p[1] *= double(0.8f);
    const Frame reference = render(plain, v);
    double max_alpha = 0;
    for (std::size_t i = 0; i < on.image.pixel_count(); ++i) {
      EXPECT_NEAR(on.image.pixels()[i].a, reference.image.pixels()[i].a, 1e-6);
      EXPECT_NEAR(on.image.pixels()[i].r, reference.image.pixels()[i].r, 1e-6);
      max_alpha = std::max(max_alpha, double(on.image.pixels()[i].a));
    }
    EXPECT_GT(max_alpha, 0.1);
    iso.classification.surface.contours = {{101.0, 1.0, 0.8}};
    const Frame off = render(iso, v);
    for (const Rgba& p : off.image.pixels()) EXPECT_EQ(p, Rgba{}) << "ISO off the value";

    Spec rb = small(preset_spec("shear-warp"));
    rb.gradient.method = method;
    rb.classification.gradient_scaling.clear();  // raw |grad f|
    const Frame clear = render(rb, v);
    for (const Rgba& p : clear.image.pixels()) EXPECT_EQ(p, Rgba{}) << "RB";

    Spec lit = small(preset_spec("levoy"));
    lit.gradient.method = method;
    lit.classification.surface.type = SurfaceType::None;
    lit.color_lighting.lighting.model = LightingModel::Phong;
    const Frame shaded = render(lit, v);
    lit.color_lighting.lighting.model = LightingModel::None;
    const Frame unlit = render(lit, v);
    expect_bounded(shaded.image, "Phong, zero normals");
    const double ka = LightingSpec{}.ambient;
    for (std::size_t i = 0; i < shaded.image.pixel_count(); ++i) {
      EXPECT_NEAR(shaded.image.pixels()[i].r, ka * unlit.image.pixels()[i].r, 1e-6);
      EXPECT_EQ(shaded.image.pixels()[i].a, unlit.image.pixels()[i].a);
    }
  }
}

// Data-valued spec items moved from [0, 255] to [low, high]: transfer-function abscissae,
// surface values and ranges, and gradient-scaling magnitudes (which scale with the data).
Spec rescaled(Spec s, double low, double high) {
  const double k = (high - low) / 255.0;
  auto map = [&](double v) { return low + v * k; };
  for (auto& p : s.classification.opacity) p[0] = map(p[0]);
  for (auto& p : s.classification.color) p[0] = map(p[0]);
  for (auto& p : s.classification.gradient_scaling) p[0] *= k;
  auto& surface = s.classification.surface;
  surface.range = {map(surface.range[0]), map(surface.range[1])};
  for (auto& c : surface.contours) c.value = map(c.value);
  for (auto& b : surface.boundaries) b.value = map(b.value);
  return s;
}

// Every preset over the 3^3 checkerboard with its data range moved: the images stay finite
// and bounded; where the move is exact in float (a pure scale by a power of two) they are
// the original images.
TEST(ClassifyStability, ExtremeDataRanges) {
  struct Range {
    double low, high;
    bool exact;  // the checkerboard and every spec item scale exactly
  };
  const Range ranges[] = {{0, 255.0 / 1048576.0, true},      // H - L = 2.4e-4, exact scale
                          {0, 255.0 * 0x1p-28, true},        // H - L ~ 1e-6
                          {1, 1 + 0x1p-20, false},           // H - L ~ 1e-6 on 1: 8 float steps
                          {100, 100, false},                 // L = H
                          {0, 255.0 * 0x1p119, true},        // H = 1.7e38, near float max
                          {-3.4e38, 3.4e38, false},          // the whole float range
                          {3.3e38, 3.4e38, false}};
  for (const auto& info : preset_infos()) {
    Spec base = preset_spec(info.name);
    base.image.width = 16;
    base.image.height = 12;
    base.view.eye = {1.2, 1.4, 2.5};  // oblique: gradients everywhere
    RenderOptions options;
    options.records = true;
    const Frame reference = render(base, data::checkerboard(3, 1, 0, 255), options);
    for (const Range& r : ranges) {
      const std::string what = std::string(info.name) + " L " + std::to_string(r.low) + " H " +
                               std::to_string(r.high);
      const Spec s = rescaled(base, r.low, r.high);
      const Frame f = render(s, data::checkerboard(3, 1, r.low, r.high), options);
      expect_bounded(f.image, what, 1e3);
      expect_bounded(*f.records, what, true);
      if (!r.exact) continue;
      for (std::size_t i = 0; i < f.image.pixel_count(); ++i) {
        EXPECT_NEAR(f.image.pixels()[i].a, reference.image.pixels()[i].a, 2e-6) << what;
        EXPECT_NEAR(f.image.pixels()[i].r, reference.image.pixels()[i].r, 2e-6) << what;
      }
    }
  }
}

// A rendering whose transfer function spans the whole double range does not overflow.
TEST(ClassifyStability, TransferFunctionAtTheEndsOfTheDoubleRange) {
  Spec s = default_spec();
  s.image.width = s.image.height = 8;
  s.classification.opacity = {{-DBL_MAX, 0.0}, {-1e300, 0.5}, {1e300, 0.5}, {DBL_MAX, 1.0}};
  s.classification.color = {{-DBL_MAX, 0, 0, 0}, {DBL_MAX, 1, 1, 1}};
  const Frame f = render(s, data::checkerboard(3, 1, -FLT_MAX, FLT_MAX));
  expect_bounded(f.image, "double range");
}

}  // namespace
}  // namespace dvrdiff::stability
