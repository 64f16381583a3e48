// Compositing, shared by both engines: opacity correction for an interval's length (in the
// numerically stable forms), the contribution of one interval under DISC / INTEG / CONST and
// SINGLE / AVERAGING, and front-to-back accumulation in float32, float64 or uint8 opacity.
// Rules (docs/render.md): INTEG integrates the unassociated colour over the interval,
// C~ = C * alpha(len); DISC and CONST composite the sample colour S as the equation reads it:
// Eq. 3 (AS) takes S as associated, Eq. 4 (NAS) multiplies it by alpha.
#pragma once

#include <algorithm>
#include <cmath>

#include "pipeline/classify.hpp"
#include "specs/spec.hpp"

namespace dvrdiff {

// alpha for an interval of `ratio` = length / unit under the convention. Finite and in
// [0, 1] for any alpha in [0, 1] and ratio >= 0 (ratio 0 gives 0; alpha 1 gives 1).
inline double corrected_opacity(double alpha, double ratio, OpacityCorrection convention) noexcept {
  if (!(alpha > 0.0) || !(ratio > 0.0)) return 0.0;
  switch (convention) {
    case OpacityCorrection::None: return alpha;
    case OpacityCorrection::Power:
      if (alpha >= 1.0) return 1.0;
      if (ratio == 1.0) return alpha;  // exact, and the common case (step = unit)
      return -std::expm1(ratio * std::log1p(-alpha));
    case OpacityCorrection::Exponential: return -std::expm1(-alpha * ratio);
  }
  return alpha;
}

// alpha(len) / alpha, stable for tiny alpha (the emission limit is `ratio`).
inline double opacity_ratio(double alpha, double ratio, OpacityCorrection convention) noexcept {
  if (convention == OpacityCorrection::None) return 1.0;
  if (convention == OpacityCorrection::Power && ratio == 1.0) return 1.0;
  if (alpha > 1e-8) return corrected_opacity(alpha, ratio, convention) / alpha;
  if (convention == OpacityCorrection::Power) return ratio * (1.0 + (1.0 - ratio) * alpha / 2.0);
  return ratio * (1.0 - alpha * ratio / 2.0);
}

// One interval's contribution, associated, as composited.
// Kept in double so that float64 opacity precision is not limited by the contribution.
struct Contribution {
  double r = 0, g = 0, b = 0;
  double alpha = 0;      // after interval-length correction
  double alpha_raw = 0;  // before
  bool empty() const noexcept { return alpha == 0 && r == 0 && g == 0 && b == 0; }
};

// Everything that decides how an interval becomes a contribution, fixed per frame.
struct IntervalRule {
  ColorIntegration integration = ColorIntegration::Integrated;
  bool averaging = false;
  OpacityCorrection correction = OpacityCorrection::Power;
  double unit = 1.0;               // u, in the same length unit as the intervals
  double constant = 1.0;           // CONST
  bool colors_associated = false;  // the samples' colours are associated
  bool equation_associated = true; // Eq. 3 (AS) rather than Eq. 4 (NAS)

  static IntervalRule from(const Spec& spec, bool colors_associated, double unit_length);

  // The contribution of [front, back] of `length`; `back` is read only when averaging.
  Contribution operator()(const Material& front, const Material& back, double length) const noexcept {
    if (integration == ColorIntegration::Integrated)
      return averaging ? apply<true, true>(front, back, length) : apply<true, false>(front, back, length);
    return averaging ? apply<false, true>(front, back, length) : apply<false, false>(front, back, length);
  }

  // The same with the integration (INTEG or not) and the averaging fixed by the caller
  // (the ray caster's typed loops): Integrated must be integration == Integrated and
  // Averaging must be `averaging`.
  template <bool Integrated, bool Averaging>
  Contribution apply(const Material& front, const Material& back, double length) const noexcept {
    Material m = front;
    if constexpr (Averaging)
      m = {0.5f * (front.r + back.r), 0.5f * (front.g + back.g), 0.5f * (front.b + back.b),
           0.5f * (front.a + back.a)};
    const double a = std::clamp(double(m.a), 0.0, 1.0);
    if constexpr (Integrated) {
      const double ratio = length / unit;
      const double ac = corrected_opacity(a, ratio, correction);
      // C~ = C * alpha(len); for associated S, C = S / alpha, so C~ = S * alpha(len)/alpha.
      const double k = colors_associated ? opacity_ratio(a, ratio, correction) : ac;
      return {m.r * k, m.g * k, m.b * k, ac, a};
    } else {
      const double k = (equation_associated ? 1.0 : a) *
                       (integration == ColorIntegration::Constant ? constant : 1.0);
      return {m.r * k, m.g * k, m.b * k, a, a};
    }
  }
};

// An accumulated opacity rounded to 8 bits (opacity precision uint8): the nearest k / 255.
template <class T>
[[gnu::always_inline]] inline T quantize_opacity(T a) noexcept {
  return std::nearbyint(a * T(255)) / T(255);
}

// Front-to-back accumulation ("over"); T is float or double, Quantize rounds the opacity to
// 8 bits after each step (opacity precision uint8). The colour follows the opacity that was
// actually added: a contribution's colour is scaled by (rounded increment) / (exact
// increment), so when the rounded opacity stalls under many thin intervals the colour stalls
// with it and never exceeds the opacity (an emission-only contribution, alpha 0, is added as
// it is).
template <class T, bool Quantize>
struct FrontToBack {
  T r = 0, g = 0, b = 0, a = 0;
  void add(const Contribution& c) noexcept {
    const T w = T(1) - a;
    if constexpr (Quantize) {
      const T exact = w * T(c.alpha);
      const T next = quantize_opacity(a + exact);
      const T k = exact > T(0) ? (next - a) / exact : T(1);
      r += k * w * T(c.r);
      g += k * w * T(c.g);
      b += k * w * T(c.b);
      a = next;
    } else {
      r += w * T(c.r);
      g += w * T(c.g);
      b += w * T(c.b);
      a += w * T(c.alpha);
    }
  }
};

}  // namespace dvrdiff
