// Compositing at the edges of its range (pipeline/composite.hpp): opacity correction for tiny
// intervals and for opacities next to 1, in both conventions, against long-double values;
// a million tiny samples against 1 - exp(-sum kappa), in the compositing arithmetic and
// through the ray caster.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>

#include "pipeline/composite.hpp"
#include "tests/stability/stability_util.hpp"

namespace dvrdiff::stability {
namespace {

long double exact_corrected(long double alpha, long double ratio, OpacityCorrection c) {
  if (!(alpha > 0) || !(ratio > 0)) return 0;
  if (c == OpacityCorrection::None) return alpha;
  if (c == OpacityCorrection::Power)
    return alpha >= 1 ? 1.0L : -std::expm1l(ratio * std::log1pl(-alpha));
  return -std::expm1l(-alpha * ratio);
}

const double kAlphas[] = {0.0,   4.9e-324, 1e-300, 1e-200, 1e-30, 1e-12,
                          1e-9,  1e-8,     1.0000000000000002e-8, 1e-6, 0.01, 0.3,
                          0.5,   0.9,      0.999999, 1.0 - 1e-9, 1.0 - 1e-12,
                          1.0 - 1e-15, std::nextafter(1.0, 0.0), 1.0};
const double kRatios[] = {0.0, 4.9e-324, 1e-300, 1e-100, 1e-20, 1e-12, 1e-9, 1e-6, 1e-4,
                          0.01, 0.5, 1.0, std::nextafter(1.0, 2.0), 1.7, 7.0, 100.0, 1e4};

// alpha(len) in [0, 1], finite, to a few ulps of the exact value, for every convention.
TEST(CompositeStability, CorrectedOpacityIsExactAtTinyIntervalsAndNearOne) {
  for (OpacityCorrection c :
       {OpacityCorrection::None, OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double alpha : kAlphas)
      for (double ratio : kRatios) {
        const double a = corrected_opacity(alpha, ratio, c);
        ASSERT_TRUE(std::isfinite(a)) << alpha << " " << ratio;
        ASSERT_GE(a, 0.0);
        ASSERT_LE(a, 1.0);
        const long double exact = exact_corrected(alpha, ratio, c);
        EXPECT_NEAR(a, double(exact), 4.5e-16 * double(exact) + 1e-320)
            << "alpha " << alpha << " ratio " << ratio << " convention " << int(c);
      }
}

// Both conventions are nondecreasing in the interval length and in alpha, and reach 1 only
// when the exact value rounds to 1.
TEST(CompositeStability, CorrectedOpacityIsMonotone) {
  for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double alpha : kAlphas) {
      double last = 0;
      for (double ratio : kRatios) {
        const double a = corrected_opacity(alpha, ratio, c);
        EXPECT_GE(a, last) << "alpha " << alpha << " ratio " << ratio;
        last = a;
      }
    }
  for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double ratio : kRatios) {
      double last = 0;
      for (double alpha : kAlphas) {
        const double a = corrected_opacity(alpha, ratio, c);
        EXPECT_GE(a, last) << "alpha " << alpha << " ratio " << ratio;
        last = a;
      }
    }
}

// alpha(len) / alpha: the colour factor of associated samples. Its tiny-alpha branch
// (alpha <= 1e-8) is the first-order series, whose relative error is (alpha ratio)^2 / 6 at
// most; on either side of the switch it agrees with the exact ratio.
TEST(CompositeStability, OpacityRatioIsContinuousAndAccurate) {
  for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double alpha : kAlphas) {
      if (!(alpha > 0)) continue;
      for (double ratio : kRatios) {
        if (!(ratio > 0)) continue;
        const double phi = opacity_ratio(alpha, ratio, c);
        ASSERT_TRUE(std::isfinite(phi)) << alpha << " " << ratio;
        ASSERT_GE(phi, 0.0);
        const long double exact = exact_corrected(alpha, ratio, c) / alpha;
        const double ar = alpha * ratio;
        const double tolerance = 1e-15 + (alpha <= 1e-8 ? ar * ar / 3 : 0.0);
        EXPECT_NEAR(phi, double(exact), tolerance * double(exact) + 1e-300)
            << "alpha " << alpha << " ratio " << ratio << " convention " << int(c);
        // The colour never exceeds what full opacity would give: phi * alpha <= 1.
        EXPECT_LE(phi * alpha, 1.0 + 1e-15);
      }
    }
  // At the switch the two branches meet, to the series' truncation error (alpha ratio)^2 / 3.
  for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (double ratio : {1e-6, 0.5, 3.0, 100.0, 1e4}) {
      const double below = opacity_ratio(1e-8, ratio, c);
      const double above = opacity_ratio(std::nextafter(1e-8, 1.0), ratio, c);
      const double ar = 1e-8 * ratio;
      EXPECT_NEAR(below, above, below * (4e-16 + ar * ar / 3)) << ratio;
    }
}

