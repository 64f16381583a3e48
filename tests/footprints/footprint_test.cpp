// Known answers for the footprint kinds: the closed-form Gaussian footprints against
// numerical quadrature along the line, the lattice normalisation, and the exact
// piecewise-polynomial line integrals of core kernels against their analytic products.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "filters/filters.hpp"
#include "footprints/gaussian.hpp"
#include "footprints/line_integral.hpp"

namespace dvrdiff::footprints {
namespace {

constexpr double kPi = std::numbers::pi;

// Composite Simpson on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n = 4000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

Vec3 along(const Frame& f, const Vec2& q, double t) {
  Vec3 p{};
  for (int a = 0; a < 3; ++a) p[a] = q[0] * f[0][a] + q[1] * f[1][a] + t * f[2][a];
  return p;
}

TEST(Frame, IsOrthonormalAndRightHanded) {
  for (const Vec3 d : {Vec3{0, 0, 1}, Vec3{1, 2, 3}, Vec3{-1, 0.1, 0}}) {
    const Frame f = frame_from_direction(d);
    const Mat3 ffT = detail::multiply(f, detail::transpose(f));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(ffT[i][j], i == j ? 1.0 : 0.0, 1e-14);
    EXPECT_NEAR(detail::determinant(f), 1.0, 1e-14);
  }
}

TEST(Gaussian, TruncatedFootprintIsTheLineIntegral) {
  const Gaussian g{0.7, 2.0};
  const Frame f = frame_from_direction({0.3, -0.5, 0.8});
  for (double r : {0.0, 0.25, 0.7, 1.3, 1.9, 1.99}) {
    const double half = std::sqrt(g.radius * g.radius - r * r);
    // The chord |x| <= R, with the untruncated exponential (at the chord's ends rounding
    // may put |x| just beyond R, where eval is 0).
    auto h = [&](double t) {
      const Vec3 x = along(f, {r * 0.6, r * 0.8}, t);
      return std::exp(-(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / (2 * g.sigma * g.sigma));
    };
    EXPECT_NEAR(g.eval(along(f, {r * 0.6, r * 0.8}, 0.5 * half)), h(0.5 * half), 1e-15);
    const double num = simpson(h, -half, half);
    EXPECT_NEAR(g.footprint(r), num, 1e-12) << "r = " << r;
  }
  EXPECT_EQ(g.footprint(2.0), 0.0);
  EXPECT_EQ(g.footprint(2.5), 0.0);
  EXPECT_EQ(g.eval({2.1, 0, 0}), 0.0);
}

TEST(Gaussian, UntruncatedLimit) {
  const Gaussian g{0.7, 30.0};
  for (double r : {0.0, 0.5, 1.0, 2.0})
    EXPECT_NEAR(g.footprint(r), g.footprint_untruncated(r), 1e-14);
  EXPECT_NEAR(g.footprint(0), std::sqrt(2 * kPi) * 0.7, 1e-14);
  EXPECT_NEAR(g.integral(), g.integral_untruncated(), 1e-12);
}

TEST(Gaussian, IntegralMatchesTheFootprintOverThePlane) {
  for (const Gaussian g : {Gaussian{0.7, 2.0}, Gaussian{0.6, 2.0}, Gaussian{1.0, 1.5}}) {
    const double num = simpson([&](double r) { return 2 * kPi * r * g.footprint(r); }, 0,
                               g.radius, 20000);
    // The footprint behaves like sqrt(R - r) at the edge: Simpson converges as h^1.5 there.
    EXPECT_NEAR(num / g.integral(), 1.0, 1e-5);
  }
}

TEST(Gaussian, SpecGivesSigmaAndRadius) {
  FootprintSpec s;
  s.sigma = 0.6;
  s.radius = 3;
  const Gaussian g = gaussian(s);
  EXPECT_EQ(g.sigma, 0.6);
  EXPECT_EQ(g.radius, 3.0);
}

TEST(Gaussian, LatticeSumOfTheUntruncatedKernel) {
  // Poisson summation: mean (2 pi)^{3/2} s^3, ripple <= 6 exp(-2 pi^2 s^2) = 3.8e-4 at 0.7.
  const Gaussian g{0.7, 30.0};
  const LatticeStats st = lattice_stats(g, 6);
  EXPECT_NEAR(st.mean / g.integral_untruncated(), 1.0, 1e-6);
  EXPECT_LT(st.ripple, 6 * std::exp(-2 * kPi * kPi * 0.49) * 1.01);
  EXPECT_GT(st.ripple, 1e-4);  // the bound is nearly attained at the cell corner
}

TEST(Gaussian, LatticeMeanIsTheIntegral) {
  // The cell average of sum_j h(x - j) is the integral of h over R^3 (exactly, for any R),
  // so integral() is the normaliser in closed form; the n^3 midpoint average approaches it.
  for (const Gaussian g : {Gaussian{0.7, 2.0}, Gaussian{0.6, 2.0}, Gaussian{0.7, 3.0}})
    EXPECT_NEAR(lattice_stats(g, 10).mean / g.integral(), 1.0, 1e-3);
}

TEST(Gaussian, NormalisedKernelReconstructsAConstant) {
  // sigma = 0.7, R = 3 (the recommended default): divided by the lattice mean, a constant
  // field is reproduced within 0.1 % everywhere; R = 2 within 2 % (docs/formulas.md §6.2).
  const struct {
    double sigma, radius, tolerance;
  } cases[] = {{0.7, 3.0, 1e-3}, {0.6, 2.0, 1e-2}, {0.7, 2.0, 2e-2}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const auto& c : cases) {
    const Gaussian g{c.sigma, c.radius};
    const double norm = lattice_stats(g, 8).mean;
    for (int i = 0; i < 200; ++i) {
      const double v = lattice_sum(g, {u(rng), u(rng), u(rng)}) / norm;
      EXPECT_NEAR(v, 1.0, c.tolerance) << "sigma " << c.sigma << " R " << c.radius;
    }
  }
}

TEST(Gaussian, AnisotropicFootprintIsTheProjectedGaussian) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    // C = A A^T + 0.2 I: a random covariance.
    Mat3 a{};
    for (auto& row : a)
      for (auto& x : row) x = u(rng);
    Mat3 c = detail::multiply(a, detail::transpose(a));
    for (int i = 0; i < 3; ++i) c[i][i] += 0.2;
    // Its inverse, for the 3-D Gaussian exp(-x^T C^-1 x / 2).
    const double det = detail::determinant(c);
    Mat3 inv{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
        inv[i][j] = (c[i1][j1] * c[i2][j2] - c[i1][j2] * c[i2][j1]) / det;
      }
    const Frame f = frame_from_direction({u(rng), u(rng), u(rng)});
    const ProjectedGaussian p = project_gaussian(c, f);
    auto h = [&](const Vec3& x) {
      double e = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) e += x[i] * inv[i][j] * x[j];
      return std::exp(-0.5 * e);
    };
    for (const Vec2 q : {Vec2{0, 0}, Vec2{0.4, -0.3}, Vec2{-1.0, 0.7}}) {
      const double num = simpson([&](double t) { return h(along(f, q, t)); }, -30, 30, 20000);
      EXPECT_NEAR(p(q), num, 1e-10 * std::max(1.0, num));
    }
    // Its plane integral is that of the 3-D Gaussian, (2 pi)^{3/2} sqrt(det C).
    EXPECT_NEAR(p.scale * 2 * kPi * std::sqrt(detail::determinant(p.covariance)),
                std::pow(2 * kPi, 1.5) * std::sqrt(det), 1e-10);
  }
}

