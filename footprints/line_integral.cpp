#include "footprints/line_integral.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "base/error.hpp"

namespace dvrdiff::footprints {
namespace {

// Breakpoints: at most 3 axes x (pieces + 1) boundaries.
constexpr int kMaxBreaks = 3 * (kMaxKernelPieces + 1);

// (P_n(x), P_{n-1}(x)) by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p1, p0};
}

}  // namespace

GaussLegendre gauss_legendre(int n) {
  if (n < 1 || n > 64) throw Error(ErrorKind::Internal, "gauss_legendre: n must be in 1..64");
  GaussLegendre r;
  r.nodes.resize(static_cast<std::size_t>(n));
  r.weights.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));  // Tricomi's guess
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      const auto [pn, pn1] = legendre(n, x);
      dp = n * (x * pn - pn1) / (x * x - 1);
      const double dx = pn / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    const auto [pn, pn1] = legendre(n, x);  // the derivative at the converged node
    dp = n * (x * pn - pn1) / (x * x - 1);
    r.nodes[static_cast<std::size_t>(i)] = x;
    r.weights[static_cast<std::size_t>(i)] = 2.0 / ((1 - x * x) * dp * dp);
  }
  return r;
}

int exact_points(const Kernel& k) noexcept { return std::max(1, (3 * k.degree + 2) / 2); }

LineIntegrator::LineIntegrator(Kernel kernel, int points)
    : kernel_(std::move(kernel)), rule_(gauss_legendre(points > 0 ? points : exact_points(kernel_))) {}

double LineIntegrator::integrate(const Vec3& o, const Vec3& d) const noexcept {
  const double lo = kernel_.start, hi = kernel_.start + kernel_.pieces;
  // The parameter interval where every coordinate lies in the support [lo, hi].
  double t0 = -INFINITY, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (!(o[a] >= lo && o[a] < hi)) return 0.0;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return 0.0;
  // Every piece-boundary crossing inside (t0, t1).
  double breaks[kMaxBreaks + 2];
  int nb = 0;
  breaks[nb++] = t0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    for (int i = 1; i < kernel_.pieces; ++i) {
      const double t = (lo + i - o[a]) / d[a];
      if (t > t0 && t < t1) breaks[nb++] = t;
    }
  }
  breaks[nb++] = t1;
  std::sort(breaks, breaks + nb);
  double sum = 0.0;
  const int n = points();
  for (int s = 0; s + 1 < nb; ++s) {
    const double half = 0.5 * (breaks[s + 1] - breaks[s]);
    if (!(half > 0)) continue;
    const double mid = 0.5 * (breaks[s + 1] + breaks[s]);
    double part = 0.0;
    for (int g = 0; g < n; ++g) {
      const double t = mid + half * rule_.nodes[static_cast<std::size_t>(g)];
      part += rule_.weights[static_cast<std::size_t>(g)] * kernel_.eval(o[0] + t * d[0]) *
              kernel_.eval(o[1] + t * d[1]) * kernel_.eval(o[2] + t * d[2]);
    }
    sum += half * part;
  }
  return sum;
}

double LineIntegrator::footprint(const Frame& f, const Vec2& q, const Vec3& c) const noexcept {
  const Vec3 o{c[0] + q[0] * f[0][0] + q[1] * f[1][0], c[1] + q[0] * f[0][1] + q[1] * f[1][1],
               c[2] + q[0] * f[0][2] + q[1] * f[1][2]};
  return integrate(o, f[2]);
}

}  // namespace dvrdiff::footprints
