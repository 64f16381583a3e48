#include "render/advice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/classify.hpp"
#include "core/error.hpp"

namespace dvrdiff {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

PiecewiseLinear opacity_function(const ClassificationSpec& c) {
  std::vector<double> x, y;
  for (const auto& p : c.opacity) x.push_back(p[0]), y.push_back(p[1]);
  return {x, y};
}

PiecewiseLinear color_function(const ClassificationSpec& c, int channel) {
  std::vector<double> x, y;
  for (const auto& p : c.color) x.push_back(p[0]), y.push_back(p[std::size_t(channel)]);
  return {x, y};
}

// Whether the classification can give a sample of value f a non-zero opacity, by value
// alone (binary and region-boundary surfaces; iso-value surfaces are counted by cells).
std::function<bool(double)> visible_by_value(const ClassificationSpec& c) {
  const PiecewiseLinear tf = opacity_function(c);
  const SurfaceSpec& s = c.surface;
  const bool multiply = c.combine == SurfaceCombine::Multiply;
  switch (s.type) {
    case SurfaceType::None: return [tf](double f) { return tf(f) > 0; };
    case SurfaceType::Binary:
      return [tf, s, multiply](double f) {
        return s.opacity > 0 && f >= s.range[0] && f <= s.range[1] && (!multiply || tf(f) > 0);
      };
    case SurfaceType::RegionBoundary: {
      double lo = INFINITY, hi = -INFINITY;
      bool any = false;
      for (const RegionBoundary& b : s.boundaries) {
        lo = std::min(lo, b.value), hi = std::max(hi, b.value);
        any = any || b.opacity > 0;
      }
      return [tf, lo, hi, any, multiply](double f) { return any && f >= lo && f <= hi && (!multiply || tf(f) > 0); };
    }
    case SurfaceType::IsoValue: break;
  }
  return {};
}

}  // namespace

std::string ValueSummary::describe() const {
  return "range " + num(min) + " .. " + num(max) + ", p1 " + num(p1) + ", p50 " + num(p50) + ", p99 " + num(p99);
}

