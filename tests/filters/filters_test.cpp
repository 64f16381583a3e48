// Property tests over every kernel of filters/filters.hpp: sum rules, polynomial reproduction
// to the documented degree (and no further), symmetry, continuity at the piece joints, the
// exact weights and Nyquist responses of docs/formulas.md §2.3, aliases and the spec mapping.
#include "filters/filters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace dvrdiff {
namespace {

struct Dca {
  int d, c, a;
};

std::vector<Dca> all_tmf() {
  std::vector<Dca> out;
  for (int d = -1; d <= 2; ++d)
    for (int c = -1; c <= 3; ++c)
      for (int a = 1; a <= 4; ++a) out.push_back({d, c, a});
  return out;
}

// Evaluation points in [-1, 1]: integers, half-integers, quarters and random ones.
std::vector<double> sample_points() {
  std::vector<double> xs = {-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.3, 0.5, 0.75, 1.0};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 60; ++i) xs.push_back(u(rng));
  return xs;
}

// sum_j f(j) k(x - j) over the samples x can see, via the fast weight routine.
double convolve(const Kernel& k, double x, const std::function<double(double)>& f,
                double* abs_sum = nullptr) {
  double w[kMaxKernelPieces];
  const int j0 = k.weights(x, w);
  double s = 0.0, as = 0.0;
  for (int m = 0; m < k.pieces; ++m) {
    s += w[m] * f(j0 + m);
    as += std::fabs(w[m] * f(j0 + m));
  }
  if (abs_sum) *abs_sum = as;
  return s;
}

// d^D/dx^D of x^m (D = -1 counts as 0).
double monomial_derivative(int m, int d, double x) {
  d = std::max(d, 0);
  if (d > m) return 0.0;
  double c = 1.0;
  for (int i = 0; i < d; ++i) c *= m - i;
  return c * std::pow(x, m - d);
}

// Largest m <= 8 such that the kernel reproduces the D-th derivative of x^0..x^m at every
// sample point (-1 if not even constants).
int measured_exact_degree(const Kernel& k) {
  const std::vector<double> xs = sample_points();
  for (int m = 0; m <= 8; ++m) {
    for (double x : xs) {
      double as = 0.0;
      const double got = convolve(k, x, [m](double j) { return std::pow(j, m); }, &as);
      const double want = monomial_derivative(m, k.derivative, x);
      if (std::fabs(got - want) > 1e-10 * std::max(1.0, as)) return m - 1;
    }
  }
  return 8;
}

// The e-th derivative of piece i at local t, from the stored coefficients.
double piece_derivative(const Kernel& k, int i, int e, double t) {
  if (i < 0 || i >= k.pieces) return 0.0;
  double r = 0.0;
  for (int p = k.degree; p >= e; --p) {
    double f = 1.0;
    for (int q = 0; q < e; ++q) f *= p - q;
    r = r * t + f * k.coefficient(i, p);
  }
  return r;
}

// Largest k such that derivatives 0..k agree on both sides of every joint, including the
// ends of the support (where the outside is 0); -1 when the kernel itself jumps.
int measured_continuity(const Kernel& k) {
  double scale = 0.0;
  for (double c : k.coefficients) scale = std::max(scale, std::fabs(c));
  for (int e = 0; e <= kMaxKernelCoefficients; ++e) {
    double fact = 1.0;
    for (int q = 2; q <= e; ++q) fact *= q;
    for (int i = 0; i <= k.pieces; ++i) {
      const double left = piece_derivative(k, i - 1, e, 1.0);
      const double right = piece_derivative(k, i, e, 0.0);
      if (std::fabs(left - right) > 1e-9 * scale * fact * 8) return e - 1;
    }
  }
  return kMaxKernelCoefficients;
}

