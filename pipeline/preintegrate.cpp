#include "pipeline/preintegrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvrdiff {
namespace {

// 8-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 15.
constexpr double kNodes[8] = {0.019855071751231856, 0.10166676129318664, 0.2372337950418355,
                              0.4082826787521751,   0.5917173212478249,  0.7627662049581645,
                              0.8983332387068134,   0.9801449282487681};
constexpr double kWeights[8] = {0.05061426814518813, 0.11119051722668724, 0.15685332293894363,
                                0.18134189168918100, 0.18134189168918100, 0.15685332293894363,
                                0.11119051722668724, 0.05061426814518813};
constexpr int kMaxSubPieces = 64;

// h(a) = -log(1 - a) (power) or a (exponential): the extinction times u.
double extinction(double a, bool power) noexcept {
  return power ? -std::log1p(-std::min(a, 1.0)) : a;
}

// The mean of h over [x, y] when the opacity is linear: (H(y) - H(x)) / (y - x) with
// H(a) = (1 - a) log(1 - a) + a for power; the two-term Taylor form about the midpoint when
// y - x is too small for the difference quotient.
double mean_extinction(double x, double y, bool power) noexcept {
  if (!power) return 0.5 * (x + y);
  if (x >= 1.0 && y >= 1.0) return std::numeric_limits<double>::infinity();
  const double d = y - x;
  if (std::fabs(d) > 1e-6) {
    auto H = [](double a) { return a >= 1.0 ? 1.0 : (1.0 - a) * std::log1p(-a) + a; };
    return (H(y) - H(x)) / d;
  }
  const double m = 0.5 * (x + y);
  return -std::log1p(-m) + d * d / (24.0 * (1.0 - m) * (1.0 - m));
}

}  // namespace

// One linear piece of an interval: opacity and colour linear in lambda along `length`.
struct PreIntegrator::Piece {
  double length;
  double a0, a1;          // opacity at the ends
  double c0[3], c1[3];    // colour at the ends (associated when associated_)
};

PreIntegrator::PreIntegrator(const Spec& spec, double unit_length) {
  const ClassificationSpec& c = spec.classification;
  std::vector<double> x, a, r, g, b;
  for (const auto& p : c.opacity) {
    x.push_back(p[0]);
    a.push_back(p[1]);
  }
  opacity_ = {x, a};
  breaks_ = x;
  x.clear();
  for (const auto& p : c.color) {
    x.push_back(p[0]);
    r.push_back(p[1]);
    g.push_back(p[2]);
    b.push_back(p[3]);
  }
  red_ = {x, r};
  green_ = {x, g};
  blue_ = {x, b};
  breaks_.insert(breaks_.end(), x.begin(), x.end());
  std::sort(breaks_.begin(), breaks_.end());
  breaks_.erase(std::unique(breaks_.begin(), breaks_.end()), breaks_.end());
  power_ = spec.color_lighting.opacity_correction != OpacityCorrection::Exponential;
  associated_ = spec.classification.color_domain == ColorDomain::Associative;
  inverse_unit_ = 1.0 / (spec.color_lighting.correction_unit * unit_length);
}

double PreIntegrator::optical_depth(double a0, double a1, double length) const noexcept {
  if (!(length > 0)) return 0.0;
  return length * inverse_unit_ *
         mean_extinction(std::clamp(a0, 0.0, 1.0), std::clamp(a1, 0.0, 1.0), power_);
}

