#include "footprints/gaussian.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dvrdiff::footprints {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalised(const Vec3& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

}  // namespace

Frame frame_from_direction(const Vec3& direction) {
  const Vec3 d = normalised(direction);
  // The axis least aligned with d seeds u.
  int a = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(d[i]) < std::fabs(d[a])) a = i;
  Vec3 e{0, 0, 0};
  e[a] = 1;
  const Vec3 v = normalised(cross(d, e));
  const Vec3 u = cross(v, d);
  return {u, v, d};
}

double Gaussian::eval_r2(double r2) const noexcept {
  if (r2 > radius * radius) return 0.0;
  return std::exp(-r2 / (2 * sigma * sigma));
}

double Gaussian::footprint_r2(double r2) const noexcept {
  const double R2 = radius * radius;
  if (!(r2 < R2)) return 0.0;
  const double s = sigma;
  return std::exp(-r2 / (2 * s * s)) * std::sqrt(2 * kPi) * s *
         std::erf(std::sqrt(R2 - r2) / (std::numbers::sqrt2 * s));
}

double Gaussian::footprint(double r) const noexcept { return footprint_r2(r * r); }

double Gaussian::footprint_untruncated(double r) const noexcept {
  return std::sqrt(2 * kPi) * sigma * std::exp(-r * r / (2 * sigma * sigma));
}

double Gaussian::integral_untruncated() const noexcept {
  return std::pow(2 * kPi, 1.5) * sigma * sigma * sigma;
}

double Gaussian::integral() const noexcept {
  const double a = radius / sigma;
  return integral_untruncated() *
         (std::erf(a / std::numbers::sqrt2) - std::sqrt(2 / kPi) * a * std::exp(-a * a / 2));
}

Gaussian gaussian(const FootprintSpec& spec) { return Gaussian{spec.sigma, spec.radius}; }

double lattice_sum(const Gaussian& g, const Vec3& x) noexcept {
  // Lattice points within the radius; the untruncated tail beyond 8 sigma is below 1e-14.
  const double reach = std::min(g.radius, 8 * g.sigma);
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::ceil(x[a] - reach));
    hi[a] = static_cast<int>(std::floor(x[a] + reach));
  }
  double s = 0.0;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) s += g.eval({x[0] - i, x[1] - j, x[2] - k});
  return s;
}

LatticeStats lattice_stats(const Gaussian& g, int n) {
  double sum = 0, lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double s = lattice_sum(g, {(i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n});
        sum += s;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
  LatticeStats st;
  st.mean = sum / (double(n) * n * n);
  st.ripple = std::max(hi / st.mean - 1, 1 - lo / st.mean);
  return st;
}

double ProjectedGaussian::operator()(const Vec2& q) const noexcept {
  const double det = detail::determinant(covariance);
  // q^T V^{-1} q with V^{-1} = [c -b; -b a] / det.
  const double e = (covariance[1][1] * q[0] * q[0] - 2 * covariance[0][1] * q[0] * q[1] +
                    covariance[0][0] * q[1] * q[1]) / det;
  return scale * std::exp(-0.5 * e);
}

ProjectedGaussian project_gaussian(const Mat3& covariance, const Frame& frame) {
  const Mat3 c = detail::multiply(detail::multiply(frame, covariance), detail::transpose(frame));
  ProjectedGaussian p;
  p.covariance = {{{c[0][0], c[0][1]}, {c[1][0], c[1][1]}}};
  p.scale = std::sqrt(2 * kPi * detail::determinant(c) / detail::determinant(p.covariance));
  return p;
}

}  // namespace dvrdiff::footprints