// ---- line integrals of core kernels ---------------------------------------------------------

TEST(GaussLegendre, ExactForDegree2nMinus1) {
  for (int n = 1; n <= 12; ++n) {
    const GaussLegendre r = gauss_legendre(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += r.weights[i] * std::pow(r.nodes[i], k);
      EXPECT_NEAR(s, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-14) << "n " << n << " k " << k;
    }
  }
}

std::vector<Kernel> interpolating_kernels() {
  return {tent_kernel(), catmull_rom_kernel(), bspline_kernel()};
}

TEST(LineIntegral, AxisAlignedIsTheProductOfTheKernels) {
  for (const Kernel& k : interpolating_kernels()) {
    const LineIntegrator li(k);
    const Frame z{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    const Frame x{{{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}};
    for (double qx : {0.0, 0.3, -0.7, 1.2, 2.5})
      for (double qy : {0.0, 0.45, -1.6}) {
        EXPECT_NEAR(li.footprint(z, {qx, qy}), k.eval(qx) * k.eval(qy), 1e-14) << k.name;
        EXPECT_NEAR(li.footprint(x, {qx, qy}), k.eval(qx) * k.eval(qy), 1e-14) << k.name;
      }
  }
}

TEST(LineIntegral, ObliqueMatchesDenseQuadrature) {
  for (const Kernel& k : interpolating_kernels()) {
    const LineIntegrator li(k);
    const Frame f = frame_from_direction({0.36, 0.48, 0.8});
    for (const Vec2 q : {Vec2{0, 0}, Vec2{0.3, -0.2}, Vec2{-0.9, 1.1}}) {
      const Vec3 o = along(f, q, 0);
      const double num = simpson(
          [&](double t) {
            return k.eval(o[0] + t * f[2][0]) * k.eval(o[1] + t * f[2][1]) *
                   k.eval(o[2] + t * f[2][2]);
          },
          -6, 6, 200000);
      // Simpson across the kernel's kinks: O(h^2) there, h = 6e-5.
      EXPECT_NEAR(li.footprint(f, q), num, 1e-8) << k.name;
    }
  }
}

TEST(LineIntegral, ExactPointsAreEnough) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const Kernel& k : interpolating_kernels()) {
    const LineIntegrator exact(k), more(k, exact_points(k) + 6);
    for (int i = 0; i < 50; ++i) {
      const Frame f = frame_from_direction({u(rng), u(rng), u(rng)});
      const Vec2 q{u(rng), u(rng)};
      EXPECT_NEAR(exact.footprint(f, q), more.footprint(f, q), 1e-15) << k.name;
    }
  }
}

TEST(LineIntegral, IntegratesToOneOverThePlane) {
  // Every interpolating kernel integrates to 1, so the footprint's plane integral is 1.
  for (const Kernel& k : interpolating_kernels()) {
    const LineIntegrator li(k);
    const Frame f = frame_from_direction({0.2, -0.5, 0.9});
    const double reach = std::sqrt(3.0) * k.radius();
    const int n = 240;
    const double h = 2 * reach / n;
    double s = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        s += li.footprint(f, {-reach + (i + 0.5) * h, -reach + (j + 0.5) * h});
    EXPECT_NEAR(s * h * h, 1.0, 2e-4) << k.name;
  }
}

TEST(LineIntegral, ZeroOutsideTheSupport) {
  const LineIntegrator li(catmull_rom_kernel());
  const Frame f = frame_from_direction({0.3, 0.3, 0.9});
  EXPECT_EQ(li.footprint(f, {3.5, 0}), 0.0);
  EXPECT_EQ(li.integrate({2.0, 0, 0}, {0, 0, 1}), 0.0);
  EXPECT_EQ(li.integrate({0, -2.5, 0}, {1, 0, 0}), 0.0);
}

}  // namespace
}  // namespace dvrdiff::footprints