TEST(KernelTmf, TableRowsMatchTheirRequest) {
  for (const Dca& r : all_tmf()) {
    const TmfInfo& info = tmf_info(r.d, r.c, r.a);
    EXPECT_EQ(info.d, r.d);
    EXPECT_EQ(info.c, r.c);
    EXPECT_EQ(info.a, r.a);
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    EXPECT_EQ(k.name, info.name);
    EXPECT_EQ(k.teem, info.name);
    EXPECT_EQ(k.derivative, r.d);
    EXPECT_EQ(k.pieces, 2 * info.radius) << k.name;
    EXPECT_EQ(k.start, -info.radius) << k.name;
    EXPECT_EQ(k.radius(), info.radius) << k.name;
    EXPECT_LE(k.degree, info.degree) << k.name;
    EXPECT_EQ(k.even, info.even) << k.name;
  }
  EXPECT_STREQ(tmf_info(1, 1, 4).alias, "TMF_d1_c1_4ef -> TMF_d1_c0_4ef with a=-1./6");
  EXPECT_STREQ(tmf_info(1, 1, 4).teem_function, "TMF_d1_c1_4ef");
}

TEST(KernelTmf, SumRules) {
  for (const Dca& r : all_tmf()) {
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    for (double x : sample_points()) {
      const double s0 = convolve(k, x, [](double) { return 1.0; });
      const double s1 = convolve(k, x, [](double j) { return j; });
      const double s2 = convolve(k, x, [](double j) { return j * j; });
      if (r.d <= 0) {
        EXPECT_NEAR(s0, 1.0, 1e-12) << k.name << " x=" << x;
      } else if (r.d == 1) {
        EXPECT_NEAR(s0, 0.0, 1e-12) << k.name << " x=" << x;
        EXPECT_NEAR(s1, 1.0, 1e-12) << k.name << " x=" << x;
      } else {
        EXPECT_NEAR(s0, 0.0, 1e-11) << k.name << " x=" << x;
        EXPECT_NEAR(s1, 0.0, 1e-11) << k.name << " x=" << x;
        EXPECT_NEAR(s2, 2.0, 1e-10) << k.name << " x=" << x;
      }
    }
  }
}

// Each kernel reproduces the D-th derivative of polynomials exactly up to the degree that
// scripts/tmf_kernels.json records (A - 1 + D, or more for aliases), and not beyond.
TEST(KernelTmf, PolynomialReproductionToDocumentedDegree) {
  for (const Dca& r : all_tmf()) {
    const TmfInfo& info = tmf_info(r.d, r.c, r.a);
    EXPECT_GE(info.exact_degree, r.a - 1 + std::max(r.d, 0)) << info.name;
    EXPECT_EQ(measured_exact_degree(tmf_kernel(r.d, r.c, r.a)), info.exact_degree)
        << info.name;
    if (info.free_parameter) {  // the free parameter keeps the EF order
      EXPECT_EQ(measured_exact_degree(tmf_kernel(r.d, r.c, r.a, 0.3)), info.exact_degree)
          << info.name << ",0.3";
    }
  }
}

TEST(KernelTmf, Symmetry) {
  for (const Dca& r : all_tmf()) {
    for (double p : {0.0, 0.3}) {
      const Kernel k = tmf_kernel(r.d, r.c, r.a, p);
      const double sign = k.even ? 1.0 : -1.0;
      for (double x : sample_points()) {
        if (x == std::floor(x)) continue;  // jumps are half-open, not symmetric
        for (double y : {x, x + 1.0, x + 2.0, x - 2.0, x + 3.2}) {
          EXPECT_NEAR(k.eval(-y), sign * k.eval(y), 1e-12 * (1 + std::fabs(k.eval(y))))
              << k.name << " x=" << y;
        }
      }
    }
  }
}

TEST(KernelTmf, ContinuityAtPieceJoints) {
  for (const Dca& r : all_tmf()) {
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    EXPECT_EQ(measured_continuity(k), tmf_info(r.d, r.c, r.a).continuity) << k.name;
    EXPECT_GE(measured_continuity(k), r.c) << k.name;  // Moller's C is a lower bound
  }
  // The free parameters' special values (docs/formulas.md §2.4).
  EXPECT_EQ(measured_continuity(tmf_kernel(-1, -1, 3, 0.3)), -1);
  EXPECT_EQ(measured_continuity(tmf_kernel(1, -1, 2, 0.3)), -1);
  EXPECT_EQ(measured_continuity(tmf_kernel(1, 0, 3, 0.0)), 0);
  EXPECT_EQ(measured_continuity(tmf_kernel(1, 0, 3, -1.0 / 12)), 1);
  EXPECT_EQ(measured_continuity(tmf_kernel(1, 0, 4, 0.0)), 0);
  EXPECT_EQ(measured_continuity(tmf_kernel(1, 0, 4, -1.0 / 6)), 1);
  EXPECT_EQ(measured_continuity(tmf_kernel(2, -1, 3, -10.0)), 0);
  EXPECT_EQ(measured_continuity(tmf_kernel(2, 1, 4, -38.0)), 2);
  // Value continuity seen through eval() as well, for the continuous kernels.
  for (const Dca& r : all_tmf()) {
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    if (tmf_info(r.d, r.c, r.a).continuity < 0) continue;
    for (int j = -4; j <= 4; ++j)
      EXPECT_NEAR(k.eval(j - 1e-12), k.eval(j), 1e-8) << k.name << " joint " << j;
  }
}

