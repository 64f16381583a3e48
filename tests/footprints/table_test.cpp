// Footprint tables: exact at their nodes, zero outside the radius, and linear interpolation
// errors falling as O(h^2) where the tabulated function is smooth. The truncated Gaussian
// footprint behaves like sqrt(R^2 - r^2) at the edge, so there its max error falls only as
// O(h^{1/2}) per halving of h (ratio sqrt 2): a measured property documented in
// docs/footprints.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "footprints/gaussian.hpp"
#include "footprints/table.hpp"

namespace dvrdiff::footprints {
namespace {

TEST(RadialTable, ExactAtNodesAndZeroOutside) {
  const Gaussian g{0.7, 2.0};
  const RadialTable t([&](double r) { return g.footprint(r); }, g.radius, 64);
  EXPECT_EQ(t.size(), 64);
  for (int i = 0; i < 63; ++i) {
    const double r2 = i * 4.0 / 63;
    EXPECT_NEAR(t.lookup_r2(r2), g.footprint_r2(r2), 1e-14);
  }
  EXPECT_EQ(t.lookup(2.0), 0.0);
  EXPECT_EQ(t.lookup(5.0), 0.0);
  EXPECT_NEAR(t.lookup_r2(std::nextafter(4.0, 0.0)), 0.0, 1e-12);  // reads no further
  EXPECT_NEAR(t({0.3, 0.4}), g.footprint(0.5), 1e-3);
}

TEST(RadialTable, ErrorFallsAsHSquaredForASmoothFootprint) {
  // The untruncated footprint is smooth in r^2: halving the node spacing divides the max
  // and RMS error by ~4.
  const Gaussian g{0.7, 2.0};
  auto f = [&](double r) { return g.footprint_untruncated(r); };
  TableError prev{};
  for (int size : {33, 65, 129, 257, 513}) {
    const RadialTable t(f, g.radius, size);
    const TableError e = table_error(t, f, 20000);
    if (size > 33) {
      EXPECT_GE(prev.max / e.max, 3.0) << size;
      EXPECT_LE(prev.max / e.max, 5.0) << size;
      EXPECT_GE(prev.rms / e.rms, 3.0) << size;
      EXPECT_LE(prev.rms / e.rms, 5.0) << size;
    }
    prev = e;
  }
  // The default table (256 entries) of the default kernel: max error 3.2e-5 of the peak.
  const RadialTable t(f, g.radius, 256);
  EXPECT_LT(table_error(t, f, 20000).max / f(0), 4e-5);
}

TEST(RadialTable, TruncatedFootprintConvergesSlowlyAtTheEdge) {
  const Gaussian g{0.7, 2.0};
  auto f = [&](double r) { return g.footprint(r); };
  TableError prev{};
  double prev_inner = 0;
  for (int size : {65, 129, 257, 513}) {
    const RadialTable t(f, g.radius, size);
    const TableError e = table_error(t, f, 40000);
    double inner = 0;  // the max error for r <= 0.9 R, where the footprint is smooth
    for (int i = 0; i < 20000; ++i) {
      const double r = 0.9 * g.radius * (i + 0.41) / 20000;
      inner = std::max(inner, std::fabs(t.lookup(r) - f(r)));
    }
    EXPECT_GT(e.max_at, 0.9 * g.radius);  // the largest error sits at the edge
    if (size > 65) {
      EXPECT_NEAR(prev.max / e.max, std::sqrt(2.0), 0.25) << size;
      EXPECT_GE(prev_inner / inner, 3.0) << size;
      EXPECT_LE(prev_inner / inner, 5.0) << size;
    }
    prev = e;
    prev_inner = inner;
  }
  // The default table's max error, relative to the peak: a few 1e-3 at the rim.
  const RadialTable t(f, g.radius, 256);
  EXPECT_LT(table_error(t, f, 40000).max / f(0), 5e-3);
}

TEST(Table2D, ExactAtNodesBilinearBetween) {
  const Gaussian g{0.7, 2.0};
  auto f = [&](const Vec2& q) { return g.footprint_untruncated(std::hypot(q[0], q[1])); };
  const Table2D t(f, 2.0, 41);
  for (int j = 0; j < 41; j += 5)
    for (int i = 0; i < 41; i += 7) {
      const Vec2 q{-2.0 + i * 0.1, -2.0 + j * 0.1};
      EXPECT_NEAR(t(q), f(q), 1e-13);
    }
  EXPECT_EQ(t({2.01, 0}), 0.0);
  EXPECT_EQ(t({0, -2.5}), 0.0);
  // Bilinear interpolation reproduces a bilinear function exactly.
  auto bl = [](const Vec2& q) { return 1 + 2 * q[0] - q[1] + 0.5 * q[0] * q[1]; };
  const Table2D b(bl, 2.0, 9);
  EXPECT_NEAR(table_error(b, bl, 97).max, 0.0, 1e-13);
}

TEST(Table2D, ErrorFallsAsHSquared) {
  const Gaussian g{0.7, 2.0};
  auto f = [&](const Vec2& q) { return g.footprint_untruncated(std::hypot(q[0], q[1])); };
  TableError prev{};
  for (int size : {17, 33, 65, 129}) {
    const TableError e = table_error(Table2D(f, 2.0, size), f, 400);
    if (size > 17) {
      EXPECT_GE(prev.max / e.max, 3.0) << size;
      EXPECT_LE(prev.max / e.max, 5.0) << size;
    }
    prev = e;
  }
}

}  // namespace
}  // namespace dvrdiff::footprints
