// Classification: data value (and gradient magnitude) -> colour and opacity, as the spec's
// transfer function and surface classification say. Levoy 1988's iso-value contour and
// region boundary surfaces with [KWP]'s gradient-magnitude scaling table; binary surfaces.
// The colour returned is in the transfer function's domain: associated (premultiplied) for
// an AS transfer function alone, unassociated otherwise (surface colours are materials).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "specs/spec.hpp"

namespace dvrdiff {

// A piecewise-linear function of one variable through sorted points; constant beyond the
// ends. Equal consecutive abscissae make a step (the right point wins at the step).
class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;
  PiecewiseLinear(std::vector<double> x, std::vector<double> y);
  // Inline: the per-pixel classifications of the object-order engine call it four times a
  // sample.
  double operator()(double v) const noexcept {
    const std::size_t n = x_.size();
    if (n == 0) return 0.0;
    const double* x = x_.data();
    const double* y = y_.data();
    if (v < x[0]) return y[0];
    if (v >= x[n - 1]) return y[n - 1];
    // The first point right of v: v lies in [x[i-1], x[i]) and x[i-1] < x[i].
    std::size_t i = 1;
    if (n <= 8) {
      while (x[i] <= v) ++i;
    } else {
      i = std::size_t(std::upper_bound(x, x + n, v) - x);
    }
    const double x0 = x[i - 1], x1 = x[i];
    const double u = (v - x0) / (x1 - x0);
    return y[i - 1] + u * (y[i] - y[i - 1]);
  }
  bool empty() const noexcept { return x_.empty(); }
  // Whether the function is zero everywhere on [lo, hi] (exactly, from its points).
  bool zero_on(double lo, double hi) const noexcept;

 private:
  std::vector<double> x_, y_;
};

// The function through a transfer function's [value, y] points, or through column c of its
// [value, r, g, b] points.
PiecewiseLinear piecewise_linear(const std::vector<std::array<double, 2>>& points);
PiecewiseLinear piecewise_linear(const std::vector<std::array<double, 4>>& points, int c);

struct Material {
  float r = 0, g = 0, b = 0;  // colour, associated or not as Classifier::output_associated()
  float a = 0;                // opacity
};

class Classifier {
 public:
  explicit Classifier(const Spec& spec);

  // Whether classify() reads the gradient magnitude (ISO, RB, or a scaling table).
  bool needs_gradient_magnitude() const noexcept { return needs_gradient_; }
  // Whether classify()'s colours are associated (an AS transfer function, no surface).
  bool output_associated() const noexcept { return output_associated_; }
  // Colour and opacity for value f with gradient magnitude g. Without a surface it is the
  // transfer function alone, inline.
  Material classify(double f, double g) const noexcept {
    if (surface_spec_.type != SurfaceType::None) return classify_with_surface(f, g);
    if (std::isnan(f)) return {};  // a NaN sample is transparent
    return transfer(f);
  }
  // Whether every value in [lo, hi] is transparent for every gradient magnitude.
  bool transparent_on(double lo, double hi) const noexcept;
  // Whether every value in [lo, hi] has zero colour (surface colours count as non-zero).
  bool colorless_on(double lo, double hi) const noexcept;

 private:
  Material transfer(double f) const noexcept {
    return {static_cast<float>(red_(f)), static_cast<float>(green_(f)), static_cast<float>(blue_(f)),
            static_cast<float>(opacity_(f))};
  }
  Material classify_with_surface(double f, double g) const noexcept;
  Material surface(double f, double g) const noexcept;

  PiecewiseLinear opacity_, red_, green_, blue_;
  PiecewiseLinear scaling_;   // G(|grad f|); empty = none
  PiecewiseLinear rb_alpha_, rb_red_, rb_green_, rb_blue_;
  SurfaceSpec surface_spec_;
  SurfaceCombine combine_;
  ScalingTarget scaling_target_;
  bool tf_associated_ = false;     // the transfer function gives associated colours (AS)
  bool output_associated_ = false;
  bool needs_gradient_ = false;
};

}  // namespace dvrdiff
