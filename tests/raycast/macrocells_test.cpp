// Macrocell geometry and value ranges against brute-force reconstruction at random points.
#include "raycast/macrocells.hpp"

#include <gtest/gtest.h>

#include <random>

#include "base/error.hpp"
#include "tests/raycast/test_kernels.hpp"

namespace dvrdiff::raycast {
namespace {

using testing::bspline;
using testing::catmull_rom;
using testing::reconstruct;
using testing::tent;
using testing::trilinear_float;

Volume random_volume(std::mt19937_64& rng, Dims dims, float lo = 0.0f, float hi = 255.0f) {
  std::uniform_real_distribution<float> value(lo, hi);
  std::vector<float> values(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  for (float& v : values) v = value(rng);
  return Volume(dims, std::move(values));
}

Dims random_dims(std::mt19937_64& rng, std::int64_t max = 20) {
  std::uniform_int_distribution<std::int64_t> n(1, max);
  return {n(rng), n(rng), n(rng)};
}

// A random point of the closed box; a third of the coordinates snap to a face.
Vec3 random_point(std::mt19937_64& rng, const Box& b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const double r = u(rng);
    p[a] = r < 1.0 / 6 ? b.lo[a] : r < 1.0 / 3 ? b.hi[a] : b.lo[a] + u(rng) * (b.hi[a] - b.lo[a]);
  }
  return p;
}

TEST(Macrocells, GeometryCellModel) {
  std::mt19937_64 rng(1);
  const Volume v = random_volume(rng, {17, 9, 1});
  const MacrocellGrid g = build_macrocells(v, {.size = 8, .kernel_zero_at_radius = true});
  EXPECT_EQ(g.count, (Dims{2, 1, 1}));
  EXPECT_EQ(g.cell_count(), 2u);
  EXPECT_EQ(g.box(0, 0, 0), (Box{{0, 0, 0}, {8, 8, 0}}));
  EXPECT_EQ(g.box(1, 0, 0), (Box{{8, 0, 0}, {16, 8, 0}}));
  EXPECT_EQ(g.domain(), (Box{{0, 0, 0}, {16, 8, 0}}));
  const GridWindow w = g.window(1, 0, 0);  // trilinear: exactly the cells' corners
  EXPECT_EQ(w.lo, (std::array<std::int64_t, 3>{8, 0, 0}));
  EXPECT_EQ(w.hi, (std::array<std::int64_t, 3>{16, 8, 0}));
  // Not known to vanish at R: one more point on each side.
  const MacrocellGrid c = build_macrocells(v, {.size = 8});
  EXPECT_EQ(c.window(1, 0, 0).lo, (std::array<std::int64_t, 3>{7, -1, -1}));
  EXPECT_EQ(c.window(1, 0, 0).hi, (std::array<std::int64_t, 3>{17, 9, 1}));
}

TEST(Macrocells, GeometryVoxelModelAndWindows) {
  std::mt19937_64 rng(2);
  const Volume v = random_volume(rng, {20, 5, 3});
  const MacrocellGrid g = build_macrocells(v, {.size = 8,
                                               .kernel_radius = 2.0,
                                               .kernel_zero_at_radius = true,
                                               .data_location = DataLocation::Voxel});
  EXPECT_EQ(g.count, (Dims{3, 1, 1}));
  EXPECT_EQ(g.box(0, 0, 0), (Box{{-0.5, -0.5, -0.5}, {8, 4.5, 2.5}}));
  EXPECT_EQ(g.box(2, 0, 0), (Box{{16, -0.5, -0.5}, {19.5, 4.5, 2.5}}));
  EXPECT_EQ(g.domain(), (Box{{-0.5, -0.5, -0.5}, {19.5, 4.5, 2.5}}));
  const GridWindow w = g.window(2, 0, 0);  // |x - j| < 2 for x in [16, 19.5]
  EXPECT_EQ(w.lo[0], 15);
  EXPECT_EQ(w.hi[0], 21);
  EXPECT_EQ(w.lo[1], -2);
  // Nearest (R = 1/2): the points rounding to the box.
  // A box kernel reads points exactly R away too: x = 19.5 reads sample 20 (outside).
  const MacrocellGrid n = build_macrocells(v, {.size = 8,
                                               .kernel_radius = 0.5,
                                               .kernel_zero_at_radius = false,
                                               .data_location = DataLocation::Voxel});
  EXPECT_EQ(n.window(0, 0, 0).lo[0], -1);
  EXPECT_EQ(n.window(0, 0, 0).hi[0], 8);
  EXPECT_EQ(n.window(1, 0, 0).lo[0], 8);
  EXPECT_EQ(n.window(2, 0, 0).hi[0], 20);
}

TEST(Macrocells, RejectsBadOptions) {
  std::mt19937_64 rng(3);
  const Volume v = random_volume(rng, {4, 4, 4});
  EXPECT_THROW(build_macrocells(v, {.size = 0}), Error);
  EXPECT_THROW(build_macrocells(v, {.kernel_radius = 0.0}), Error);
  EXPECT_THROW(build_macrocells(v, {.overshoot = -1.0}), Error);
  const MacrocellGrid g = build_macrocells(v, {});
  EXPECT_THROW(occupancy_from_opacity(g, std::vector<float>(3, 0.0f)), Error);
  EXPECT_THROW(kernel_overshoot([](double x) { return 2.0 * tent(x); }, 1.0), Error);
}

// For random volumes, macrocell sizes, models and boundaries: trilinear (double and float)
// and nearest values at random points of every macrocell lie in [lo, hi].
TEST(Macrocells, TrilinearAndNearestStayInRange) {
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 60; ++trial) {
    const Volume v = random_volume(rng, random_dims(rng), -50.0f, 300.0f);
    const auto location = trial % 2 ? DataLocation::Voxel : DataLocation::Cell;
    const auto boundary = (trial / 2) % 2 ? Boundary::Zero : Boundary::Clamp;
    const int s = size(rng);
    const MacrocellGrid tri = build_macrocells(v, {.size = s,
                                                   .kernel_radius = 1.0,
                                                   .kernel_zero_at_radius = true,
                                                   .data_location = location,
                                                   .boundary = boundary});
    const MacrocellGrid near = build_macrocells(v, {.size = s,
                                                    .kernel_radius = 0.5,
                                                    .kernel_zero_at_radius = false,
                                                    .data_location = location,
                                                    .boundary = boundary});
    for (std::int64_t k = 0; k < tri.count[2]; ++k)
      for (std::int64_t j = 0; j < tri.count[1]; ++j)
        for (std::int64_t i = 0; i < tri.count[0]; ++i) {
          const std::size_t m = tri.index(i, j, k);
          for (int n = 0; n < 40; ++n) {
            const Vec3 p = random_point(rng, tri.box(i, j, k));
            const double exact = reconstruct(v, boundary, tent, 1.0, p[0], p[1], p[2]);
            const float fast = trilinear_float(v, boundary, p[0], p[1], p[2]);
            ASSERT_GE(exact, tri.lo[m]) << "trial " << trial << " macrocell " << m;
            ASSERT_LE(exact, tri.hi[m]) << "trial " << trial << " macrocell " << m;
            ASSERT_GE(fast, tri.lo[m]);
            ASSERT_LE(fast, tri.hi[m]);
            // Nearest with the half-open convention: the sample at floor(x + 1/2).
            const float nearest = v.at(static_cast<std::int64_t>(std::floor(p[0] + 0.5)),
                                       static_cast<std::int64_t>(std::floor(p[1] + 0.5)),
                                       static_cast<std::int64_t>(std::floor(p[2] + 0.5)), boundary);
            ASSERT_GE(nearest, near.lo[m]);
            ASSERT_LE(nearest, near.hi[m]);
          }
        }
  }
}

TEST(Macrocells, KernelOvershoot) {
  const double cr = kernel_overshoot(catmull_rom, 2.0);
  EXPECT_GE(cr, (1.25 * 1.25 * 1.25 - 1.0) / 2.0);
  EXPECT_LE(cr, (1.25 * 1.25 * 1.25 - 1.0) / 2.0 + 1e-3);
  EXPECT_LE(kernel_overshoot(bspline, 2.0), 1e-3);
  EXPECT_LE(kernel_overshoot(tent, 1.0), 1e-3);
}

TEST(Macrocells, CatmullRomStaysInWidenedRange) {
  std::mt19937_64 rng(5);
  const double overshoot = kernel_overshoot(catmull_rom, 2.0);
  for (int trial = 0; trial < 30; ++trial) {
    const Volume v = random_volume(rng, random_dims(rng, 14));
    const auto location = trial % 2 ? DataLocation::Voxel : DataLocation::Cell;
    const auto boundary = (trial / 2) % 2 ? Boundary::Zero : Boundary::Clamp;
    const MacrocellGrid g = build_macrocells(v, {.size = 1 + trial % 5,
                                                 .kernel_radius = 2.0,
                                                 .kernel_zero_at_radius = true,
                                                 .overshoot = overshoot,
                                                 .data_location = location,
                                                 .boundary = boundary});
    for (std::size_t m = 0; m < g.cell_count(); ++m) {
      const auto i = static_cast<std::int64_t>(m) % g.count[0];
      const auto j = static_cast<std::int64_t>(m) / g.count[0] % g.count[1];
      const auto k = static_cast<std::int64_t>(m) / (g.count[0] * g.count[1]);
      for (int n = 0; n < 20; ++n) {
        const Vec3 p = random_point(rng, g.box(i, j, k));
        const double f = reconstruct(v, boundary, catmull_rom, 2.0, p[0], p[1], p[2]);
        ASSERT_GE(f, g.lo[m]);
        ASSERT_LE(f, g.hi[m]);
      }
    }
  }
}

// The worst case: samples equal to 1 where the 3-D Catmull-Rom weights at a cell centre
// are positive and 0 where they are negative reach max + overshoot (max - min); the
// widened range holds it, and is not much wider.
TEST(Macrocells, CatmullRomWorstCaseIsTight) {
  const Dims dims{8, 8, 8};
  const Vec3 p{3.5, 3.5, 3.5};
  std::vector<float> values(512, 0.0f);
  Volume probe(dims, values);
  for (std::int64_t z = 2; z <= 5; ++z)
    for (std::int64_t y = 2; y <= 5; ++y)
      for (std::int64_t x = 2; x <= 5; ++x) {
        const double w = catmull_rom(p[0] - double(x)) * catmull_rom(p[1] - double(y)) *
                         catmull_rom(p[2] - double(z));
        values[probe.index(x, y, z)] = w > 0 ? 1.0f : 0.0f;
      }
  const Volume v(dims, values);
  const double overshoot = kernel_overshoot(catmull_rom, 2.0);
  const MacrocellGrid g = build_macrocells(
      v, {.size = 7, .kernel_radius = 2.0, .kernel_zero_at_radius = true, .overshoot = overshoot});
  ASSERT_EQ(g.cell_count(), 1u);
  const double f = reconstruct(v, Boundary::Clamp, catmull_rom, 2.0, p[0], p[1], p[2]);
  EXPECT_NEAR(f, 1.0 + (1.25 * 1.25 * 1.25 - 1.0) / 2.0, 1e-12);
  EXPECT_LE(f, g.hi[0]);
  EXPECT_GE(f, g.hi[0] - 2e-3);
  EXPECT_LE(g.lo[0], -overshoot);
}

TEST(Macrocells, ZeroBoundaryAddsZero) {
  std::vector<float> values(27, 100.0f);
  const Volume v({3, 3, 3}, values);
  const MacrocellGrid cell =
      build_macrocells(v, {.size = 2, .kernel_zero_at_radius = true, .boundary = Boundary::Zero});
  EXPECT_GT(cell.lo[0], 99.0f);  // trilinear in the CELL model never reads outside
  const MacrocellGrid voxel = build_macrocells(
      v, {.size = 2, .data_location = DataLocation::Voxel, .boundary = Boundary::Zero});
  EXPECT_LE(voxel.lo[0], 0.0f);
  const MacrocellGrid clamp = build_macrocells(
      v, {.size = 2, .data_location = DataLocation::Voxel, .boundary = Boundary::Clamp});
  EXPECT_GT(clamp.lo[0], 99.0f);
}

TEST(Macrocells, OccupancyCallsOncePerMacrocell) {
  std::mt19937_64 rng(6);
  const Volume v = random_volume(rng, {30, 20, 10});
  const MacrocellGrid g = build_macrocells(v, {.size = 4});
  int calls = 0;
  const auto occ = occupancy(g, [&](float lo, float hi) {
    ++calls;
    return hi >= 127.0f && lo <= 255.0f;
  });
  EXPECT_EQ(calls, static_cast<int>(g.cell_count()));
  for (std::size_t m = 0; m < occ.size(); ++m) EXPECT_EQ(occ[m], g.hi[m] >= 127.0f ? 1 : 0);
}

// COLOR pipelines: wherever interpolated grid-point opacity is non-zero, the macrocell
// is occupied; and an occupied macrocell has a non-zero opacity in its window.
TEST(Macrocells, OccupancyFromGridOpacity) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Dims dims = random_dims(rng, 16);
    const auto location = trial % 2 ? DataLocation::Voxel : DataLocation::Cell;
    const auto boundary = (trial / 2) % 2 ? Boundary::Zero : Boundary::Clamp;
    const float outside = (trial / 4) % 2 ? 0.25f : 0.0f;
    std::vector<float> alpha(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), 0.0f);
    for (float& a : alpha) a = u(rng) < 0.02 ? 0.5f : 0.0f;
    const Volume opacity(dims, alpha);
    const MacrocellGrid g = build_macrocells(opacity, {.size = 1 + trial % 4,
                                                       .kernel_zero_at_radius = trial % 3 != 0,
                                                       .data_location = location,
                                                       .boundary = boundary});
    const auto occ = occupancy_from_opacity(g, alpha, outside);
    for (std::int64_t k = 0; k < g.count[2]; ++k)
      for (std::int64_t j = 0; j < g.count[1]; ++j)
        for (std::int64_t i = 0; i < g.count[0]; ++i) {
          const std::size_t m = g.index(i, j, k);
          const GridWindow w = g.window(i, j, k);
          bool any = false;
          for (std::int64_t z = w.lo[2]; z <= w.hi[2]; ++z)
            for (std::int64_t y = w.lo[1]; y <= w.hi[1]; ++y)
              for (std::int64_t x = w.lo[0]; x <= w.hi[0]; ++x) {
                const bool in =
                    x >= 0 && y >= 0 && z >= 0 && x < dims[0] && y < dims[1] && z < dims[2];
                const float a =
                    in || boundary == Boundary::Clamp ? opacity.at(x, y, z, boundary) : outside;
                any = any || a != 0.0f;
              }
          ASSERT_EQ(occ[m], any ? 1 : 0) << "trial " << trial;
          if (any || outside != 0.0f) continue;
          for (int n = 0; n < 30; ++n) {
            const Vec3 p = random_point(rng, g.box(i, j, k));
            ASSERT_EQ(reconstruct(opacity, boundary, tent, 1.0, p[0], p[1], p[2]), 0.0);
          }
        }
  }
}

}  // namespace
}  // namespace dvrdiff::raycast