TEST(KernelTmf, InterpolatingKernelsAreOneAtZeroAndZeroAtTheOtherSamples) {
  for (const Dca& r : all_tmf()) {
    if (r.d > 0) continue;
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    bool interpolates = std::fabs(k.eval(0.0) - 1.0) < 1e-12;
    for (int j = 1; j <= 4; ++j)
      interpolates = interpolates && std::fabs(k.eval(j)) < 1e-12 && std::fabs(k.eval(-j)) < 1e-12;
    EXPECT_EQ(interpolates, tmf_info(r.d, r.c, r.a).interpolating) << k.name;
  }
}

TEST(KernelTmf, ZeroOutsideSupportAndHalfOpenPieces) {
  for (const Dca& r : all_tmf()) {
    const Kernel k = tmf_kernel(r.d, r.c, r.a);
    const double R = k.radius();
    EXPECT_EQ(k.eval(R), 0.0) << k.name;
    EXPECT_EQ(k.eval(R + 0.01), 0.0) << k.name;
    EXPECT_EQ(k.eval(-R - 0.01), 0.0) << k.name;
    EXPECT_EQ(k.eval(1e9), 0.0) << k.name;
  }
  // tmf:n,n,1 is 1/2 on [-1, 1): 1/2 at -1, 0 at +1 (docs/formulas.md §2.1).
  const Kernel box = tmf_kernel(-1, -1, 1);
  EXPECT_EQ(box.eval(-1.0), 0.5);
  EXPECT_EQ(box.eval(1.0), 0.0);
  // tmf:1,n,1: -1 on [0, 1), +1 on [-1, 0); at x in [j, j+1) it is f(j+1) - f(j).
  const Kernel fd = tmf_kernel(1, -1, 1);
  EXPECT_EQ(fd.eval(0.0), -1.0);
  EXPECT_EQ(fd.eval(-1.0), 1.0);
  EXPECT_EQ(fd.eval(1.0), 0.0);
}

TEST(KernelTmf, WeightsAgreeWithEval) {
  std::vector<Kernel> ks = {nearest_kernel(), interdiff_kernel(), centdiff_kernel(1.0)};
  for (const Dca& r : all_tmf()) ks.push_back(tmf_kernel(r.d, r.c, r.a, 0.3));
  for (const Kernel& k : ks) {
    for (double x : {-3.7, -0.5, 0.0, 0.3, 0.5, 0.999, 2.25, 10.5, 117.125}) {
      double w[kMaxKernelPieces];
      const int j0 = k.weights(x, w);
      for (int m = 0; m < k.pieces; ++m)
        EXPECT_NEAR(w[m], k.eval(x - (j0 + m)), 1e-12 * (1 + std::fabs(w[m])))
            << k.name << " x=" << x;
      // No sample outside [j0, j0 + pieces) sees x.
      EXPECT_EQ(k.eval(x - (j0 - 1)), 0.0) << k.name << " x=" << x;
      EXPECT_EQ(k.eval(x - (j0 + k.pieces)), 0.0) << k.name << " x=" << x;
    }
  }
}

// docs/formulas.md §2.3: exact weights w_j = k(0.3 - j).
void expect_weights(const Kernel& k, int j0, const std::vector<double>& want) {
  double w[kMaxKernelPieces];
  ASSERT_EQ(k.weights(0.3, w), j0) << k.name;
  ASSERT_EQ(static_cast<std::size_t>(k.pieces), want.size()) << k.name;
  for (std::size_t m = 0; m < want.size(); ++m)
    EXPECT_NEAR(w[m], want[m], 1e-15) << k.name << " w" << j0 + static_cast<int>(m);
}