ValueSummary summarize_values(const Volume& volume) {
  std::vector<float> v;
  v.reserve(volume.values().size());
  for (float x : volume.values())
    if (std::isfinite(x)) v.push_back(x);
  ValueSummary s;
  s.finite = v.size();
  if (v.empty()) return s;
  auto quantile = [&](double q) {
    const auto k = std::size_t(q * double(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return double(v[k]);
  };
  s.p1 = quantile(0.01);
  s.p50 = quantile(0.5);
  s.p99 = quantile(0.99);
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo, s.max = *hi;
  return s;
}

std::vector<Advice> advise(const Spec& spec) {
  std::vector<Advice> out;
  const ClassificationSpec& c = spec.classification;
  if (c.color_domain == ColorDomain::Associative && spec.optical_model == OpticalModel::EmissionAbsorption &&
      !c.color.empty() && !c.opacity.empty()) {
    // Both are piecewise linear: colour minus opacity is largest at one of their points.
    const PiecewiseLinear alpha = opacity_function(c);
    const PiecewiseLinear rgb[3] = {color_function(c, 1), color_function(c, 2), color_function(c, 3)};
    double worst = 0, at = 0, colour = 0, opacity = 0;
    auto check = [&](double v, double col, double a) {
      if (col - a > worst) worst = col - a, at = v, colour = col, opacity = a;
    };
    for (const auto& p : c.color)
      for (int k = 1; k < 4; ++k) check(p[0], p[std::size_t(k)], alpha(p[0]));
    for (const auto& p : c.opacity)
      for (const auto& f : rgb) check(p[0], f(p[0]), p[1]);
    if (worst > 1e-9)
      out.push_back({"classification.color",
                     "an associated (AS) colour " + num(colour) + " above its opacity " + num(opacity) + " at value " +
                         num(at) +
                         ": AS colours are opacity-weighted, so this medium emits more than it absorbs and pixel "
                         "colours can pass 1. If the colour map is not opacity-weighted, set "
                         "classification.color_domain=NAS"});
  }
  return out;
}

std::vector<Advice> advise(const Spec& spec, const Volume& volume, const ValueSummary& values) {
  std::vector<Advice> out = advise(spec);
  const ClassificationSpec& c = spec.classification;
  if (values.finite == 0 || spec.optical_model == OpticalModel::Mip) return out;
  std::size_t visible = 0, total = 0;
  std::string what, key = "classification.opacity";
  if (c.surface.type == SurfaceType::IsoValue) {
    // Samples next to a crossing of a contour value (a contour of non-zero opacity).
    key = "classification.surface.contours";
    what = "no cell of the volume crosses an iso-value contour of non-zero opacity";
    std::vector<double> levels;
    const PiecewiseLinear tf = opacity_function(c);
    for (const IsoContour& k : c.surface.contours)
      if (k.opacity > 0 && (c.combine == SurfaceCombine::Replace || tf(k.value) > 0)) levels.push_back(k.value);
    const auto& d = volume.dims();
    const auto values_of = volume.values();
    const std::int64_t stride[3] = {1, d[0], d[0] * d[1]};
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i) {
          const std::int64_t n = i + d[0] * (j + d[1] * k);
          const double f = values_of[std::size_t(n)];
          if (!std::isfinite(f)) continue;
          ++total;
          const std::int64_t at[3] = {i, j, k};
          bool near = false;
          for (int a = 0; a < 3 && !near; ++a) {
            if (at[a] + 1 >= d[std::size_t(a)]) continue;
            const double g = values_of[std::size_t(n + stride[a])];
            const double lo = std::min(f, g), hi = std::max(f, g);
            for (double v : levels) near = near || (v >= lo && v <= hi);
          }
          visible += near;
        }
  } else {
    const auto visible_at = visible_by_value(c);
    if (c.surface.type != SurfaceType::None) key = "classification.surface";
    what = std::string(c.surface.type == SurfaceType::None ? "the transfer function's opacity is 0"
                                                           : "the surface's opacity is 0") +
           " at every sample of the volume";
    float last = NAN;
    bool last_visible = false;
    for (float f : volume.values()) {
      if (!std::isfinite(f)) continue;
      ++total;
      if (!(f == last)) last = f, last_visible = visible_at(f);
      visible += last_visible;
    }
  }
  const std::string fix = "; --fit-tf percentiles maps the classification's values onto p1 .. p99";
  if (visible == 0)
    out.push_back({key, what + " (" + values.describe() + ")" + fix});
  else if (double(visible) < 1e-3 * double(total))
    out.push_back({key, "only " + std::to_string(visible) + " of " + std::to_string(total) + " samples (" +
                            num(100.0 * double(visible) / double(total)) +
                            " %) can be visible (" + values.describe() + ")" + fix});
  return out;
}

FitMode parse_fit_mode(const std::string& text, const std::string& option) {
  if (text == "range") return FitMode::Range;
  if (text == "percentiles") return FitMode::Percentiles;
  throw Error(ErrorKind::Usage, option + " " + text +
                                    " (expected range: the volume's min .. max, or percentiles: its p1 .. p99)");
}

std::string fit_transfer_function(Spec& spec, const ValueSummary& values, FitMode mode) {
  ClassificationSpec& c = spec.classification;
  std::vector<double*> points;
  for (auto& p : c.opacity) points.push_back(&p[0]);
  for (auto& p : c.color) points.push_back(&p[0]);
  SurfaceSpec& s = c.surface;
  switch (s.type) {
    case SurfaceType::None: break;
    case SurfaceType::Binary: points.push_back(&s.range[0]), points.push_back(&s.range[1]); break;
    case SurfaceType::IsoValue:
      for (auto& k : s.contours) points.push_back(&k.value);
      break;
    case SurfaceType::RegionBoundary:
      for (auto& b : s.boundaries) points.push_back(&b.value);
      break;
  }
  double a = INFINITY, b = -INFINITY;
  for (const double* p : points) a = std::min(a, *p), b = std::max(b, *p);
  if (!(b > a))
    throw Error(ErrorKind::Spec, "classification: every transfer-function and surface value is " + num(a) +
                                     " (expected two or more values for --fit-tf to map)");
  const double lo = mode == FitMode::Range ? values.min : values.p1;
  const double hi = mode == FitMode::Range ? values.max : values.p99;
  const std::string target = mode == FitMode::Range ? "min .. max" : "p1 .. p99";
  if (values.finite == 0 || !(hi > lo))
    throw Error(ErrorKind::Input, "--fit-tf: the volume's " + target + " is one value (" + values.describe() +
                                      "): nothing to map onto");
  const double k = (hi - lo) / (b - a);
  for (double* p : points) *p = lo + (*p - a) * k;
  for (auto& p : c.gradient_scaling) p[0] *= k;  // magnitudes scale with the values
  return "classification values " + num(a) + " .. " + num(b) + " mapped onto " + num(lo) + " .. " + num(hi) +
         " (the volume's " + target + ")";
}

}  // namespace dvrdiff