// One interval's contribution: tiny and zero lengths give nothing, opacity 1 stays 1,
// colours stay within alpha (associated) for every integration rule.
TEST(CompositeStability, IntervalRuleAtTheEdges) {
  const Material white{1, 1, 1, 0};
  for (bool associated : {false, true})
    for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential})
      for (float a : {0.0f, 1e-38f, 1e-20f, 1e-7f, 0.5f, 0.99999994f, 1.0f}) {
        IntervalRule rule;
        rule.correction = c;
        rule.colors_associated = associated;
        Material m = white;
        m.a = a;
        if (associated) m.r = m.g = m.b = a;  // associated white
        for (double length : {0.0, 1e-300, 1e-12, 1e-6, 1.0, 1e3}) {
          const Contribution k = rule(m, m, length);
          ASSERT_TRUE(std::isfinite(k.r) && std::isfinite(k.alpha));
          EXPECT_GE(k.alpha, 0.0);
          EXPECT_LE(k.alpha, 1.0);
          EXPECT_LE(k.r, k.alpha * (1 + 1e-15) + 1e-300) << a << " " << length;
          EXPECT_NEAR(k.r, k.alpha, 1e-15 * k.alpha + 1e-300) << a << " " << length;
          if (length == 0) {
            EXPECT_EQ(k.alpha, 0.0);
          }
          if (a == 1.0f && length > 0 && c == OpacityCorrection::Power) {
            EXPECT_EQ(k.alpha, 1.0);
          }
        }
      }
}

// Accumulated opacity never leaves [0, 1], in float, double and uint8 precision, even when
// every contribution is opaque or just below it.
TEST(CompositeStability, AccumulationStaysInTheUnitInterval) {
  for (double alpha : {1.0, std::nextafter(1.0, 0.0), 1.0 - 1e-7, 0.999, 0.5, 1e-30}) {
    Contribution c{alpha, alpha, alpha, alpha, alpha};
    FrontToBack<float, false> f;
    FrontToBack<double, false> d;
    FrontToBack<float, true> q;
    for (int i = 0; i < 1000; ++i) {
      f.add(c);
      d.add(c);
      q.add(c);
      ASSERT_LE(f.a, 1.0f);
      ASSERT_LE(d.a, 1.0);
      ASSERT_LE(q.a, 1.0f);
      ASSERT_LE(f.r, 1.0f + 1e-6f);
      ASSERT_LE(d.r, 1.0 + 1e-15);
    }
    EXPECT_GE(d.a, alpha);
  }
}

// 10^6 tiny samples whose extinctions kappa_i vary (in [0, 1): a classified opacity is
// clamped to 1): the product of their transparencies is exp(-sum kappa_i dt) to double
// rounding per step; float accumulation stays within its per-step rounding bound; the colour
// of white samples is the opacity.
TEST(CompositeStability, AMillionTinySamplesGiveOneMinusExpOfTheSum) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> kappa(0.0, 1.0);
  const int n = 1000000;
  const double dt = 2.5e-6;  // chord 2.5
  IntervalRule rule;
  rule.correction = OpacityCorrection::Exponential;
  FrontToBack<double, false> d;
  FrontToBack<float, false> f;
  long double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double k = kappa(rng);
    sum += static_cast<long double>(k) * dt;
    const Contribution c = rule(Material{1, 1, 1, float(k)}, Material{}, dt);
    d.add(c);
    f.add(c);
  }
  // kappa was rounded to float for the Material: use the same values for the reference.
  rng.seed(8);
  sum = 0;
  for (int i = 0; i < n; ++i) sum += static_cast<long double>(float(kappa(rng))) * dt;
  const double expected = double(-std::expm1l(-sum));
  EXPECT_NEAR(d.a, expected, 2e-10);
  EXPECT_NEAR(d.r, expected, 2e-10);
  EXPECT_NEAR(f.a, expected, n * double(FLT_EPSILON) * 0.5);
  EXPECT_TRUE(std::isfinite(f.a) && f.a <= 1.0f);
  // The power convention with a constant alpha: (1 - alpha)^(n dt).
  IntervalRule power;
  FrontToBack<double, false> p;
  const Contribution c = power(Material{1, 1, 1, 0.3f}, Material{}, dt);
  for (int i = 0; i < n; ++i) p.add(c);
  EXPECT_NEAR(p.a, 1.0 - std::pow(1.0 - double(0.3f), n * dt), 2e-10);
}