TEST(KernelTmf, SelfCheckWeightsAtPointThree) {
  expect_weights(tent_kernel(), 0, {0.7, 0.3});
  expect_weights(bspline_kernel(), -1, {343.0 / 6000, 3541.0 / 6000, 2089.0 / 6000, 9.0 / 2000});
  expect_weights(catmull_rom_kernel(), -1, {-0.0735, 0.8155, 0.2895, -0.0315});
  expect_weights(tmf_kernel(1, 0, 2), -1, {-0.35, -0.15, 0.35, 0.15});
  expect_weights(tmf_kernel(1, 1, 4), -2,
                 {637.0 / 12000, -3641.0 / 12000, -1191.0 / 2000, 5257.0 / 6000,
                  -211.0 / 12000, -51.0 / 4000});
  expect_weights(tmf_kernel(1, -1, 1), 0, {-1.0, 1.0});
}

// docs/formulas.md §2.3: sum_j (-1)^j k(x - j), which predicts [KWP] Sec. 7.3.
double nyquist(const Kernel& k, double x) {
  return convolve(k, x, [](double j) { return std::fmod(std::fabs(j), 2.0) == 0 ? 1.0 : -1.0; });
}

TEST(KernelTmf, NyquistResponses) {
  struct Row {
    Kernel k;
    double r0, r14, r12;
  };
  const Row rows[] = {
      {tmf_kernel(1, 0, 2), 0, 0, 0},
      {centdiff_kernel(0.5), 0, 0, 0},
      {tmf_kernel(1, -1, 1), -2, -2, -2},
      {interdiff_kernel(), 0, -1, -2},
      {tmf_kernel(1, 1, 2), 0, -0.75, -1},
      {tmf_kernel(1, 1, 4), 0, -1, -4.0 / 3},
  };
  for (const Row& r : rows) {
    EXPECT_NEAR(nyquist(r.k, 0.0), r.r0, 1e-14) << r.k.name;
    EXPECT_NEAR(nyquist(r.k, 0.25), r.r14, 1e-14) << r.k.name;
    EXPECT_NEAR(nyquist(r.k, 0.5), r.r12, 1e-14) << r.k.name;
  }
}

double max_difference(const Kernel& a, const Kernel& b) {
  double d = 0.0;
  for (double x = -5.0; x <= 5.0; x += 1.0 / 64) d = std::max(d, std::fabs(a.eval(x) - b.eval(x)));
  for (double x : sample_points()) d = std::max(d, std::fabs(a.eval(2 * x) - b.eval(2 * x)));
  return d;
}

TEST(KernelTmf, AliasesWithFixedParameters) {
  EXPECT_LT(max_difference(tmf_kernel(1, 1, 4), tmf_kernel(1, 0, 4, -1.0 / 6)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(1, 1, 3), tmf_kernel(1, 0, 3, -1.0 / 12)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(1, 0, 1), tmf_kernel(1, -1, 2, 0.0)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(0, 1, 4), tmf_kernel(-1, 1, 4, 1.0 / 12)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(-1, 2, 4), tmf_kernel(-1, 1, 4, 1.0 / 36)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(2, 0, 3), tmf_kernel(2, -1, 3, -10.0)), 1e-13);
  EXPECT_LT(max_difference(tmf_kernel(2, 2, 4), tmf_kernel(2, 1, 4, -38.0)), 1e-13);
  EXPECT_LT(max_difference(tmf_kernel(1, -1, 4, 0.3), tmf_kernel(1, 0, 4, 0.3)), 1e-14);
  EXPECT_LT(max_difference(tmf_kernel(0, 0, 1), tmf_kernel(0, 0, 2)), 1e-15);
  EXPECT_LT(max_difference(tmf_kernel(0, 1, 2), tmf_kernel(0, 1, 3)), 1e-15);
  // The parameter changes only the free-parameter kernels, and their names.
  EXPECT_GT(max_difference(tmf_kernel(1, 0, 4, 0.3), tmf_kernel(1, 0, 4)), 0.1);
  EXPECT_EQ(tmf_kernel(1, 0, 4, 0.3).name, "tmf:1,0,4,0.3");
  EXPECT_EQ(tmf_kernel(1, 1, 4, 0.3).name, "tmf:1,1,4");
  EXPECT_EQ(max_difference(tmf_kernel(1, 1, 4, 0.3), tmf_kernel(1, 1, 4)), 0.0);
  EXPECT_EQ(tmf_kernel(-1, 2, 2).name, "tmf:n,2,2");
}

