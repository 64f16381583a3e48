// The lane arithmetic (base/lane_math_impl.hpp): one_minus_exp against the C library's
// expm1, and the same bits in every lane count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "base/lane_math.hpp"
#include "base/lane_math_impl.hpp"

namespace dvrdiff {
namespace {

std::int64_t ulps(double a, double b) {
  std::int64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x > y ? x - y : y - x;
}

std::vector<double> arguments() {
  std::vector<double> out;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> decade(-300, 2.9), linear(-50, 0);
  for (int i = 0; i < 200000; ++i) out.push_back(i % 5 == 0 ? linear(rng) : -std::pow(10.0, decade(rng)));
  // Where the reduction switches (k = 0 to k = -1 at -ln 2 / 2) and the ends of the range.
  for (double x : {-0.34657359027997264, -0.3465735902799727, -0.6931471805599453, -1e-320, -4.9e-324, -37.0,
                   -38.0, -707.9, -708.0, -708.1, -745.2, -1e300})
    out.push_back(x);
  return out;
}

TEST(LaneMath, OneMinusExpIsWithinTwoUlpOfExpm1) {
  std::int64_t worst = 0;
  std::size_t exact = 0;
  const std::vector<double> xs = arguments();
  for (double x : xs) {
    const double got = one_minus_exp(x), want = -std::expm1(x);
    ASSERT_GE(got, 0.0) << x;
    ASSERT_LE(got, 1.0) << x;
    const std::int64_t u = ulps(got, want);
    EXPECT_LE(u, 2) << x << ": " << got << " against " << want;
    worst = std::max(worst, u);
    exact += u == 0;
  }
  EXPECT_GT(double(exact), 0.9 * double(xs.size()));  // most agree to the bit
  EXPECT_LE(worst, 2);
}

TEST(LaneMath, OneMinusExpAtTheEdges) {
  EXPECT_EQ(one_minus_exp(0.0), 0.0);
  EXPECT_EQ(one_minus_exp(-0.0), 0.0);
  EXPECT_EQ(one_minus_exp(1.0), 0.0);  // positive arguments are taken as 0
  EXPECT_EQ(one_minus_exp(-800.0), 1.0);
  EXPECT_EQ(one_minus_exp(-std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_TRUE(std::isnan(one_minus_exp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(one_minus_exp(-1e-300), 1e-300);  // small arguments keep their relative accuracy
  // Monotone: a larger |x| never gives less.
  double last = 0;
  for (double x = 0; x > -40; x -= 1.0 / 64) {
    const double v = one_minus_exp(x);
    EXPECT_GE(v, last) << x;
    last = v;
  }
}

template <int W>
void expect_lanes_match_scalar(const std::vector<double>& xs) {
  for (std::size_t i = 0; i + W <= xs.size(); i += W) {
    lanes::D<W> v;
    for (int k = 0; k < W; ++k) v[k] = xs[i + std::size_t(k)];
    const lanes::D<W> r = lanes::one_minus_exp<W>(v);
    for (int k = 0; k < W; ++k) {
      const double s = one_minus_exp(xs[i + std::size_t(k)]);
      ASSERT_EQ(std::memcmp(&s, &r[k], sizeof s), 0) << W << " lanes, x = " << xs[i + std::size_t(k)];
    }
  }
}

TEST(LaneMath, EveryLaneCountGivesTheScalarBits) {
  std::vector<double> xs = arguments();
  xs.push_back(std::numeric_limits<double>::quiet_NaN());
  xs.push_back(0.5);
  while (xs.size() % 8) xs.push_back(-1.0);
  expect_lanes_match_scalar<2>(xs);
  expect_lanes_match_scalar<4>(xs);
  expect_lanes_match_scalar<8>(xs);
}

TEST(LaneMath, TruncateIsTheIntegerConversion) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) {
    lanes::D<2> v;
    v[0] = i % 3 == 0 ? u(rng) / 1e6 : u(rng);
    v[1] = std::round(u(rng)) + (i % 2 ? 0.5 : 0.0);
    const lanes::D<2> t = lanes::truncate<2>(v);
    const lanes::M<2> n = lanes::integer_bits<2>(t);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(t[k], double(static_cast<long long>(v[k]))) << v[k];
      EXPECT_EQ(n[k], static_cast<long long>(v[k])) << v[k];
    }
  }
}

}  // namespace
}  // namespace dvrdiff