// The same through the ray caster: a ray of chord 4 with a REG step of 4e-6 takes 10^6
// samples of a constant field and must give 1 - (1 - alpha0)^4 (float64 accumulation; the
// image is float, so to its rounding).
TEST(CompositeStability, AMillionSamplesAlongOneRay) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (OpacityCorrection c : {OpacityCorrection::Power, OpacityCorrection::Exponential}) {
    Spec s = slab_spec(0.3, 2, 1);
    s.reconstruction.sampling.step = 4e-6;
    s.color_lighting.opacity_correction = c;
    s.algorithm.empty_space_bounds = false;
    const Frame f = render(s, v);
    EXPECT_GE(f.stats.samples, 2000000u);
    const double a0 = classified(0.3);
    const double expected = c == OpacityCorrection::Power ? 1.0 - std::pow(1.0 - a0, 4.0)
                                                          : -std::expm1(-a0 * 4.0);
    for (const Rgba& p : f.image.pixels()) {
      EXPECT_NEAR(p.a, expected, 3e-7) << int(c);
      EXPECT_NEAR(p.r, expected, 3e-7) << int(c);
    }
    expect_bounded(f.image, "a million samples");
  }
}

// Opacity next to 1 through the engine: alpha0 = 1 - 2^-24 (the float just below 1), 1 itself
// and 0.9999; the ray's opacity is 1 - (1 - alpha0)^4, and nothing overshoots. float64 is
// exact to the image's rounding. float32 accumulation stops moving once a step adds less
// than half an ulp below 1, i.e. within 2^-25 / alpha_step of 1: that is its precision.
TEST(CompositeStability, OpacityNearOneThroughTheEngine) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (double alpha0 : {1.0 - 1.0 / 16777216.0, 1.0, 0.9999})
    for (OpacityPrecision precision : {OpacityPrecision::Float32, OpacityPrecision::Float64})
      for (double step : {1e-3, 0.37, 1.0, 3.0}) {
        Spec s = slab_spec(alpha0, 3, 3);
        s.color_lighting.opacity_precision = precision;
        s.reconstruction.sampling.step = step;
        const Frame f = render(s, v);
        const std::string what = "alpha0 " + std::to_string(alpha0) + " step " + std::to_string(step);
        expect_bounded(f.image, what);
        const double a0 = classified(alpha0);
        const double expected = 1.0 - std::pow(1.0 - a0, 4.0);
        const double per_step = -std::expm1(std::min(step, 4.0) * std::log1p(-a0));
        const double bound = precision == OpacityPrecision::Float64 ? 1e-7 : 1e-7 + 0x1p-25 / per_step;
        for (const Rgba& p : f.image.pixels()) {
          EXPECT_NEAR(p.a, expected, bound) << what << " " << int(precision);
          EXPECT_LE(p.r, p.a * (1 + 1e-6)) << what << " " << int(precision);
        }
      }
}

// 8-bit opacity accumulation (opacity_precision uint8) rounds the accumulated opacity to
// 1/255 after each step, so with many thin intervals it stops rising (the quantizer the item
// asks for). The associated colour must still never exceed the opacity.
TEST(CompositeStability, Uint8AccumulationKeepsTheColourWithinTheOpacity) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (double alpha0 : {1.0 - 1.0 / 16777216.0, 0.9999, 0.5})
    for (double step : {1e-3, 0.37, 1.0}) {
      Spec s = slab_spec(alpha0, 3, 3);
      s.color_lighting.opacity_precision = OpacityPrecision::Uint8;
      s.reconstruction.sampling.step = step;
      const Frame f = render(s, v);
      const std::string what = "uint8, alpha0 " + std::to_string(alpha0) + " step " + std::to_string(step);
      expect_bounded(f.image, what);
      for (const Rgba& p : f.image.pixels()) EXPECT_LE(p.r, p.a + 0.5f / 255) << what;
    }
}

}  // namespace
}  // namespace dvrdiff::stability