TEST(KernelTmf, OutOfRangeRequestsThrowSpecErrors) {
  auto message = [](int d, int c, int a, double p = 0.0) -> std::string {
    try {
      tmf_kernel(d, c, a, p);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Spec);
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message(1, 4, 2), "tmf:1,4,2: continuity 4 is out of range (expected -1..3)");
  EXPECT_EQ(message(3, 1, 2), "tmf:3,1,2: derivative order 3 is out of range (expected -1..2)");
  EXPECT_EQ(message(0, -2, 2), "tmf:0,-2,2: continuity -2 is out of range (expected -1..3)");
  EXPECT_EQ(message(-1, 0, 0), "tmf:n,0,0: EF order 0 is out of range (expected 1..4)");
  EXPECT_EQ(message(1, 1, 5), "tmf:1,1,5: EF order 5 is out of range (expected 1..4)");
  EXPECT_EQ(message(1, 0, 4, NAN), "tmf:1,0,4: parameter nan is not finite");
  EXPECT_THROW(tmf_info(0, 0, 0), Error);
}

TEST(KernelNamed, Definitions) {
  const Kernel box = nearest_kernel();
  EXPECT_EQ(box.radius(), 0.5);
  EXPECT_EQ(box.eval(-0.5), 1.0);
  EXPECT_EQ(box.eval(0.49), 1.0);
  EXPECT_EQ(box.eval(0.5), 0.0);
  double w[kMaxKernelPieces];
  EXPECT_EQ(box.weights(2.5, w), 3);  // round half up
  EXPECT_EQ(box.weights(2.49, w), 2);
  EXPECT_EQ(w[0], 1.0);

  EXPECT_EQ(max_difference(tent_kernel(), tmf_kernel(0, 0, 2)), 0.0);
  EXPECT_EQ(max_difference(catmull_rom_kernel(), tmf_kernel(0, 1, 3)), 0.0);
  EXPECT_EQ(max_difference(bspline_kernel(), tmf_kernel(-1, 2, 2)), 0.0);
  EXPECT_EQ(tent_kernel().teem, "tmf:0,0,2");
  EXPECT_EQ(catmull_rom_kernel().name, "catmull-rom");
  // The B-spline is (2 - |x|)^3 / 6 on [1, 2).
  for (double x : {1.0, 1.3, 1.75}) EXPECT_NEAR(bspline_kernel().eval(x), std::pow(2 - x, 3) / 6, 1e-15);

  // InterDiff, docs/formulas.md §3.2.
  const Kernel id = interdiff_kernel();
  EXPECT_EQ(id.radius(), 1.5);
  for (double x : {-1.4, -1.0, -0.6, -0.5, -0.2, 0.0, 0.2, 0.5, 0.7, 1.0, 1.49}) {
    const double ax = std::fabs(x);
    const double want = ax <= 0.5 ? -2 * x : (x > 0 ? 1 : -1) * (ax - 1.5);
    EXPECT_NEAR(id.eval(x), want, 1e-15) << x;
    EXPECT_NEAR(id.eval(x), tent_kernel().eval(x + 0.5) - tent_kernel().eval(x - 0.5), 1e-15);
  }
  EXPECT_EQ(measured_continuity(id), 0);
  EXPECT_EQ(measured_exact_degree(id), 2);

  // CENTDIFF with scale s is 2s * tmf:1,0,2; s = 1/2 is tmf:1,0,2 exactly.
  EXPECT_EQ(max_difference(centdiff_kernel(0.5), tmf_kernel(1, 0, 2)), 0.0);
  EXPECT_EQ(centdiff_kernel(0.5).teem, "tmf:1,0,2");
  EXPECT_EQ(centdiff_kernel(1.0).teem, "");
  for (double x : sample_points())
    EXPECT_NEAR(centdiff_kernel(1.0).eval(2 * x), 2 * tmf_kernel(1, 0, 2).eval(2 * x), 1e-15);
}

