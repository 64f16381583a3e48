#include "pipeline/classify.hpp"

#include <algorithm>
#include <cmath>

namespace dvrdiff {

PiecewiseLinear::PiecewiseLinear(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {}

bool PiecewiseLinear::zero_on(double lo, double hi) const noexcept {
  if (x_.empty()) return true;
  if ((*this)(lo) != 0.0 || (*this)(hi) != 0.0) return false;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (x_[i] >= lo && x_[i] <= hi && y_[i] != 0.0) return false;
  return true;
}

PiecewiseLinear piecewise_linear(const std::vector<std::array<double, 2>>& pts) {
  std::vector<double> x, y;
  for (const auto& p : pts) {
    x.push_back(p[0]);
    y.push_back(p[1]);
  }
  return {x, y};
}

PiecewiseLinear piecewise_linear(const std::vector<std::array<double, 4>>& pts, int c) {
  std::vector<double> x, y;
  for (const auto& p : pts) {
    x.push_back(p[0]);
    y.push_back(p[static_cast<std::size_t>(c)]);
  }
  return {x, y};
}

namespace {

struct Rgb {
  double r, g, b;
};

}  // namespace

Classifier::Classifier(const Spec& spec)
    : opacity_(piecewise_linear(spec.classification.opacity)),
      red_(piecewise_linear(spec.classification.color, 1)),
      green_(piecewise_linear(spec.classification.color, 2)),
      blue_(piecewise_linear(spec.classification.color, 3)),
      scaling_(piecewise_linear(spec.classification.gradient_scaling)),
      surface_spec_(spec.classification.surface),
      combine_(spec.classification.combine),
      scaling_target_(spec.classification.gradient_scaling_target),
      tf_associated_(spec.classification.color_domain == ColorDomain::Associative) {
  const SurfaceType type = surface_spec_.type;
  if (type == SurfaceType::RegionBoundary) {
    std::vector<double> x, a, r, g, b;
    for (const auto& rb : surface_spec_.boundaries) {
      x.push_back(rb.value);
      a.push_back(rb.opacity);
      r.push_back(rb.color[0]);
      g.push_back(rb.color[1]);
      b.push_back(rb.color[2]);
    }
    // Outside [f_v1, f_vN] a region boundary surface is transparent: pad with zeros one
    // ulp outside, so f_v1 and f_vN themselves keep their opacities.
    if (!x.empty()) {
      x.insert(x.begin(), std::nextafter(x.front(), -INFINITY));
      x.push_back(std::nextafter(x.back(), INFINITY));
      for (auto* v : {&a, &r, &g, &b}) {
        v->insert(v->begin(), 0.0);
        v->push_back(0.0);
      }
    }
    rb_alpha_ = {x, a};
    rb_red_ = {x, r};
    rb_green_ = {x, g};
    rb_blue_ = {x, b};
  }
  output_associated_ = tf_associated_ && type == SurfaceType::None;
  needs_gradient_ = type == SurfaceType::IsoValue || type == SurfaceType::RegionBoundary ||
                    (type != SurfaceType::None && !scaling_.empty());
}

// Unassociated surface colour and opacity (before the scaling table).
Material Classifier::surface(double f, double g) const noexcept {
  const SurfaceSpec& s = surface_spec_;
  Material m;
  switch (s.type) {
    case SurfaceType::None: break;
    case SurfaceType::Binary:
      if (f >= s.range[0] && f <= s.range[1])
        m = {float(s.color[0]), float(s.color[1]), float(s.color[2]), float(s.opacity)};
      break;
    case SurfaceType::IsoValue: {
      // Levoy's iso-value contour; several contours combine as 1 - prod(1 - alpha_n).
      double transparency = 1.0;
      for (const IsoContour& c : s.contours) {
        // r |grad f| may underflow to 0 for a tiny r or a denormal |grad f|: that is the
        // zero-gradient case too (else the contour itself would be 0 / 0).
        const double distance = std::fabs(c.value - f);
        const double width = c.thickness * g;
        double a = 0.0;
        if (width == 0.0) {
          a = distance == 0.0 ? c.opacity : 0.0;
        } else if (distance <= width) {
          a = c.opacity * (1.0 - distance / width);
        }
        transparency *= 1.0 - a;
      }
      m = {float(s.color[0]), float(s.color[1]), float(s.color[2]), float(1.0 - transparency)};
      break;
    }
    case SurfaceType::RegionBoundary: {
      // Without a scaling table Levoy's raw |grad f| multiplies the ramp (clamped below); a
      // transparent region stays transparent where |grad f| overflowed (not 0 * inf).
      const double ramp = rb_alpha_(f);
      m = {float(rb_red_(f)), float(rb_green_(f)), float(rb_blue_(f)),
           float(scaling_.empty() && ramp != 0.0 ? ramp * g : ramp)};
      break;
    }
  }
  return m;
}

Material Classifier::classify_with_surface(double f, double g) const noexcept {
  // A NaN sample (a NaN voxel, or an interpolation that weights an infinite voxel by 0 or
  // mixes +inf and -inf) is transparent; a NaN gradient magnitude counts as zero.
  if (std::isnan(f)) return {};
  if (std::isnan(g)) g = 0.0;
  Material tf = transfer(f);
  Rgb color{tf.r, tf.g, tf.b};
  double alpha = tf.a;
  bool associated = tf_associated_;
  if (surface_spec_.type != SurfaceType::None) {
    Material s = surface(f, g);
    double sa = s.a;
    Rgb sc{s.r, s.g, s.b};
    if (!scaling_.empty()) {
      const double k = scaling_(g);
      sa *= k;
      if (scaling_target_ == ScalingTarget::OpacityAndColor) sc = {sc.r * k, sc.g * k, sc.b * k};
    }
    sa = sa > 0.0 ? std::min(sa, 1.0) : 0.0;  // a NaN is 0, as std::clamp would not make it
    if (combine_ == SurfaceCombine::Replace) {
      color = sc;
      alpha = sa;
      associated = false;
    } else {
      if (associated) {  // the transfer function's unassociated colour
        const double inv = alpha > 0 ? 1.0 / alpha : 0.0;
        color = {color.r * inv, color.g * inv, color.b * inv};
        associated = false;
      }
      color = {color.r * sc.r, color.g * sc.g, color.b * sc.b};
      alpha *= sa;
    }
  }
  DVRDIFF_DCHECK(associated == output_associated_);
  (void)associated;
  return {float(color.r), float(color.g), float(color.b), float(alpha)};
}

bool Classifier::colorless_on(double lo, double hi) const noexcept {
  return surface_spec_.type == SurfaceType::None && red_.zero_on(lo, hi) &&
         green_.zero_on(lo, hi) && blue_.zero_on(lo, hi);
}

bool Classifier::transparent_on(double lo, double hi) const noexcept {
  const bool tf_clear = opacity_.zero_on(lo, hi);
  const SurfaceSpec& s = surface_spec_;
  bool surface_clear = false;
  switch (s.type) {
    case SurfaceType::None: return tf_clear;
    case SurfaceType::Binary: surface_clear = s.opacity == 0 || hi < s.range[0] || lo > s.range[1]; break;
    case SurfaceType::IsoValue:
      surface_clear = std::all_of(s.contours.begin(), s.contours.end(),
                                  [](const IsoContour& c) { return c.opacity == 0; });
      break;
    case SurfaceType::RegionBoundary: surface_clear = rb_alpha_.zero_on(lo, hi); break;
  }
  if (!scaling_.empty() && scaling_.zero_on(0.0, INFINITY)) surface_clear = true;
  return combine_ == SurfaceCombine::Replace ? surface_clear : (surface_clear || tf_clear);
}

}  // namespace dvrdiff
