// PREINT (pre-integrated classification, exact per interval) against analytic values: the
// reference's check value for linear extinction and colour, constant slabs, a ramp with a
// linear opacity under the power law, splitting at breakpoints and steps; and INTEG
// converging to it as the step shrinks.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/preintegrate.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"

namespace dvrdiff {
namespace {

Spec preint_spec(int size = 4) {
  Spec s = default_spec();
  s.image.width = size;
  s.image.height = size;
  s.color_lighting.integration = ColorIntegration::PreIntegrated;
  s.color_lighting.opacity_precision = OpacityPrecision::Float64;
  return s;
}

// The reference formulas' check value (docs/render.md, PREINT): tau_f = 0.2, tau_b = 2, C_f = 1, C_b = 0, l = 1.5 gives
// C~ = 0.389445, alpha = 0.807950. With the exponential law tau = alpha / u, u = 0.5.
TEST(PreIntegration, LinearExtinctionAndColourMatchTheClosedForm) {
  Spec s = preint_spec();
  s.classification.opacity = {{0, 0.1}, {1, 1.0}};
  s.classification.color = {{0, 1, 1, 1}, {1, 0, 0, 0}};
  s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
  s.color_lighting.correction_unit = 0.5;
  const PreIntegrator p(s, 1.0);
  const Contribution c = p(0.0, 1.0, 1.5);
  EXPECT_NEAR(c.alpha, 0.807950, 1e-6);
  EXPECT_NEAR(c.r, 0.389445, 1e-6);
  EXPECT_NEAR(c.g, 0.389445, 1e-6);
  EXPECT_NEAR(c.alpha, 1.0 - std::exp(-1.5 * (0.2 + 2.0) / 2.0), 1e-13);
  EXPECT_DOUBLE_EQ(c.alpha_raw, 0.1);
  // Backwards: the same opacity, the colour seen from the other end.
  const Contribution back = p(1.0, 0.0, 1.5);
  EXPECT_NEAR(back.alpha, c.alpha, 1e-13);
  EXPECT_GT(back.r, 0.0);
  EXPECT_LT(back.r, c.r);
}

// Constant TF: 1 - (1 - alpha)^(l/u) = 1 - exp(-kappa l), colour C alpha, both laws.
TEST(PreIntegration, ConstantSlabIsOneMinusExpMinusKappaL) {
  for (OpacityCorrection law : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double length : {1e-6, 0.3, 1.0, 4.0, 40.0}) {
      Spec s = preint_spec();
      s.classification.opacity = {{0, 0.3}, {255, 0.3}};
      s.classification.color = {{0, 0.5, 0.25, 1}};
      s.color_lighting.opacity_correction = law;
      const PreIntegrator p(s, 1.0);
      const double kappa = law == OpacityCorrection::Power ? -std::log(0.7) : 0.3;
      const double expected = -std::expm1(-kappa * length);
      const Contribution c = p(10.0, 200.0, length);
      EXPECT_NEAR(c.alpha, expected, 1e-14 + 1e-12 * expected) << length;
      EXPECT_NEAR(c.r, 0.5 * expected, 1e-14 + 1e-12 * expected) << length;
      EXPECT_NEAR(c.b, expected, 1e-14 + 1e-12 * expected) << length;
    }
}

// Power law, opacity linear in the value from 0 to 0.8 over a length 4: the optical depth is
// int_0^4 -log(1 - 0.2 x) dx = 5 [(1 - a) log(1 - a) + a] at a = 0.8.
TEST(PreIntegration, LinearOpacityUnderThePowerLawHasAClosedForm) {
  Spec s = preint_spec();
  s.classification.opacity = {{0, 0}, {255, 0.8}};
  s.classification.color = {{0, 1, 1, 1}};
  const PreIntegrator p(s, 1.0);
  const double depth = 5.0 * (0.2 * std::log(0.2) + 0.8);
  EXPECT_NEAR(p.optical_depth(0.0, 0.8, 4.0), depth, 1e-14);
  const Contribution c = p(0.0, 255.0, 4.0);
  EXPECT_NEAR(c.alpha, 1.0 - std::exp(-depth), 1e-13);
  EXPECT_NEAR(c.r, c.alpha, 1e-12);  // white: C~ = alpha
  // Nearly equal ends use the Taylor form: continuous across its threshold.
  auto mean_h = [](long double x, long double y) {  // (H(y) - H(x)) / (y - x) in long double
    auto H = [](long double a) { return (1 - a) * std::log1pl(-a) + a; };
    return double((H(y) - H(x)) / (y - x));
  };
  for (double d : {0.9e-6, 1.1e-6, 1e-9})
    EXPECT_NEAR(p.optical_depth(0.5, 0.5 + d, 1.0), mean_h(0.5L, 0.5L + (long double)d), 1e-11) << d;
  EXPECT_NEAR(p.optical_depth(0.5, 0.5, 2.0), -2.0 * std::log(0.5), 1e-15);
  // Fully opaque at one end is finite; opaque throughout is opaque.
  EXPECT_NEAR(p.optical_depth(0.0, 1.0, 1.0), 1.0, 1e-15);
  EXPECT_TRUE(std::isinf(p.optical_depth(1.0, 1.0, 1.0)));
}

// An associated TF with S = alpha * white integrates like the unassociated white one.
TEST(PreIntegration, AssociatedColoursMatchTheirUnassociatedForm) {
  Spec nas = preint_spec();
  nas.classification.opacity = {{0, 0.05}, {100, 0.9}, {255, 0.2}};
  nas.classification.color = {{0, 1, 1, 1}};
  Spec as = nas;
  as.classification.color_domain = ColorDomain::Associative;
  as.classification.color = {{0, 0.05, 0.05, 0.05}, {100, 0.9, 0.9, 0.9}, {255, 0.2, 0.2, 0.2}};
  const PreIntegrator pn(nas, 1.0), pa(as, 1.0);
  for (auto [f, b, l] : {std::array<double, 3>{0, 255, 3}, {30, 120, 0.7}, {200, 10, 2}}) {
    const Contribution cn = pn(f, b, l), ca = pa(f, b, l);
    EXPECT_NEAR(ca.alpha, cn.alpha, 1e-13);
    EXPECT_NEAR(ca.r, cn.r, 1e-10) << f << " " << b;
    EXPECT_NEAR(cn.r, cn.alpha, 1e-12);
  }
}

// Splitting an interval at any point and compositing the halves gives the whole (the scalar
// is linear, so the halves are the same segment); a TF step is honoured on the right side.
TEST(PreIntegration, SplitIntervalsCompositeToTheWhole) {
  Spec s = preint_spec();
  s.classification.opacity = {{0, 0}, {60, 0.7}, {60, 0.1}, {180, 0.5}, {255, 0.05}};
  s.classification.color = {{0, 1, 0, 0}, {128, 0, 1, 0}, {255, 0, 0, 1}};
  const PreIntegrator p(s, 1.0);
  for (double cut : {0.1, 0.37, 0.5, 0.9}) {
    const double f = 20, b = 240, l = 3;
    const double m = f + (b - f) * cut;
    const Contribution whole = p(f, b, l), a = p(f, m, cut * l), c = p(m, b, (1 - cut) * l);
    EXPECT_NEAR(whole.alpha, a.alpha + (1 - a.alpha) * c.alpha, 1e-12) << cut;
    EXPECT_NEAR(whole.r, a.r + (1 - a.alpha) * c.r, 1e-11) << cut;
    EXPECT_NEAR(whole.g, a.g + (1 - a.alpha) * c.g, 1e-11) << cut;
    EXPECT_NEAR(whole.b, a.b + (1 - a.alpha) * c.b, 1e-11) << cut;
  }
}

// The ray caster: constant slab and linear ramp exact at any step (REG and CF), and INTEG
// (SINGLE, front sample) converging to PREINT at first order as the step shrinks.
TEST(PreIntegration, RayCasterIsExactOnSlabsAndRamps) {
  const Volume ramp = data::ramp(5, RampAxis::Z, 0, 255);
  const double depth = 5.0 * (0.2 * std::log(0.2) + 0.8);
  for (SamplingPattern pattern : {SamplingPattern::Regular, SamplingPattern::CellFace})
    for (double step : {0.3, 1.0, 2.5}) {
      Spec s = preint_spec();
      s.classification.opacity = {{0, 0}, {255, 0.8}};
      s.classification.color = {{0, 1, 1, 1}};
      s.reconstruction.sampling.pattern = pattern;
      s.reconstruction.sampling.step = step;
      const Frame f = raycast::render(s, ramp);
      for (const Rgba& px : f.image.pixels()) {
        EXPECT_NEAR(px.a, 1.0 - std::exp(-depth), 2e-7) << step;
        EXPECT_NEAR(px.r, px.a, 2e-7);
      }
    }
}

TEST(PreIntegration, IntegConvergesToPreintAsTheStepShrinks) {
  const Volume ramp = data::ramp(5, RampAxis::Z, 0, 255);
  Spec s = preint_spec();  // the default red / white TF
  const Image exact = raycast::render(s, ramp).image;
  double previous = INFINITY;
  for (double step : {1.0, 0.5, 0.25, 0.125, 0.0625}) {
    Spec integ = s;
    integ.color_lighting.integration = ColorIntegration::Integrated;
    integ.reconstruction.sampling.step = step;
    const Image im = raycast::render(integ, ramp).image;
    double error = 0;
    for (std::size_t i = 0; i < im.pixels().size(); ++i)
      error = std::max({error, std::fabs(double(im.pixels()[i].a) - exact.pixels()[i].a),
                        std::fabs(double(im.pixels()[i].g) - exact.pixels()[i].g)});
    EXPECT_LT(error, previous) << step;
    if (std::isfinite(previous)) {
      EXPECT_NEAR(error / previous, 0.5, 0.15) << step;  // first order
    }
    previous = error;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(PreIntegration, SpecsThatCannotBePreintegratedAreRejected) {
  Spec s = preint_spec();
  EXPECT_NO_THROW(validate(s));
  Spec color = s;
  color.pipeline_order = PipelineOrder::Color;
  EXPECT_THROW(validate(color), Error);
  Spec none = s;
  none.color_lighting.opacity_correction = OpacityCorrection::None;
  EXPECT_THROW(validate(none), Error);
  Spec splat = preset_spec("splatting");
  splat.color_lighting.integration = ColorIntegration::PreIntegrated;
  try {
    validate(splat);
    ADD_FAILURE() << "a splat spec with PREINT validated";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("algorithm.engine"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvrdiff
