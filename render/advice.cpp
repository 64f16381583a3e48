#include "render/advice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/classify.hpp"
#include "base/error.hpp"

namespace dvrdiff {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string ValueSummary::describe() const {
  return "range " + num(min) + " .. " + num(max) + ", p1 " + num(p1) + ", p50 " + num(p50) + ", p99 " + num(p99);
}

ValueSummary summarize_values(const Volume& volume) {
  std::vector<float> v;
  v.reserve(static_cast<std::size_t>(volume.sample_count()));
  volume.visit([&](auto samples) {
    for (const auto s : samples)
      if (const float x = static_cast<float>(s); std::isfinite(x)) v.push_back(x);
  });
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
    const PiecewiseLinear alpha = piecewise_linear(c.opacity);
    const PiecewiseLinear rgb[3] = {piecewise_linear(c.color, 1), piecewise_linear(c.color, 2),
                                    piecewise_linear(c.color, 3)};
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

std::vector<Advice> advise(const Spec& spec, const Volume& volume) {
  std::vector<Advice> out = advise(spec);
  const ClassificationSpec& c = spec.classification;
  if (spec.optical_model == OpticalModel::Mip) return out;
  // The count stops once it reaches 0.1 % of all samples (the finite ones are at most all).
  const double enough = 1e-3 * double(volume.sample_count());
  std::size_t visible = 0, total = 0;
  std::string what, key = "classification.opacity";
  if (c.surface.type == SurfaceType::IsoValue) {
    // Samples next to a crossing of a contour value (a contour of non-zero opacity).
    key = "classification.surface.contours";
    what = "no cell of the volume crosses an iso-value contour of non-zero opacity";
    std::vector<double> levels;
    const PiecewiseLinear tf = piecewise_linear(c.opacity);
    for (const IsoContour& k : c.surface.contours)
      if (k.opacity > 0 && (c.combine == SurfaceCombine::Replace || tf(k.value) > 0)) levels.push_back(k.value);
    const auto& d = volume.dims();
    const std::int64_t stride[3] = {1, d[0], d[0] * d[1]};
    for (std::int64_t n = 0; n < volume.sample_count() && double(visible) < enough; ++n) {
      const double f = volume.value(std::size_t(n));
      if (!std::isfinite(f)) continue;
      ++total;
      const std::int64_t at[3] = {n % d[0], (n / d[0]) % d[1], n / (d[0] * d[1])};
      bool near = false;
      for (int a = 0; a < 3 && !near; ++a) {
        if (at[a] + 1 >= d[std::size_t(a)]) continue;
        const double g = volume.value(std::size_t(n + stride[a]));
        const double lo = std::min(f, g), hi = std::max(f, g);
        for (double v : levels) near = near || (v >= lo && v <= hi);
      }
      visible += near;
    }
  } else {
    // The classifier's own rule for values that nothing can make visible.
    const Classifier classifier(spec);
    if (c.surface.type != SurfaceType::None) key = "classification.surface";
    what = std::string(c.surface.type == SurfaceType::None ? "the transfer function's opacity is 0"
                                                           : "the surface's opacity is 0") +
           " at every sample of the volume";
    float last = NAN;
    bool last_visible = false;
    for (std::int64_t n = 0; n < volume.sample_count(); ++n) {
      const float f = volume.value(std::size_t(n));
      if (double(visible) >= enough) break;
      if (!std::isfinite(f)) continue;
      ++total;
      if (!(f == last)) last = f, last_visible = !classifier.transparent_on(f, f);
      visible += last_visible;
    }
  }
  if (total == 0 || double(visible) >= 1e-3 * double(total)) return out;
  const std::string data = summarize_values(volume).describe();
  const std::string fix = "; --fit-tf percentiles maps the classification's values onto p1 .. p99";
  if (visible == 0)
    out.push_back({key, what + " (" + data + ")" + fix});
  else
    out.push_back({key, "only " + std::to_string(visible) + " of " + std::to_string(total) + " samples (" +
                            num(100.0 * double(visible) / double(total)) + " %) can be visible (" + data + ")" + fix});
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