// Composites one piece into (optical depth so far, rgb), front to back. Unassociated colours C use
// integration by parts, C~ = C_f - C_b T(l) + (C_b - C_f)/l * int_0^l T; associated colours S
// (C = S / alpha) integrate S tau / alpha * T directly. The piece is cut into sub-pieces (at
// most 64), each integrated with 8-point Gauss-Legendre.
void PreIntegrator::integrate_piece(const Piece& p, double& depth, double rgb[3]) const noexcept {
  const double total = optical_depth(p.a0, p.a1, p.length);
  // Sub-pieces of optical depth <= 1 and, under the power law, of an opacity range at most
  // half the distance to 1 (-log(1 - a) is singular there, which limits the quadrature).
  double pieces = std::isfinite(total) ? total : kMaxSubPieces;
  if (power_) pieces = std::max(pieces, std::fabs(p.a1 - p.a0) / (0.5 * std::max(1.0 - std::max(p.a0, p.a1), 1e-3)));
  const int m = std::clamp(int(std::ceil(pieces)), 1, kMaxSubPieces);
  const double h = p.length / m;
  auto alpha_at = [&](double lambda) { return p.a0 + (p.a1 - p.a0) * (lambda / p.length); };
  auto depth_to = [&](double lambda) { return lambda > 0 ? optical_depth(p.a0, alpha_at(lambda), lambda) : 0.0; };
  double integral_t = 0.0;        // int_0^l T (unassociated)
  double emitted[3] = {0, 0, 0};  // int S tau / alpha T (associated)
  for (int j = 0; j < m; ++j)
    for (int q = 0; q < 8; ++q) {
      const double lambda = (j + kNodes[q]) * h;
      const double t = std::exp(-depth_to(lambda));
      if (t == 0.0) continue;
      const double w = kWeights[q] * h;
      if (!associated_) {
        integral_t += w * t;
        continue;
      }
      const double a = std::clamp(alpha_at(lambda), 0.0, 1.0);
      const double ratio = a > 1e-8 ? extinction(a, power_) / a : (power_ ? 1.0 + 0.5 * a : 1.0);
      const double u = lambda / p.length;
      for (int k = 0; k < 3; ++k) emitted[k] += w * t * ratio * inverse_unit_ * (p.c0[k] + (p.c1[k] - p.c0[k]) * u);
    }
  const double t_end = std::exp(-total), transmittance = std::exp(-depth);
  for (int k = 0; k < 3; ++k) {
    const double c = associated_ ? emitted[k]
                                 : p.c0[k] - p.c1[k] * t_end + (p.c1[k] - p.c0[k]) / p.length * integral_t;
    rgb[k] += transmittance * c;
  }
  depth += total;
}

Contribution PreIntegrator::operator()(double front, double back, double length) const noexcept {
  Contribution out;
  if (!(length > 0) || !std::isfinite(front) || !std::isfinite(back)) return out;
  out.alpha_raw = std::clamp(opacity_(front), 0.0, 1.0);
  double depth = 0.0, rgb[3] = {0, 0, 0};
  // One piece [u0, u1] of the interval (u in [0, 1] from the front). The transfer function is
  // linear inside it; read it at 1/4 and 3/4 (never at a step) and extend to the ends.
  auto piece = [&](double u0, double u1) {
    if (!(u1 > u0) || std::isinf(depth)) return;
    const double s0 = front + (back - front) * u0, s1 = front + (back - front) * u1;
    const double q1 = s0 + 0.25 * (s1 - s0), q3 = s0 + 0.75 * (s1 - s0);
    auto ends = [&](const PiecewiseLinear& f, double& e0, double& e1) {
      const double f1 = f(q1), f3 = f(q3);
      e0 = f1 - 0.5 * (f3 - f1);
      e1 = f3 + 0.5 * (f3 - f1);
    };
    Piece p{};
    p.length = (u1 - u0) * length;
    ends(opacity_, p.a0, p.a1);
    ends(red_, p.c0[0], p.c1[0]);
    ends(green_, p.c0[1], p.c1[1]);
    ends(blue_, p.c0[2], p.c1[2]);
    integrate_piece(p, depth, rgb);
  };
  // Split at the breakpoints strictly inside (lo, hi), in the order the ray meets them.
  const double lo = std::min(front, back), hi = std::max(front, back);
  const auto first = std::upper_bound(breaks_.begin(), breaks_.end(), lo);
  const auto last = std::lower_bound(breaks_.begin(), breaks_.end(), hi);
  double u0 = 0.0;
  if (back >= front) {
    for (auto it = first; it < last; ++it) {
      const double u1 = (*it - front) / (back - front);
      piece(u0, u1);
      u0 = u1;
    }
  } else {
    for (auto it = last; it > first; --it) {
      const double u1 = (*(it - 1) - front) / (back - front);
      piece(u0, u1);
      u0 = u1;
    }
  }
  piece(u0, 1.0);
  out.r = rgb[0];
  out.g = rgb[1];
  out.b = rgb[2];
  out.alpha = -std::expm1(-depth);
  return out;
}

}  // namespace dvrdiff