TEST(KernelNamed, ShiftedDifferences) {
  const Kernel tent = tent_kernel();
  EXPECT_LT(max_difference(shifted_difference(tent, 1.0, 0.5, "cd"), tmf_kernel(1, 0, 2)), 1e-15);
  EXPECT_LT(max_difference(shifted_difference(tent, 1.0, 1.0, "cd"), centdiff_kernel(1.0)), 1e-15);
  EXPECT_LT(max_difference(shifted_difference(tent, 0.5, 1.0, "id"), interdiff_kernel()), 1e-15);
  // Half-step differences of the box are the forward difference tmf:1,n,1.
  EXPECT_LT(max_difference(shifted_difference(nearest_kernel(), 0.5, 1.0, "fd"),
                           tmf_kernel(1, -1, 1)),
            1e-15);
  // Central differences of Catmull-Rom: odd, radius 3, still exact for quadratics.
  const Kernel cdcr = shifted_difference(catmull_rom_kernel(), 1.0, 0.5, "cd/cr");
  EXPECT_EQ(cdcr.radius(), 3.0);
  EXPECT_FALSE(cdcr.even);
  EXPECT_EQ(cdcr.derivative, 1);
  EXPECT_EQ(measured_exact_degree(cdcr), 2);
  EXPECT_EQ(measured_continuity(cdcr), 1);
  EXPECT_THROW(shifted_difference(tent, 0.3, 1.0, "bad"), Error);
}

TEST(KernelSpec, ReconstructionKernels) {
  FilterSpec f;
  f.kind = FilterKind::Nearest;
  EXPECT_EQ(reconstruction_kernel(f).name, "nearest");
  f.kind = FilterKind::Trilinear;
  EXPECT_EQ(reconstruction_kernel(f).name, "tent");
  f.kind = FilterKind::CatmullRom;
  EXPECT_EQ(reconstruction_kernel(f).name, "catmull-rom");
  f.kind = FilterKind::BSpline;
  EXPECT_EQ(reconstruction_kernel(f).name, "bspline");
  f.kind = FilterKind::Tmf;
  f.continuity = 3;
  f.ef = 4;
  f.interpolating = true;
  EXPECT_EQ(reconstruction_kernel(f).name, "tmf:0,3,4");
  f.interpolating = false;
  f.continuity = 1;
  f.parameter = 0.25;
  EXPECT_EQ(reconstruction_kernel(f).name, "tmf:n,1,4,0.25");
  EXPECT_EQ(reconstruction_kernel(f).derivative, -1);
  f.continuity = 5;
  EXPECT_THROW(reconstruction_kernel(f), Error);
}

TEST(KernelSpec, DerivativeKernels) {
  GradientSpec g;
  g.method = GradientMethod::CentralDifference;
  g.centdiff_scale = 0.5;
  EXPECT_EQ(max_difference(derivative_kernel(g), tmf_kernel(1, 0, 2)), 0.0);
  EXPECT_LT(max_difference(derivative_kernel(g, tent_kernel()), derivative_kernel(g)), 1e-15);
  g.centdiff_scale = 1.0;
  EXPECT_LT(max_difference(derivative_kernel(g, tent_kernel()), derivative_kernel(g)), 1e-15);
  EXPECT_EQ(derivative_kernel(g).name, "centdiff:1");
  g.method = GradientMethod::IntermediateDifference;
  EXPECT_EQ(derivative_kernel(g).name, "interdiff");
  EXPECT_LT(max_difference(derivative_kernel(g, tent_kernel()), interdiff_kernel()), 1e-15);
  g.method = GradientMethod::Filter;
  g.continuity = 1;
  g.ef = 4;
  EXPECT_EQ(derivative_kernel(g).name, "tmf:1,1,4");
  EXPECT_EQ(derivative_kernel(g, catmull_rom_kernel()).name, "tmf:1,1,4");
  g.continuity = 0;
  g.parameter = -1.0 / 6;
  EXPECT_LT(max_difference(derivative_kernel(g), tmf_kernel(1, 1, 4)), 1e-15);
  g.ef = 0;
  EXPECT_THROW(derivative_kernel(g), Error);
}

}  // namespace
}  // namespace dvrdiff
