// Gaussian splatting: a constant field splats to the opacity a ray through it has (up to
// the kernel's lattice ripple), deterministically for any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "splat/splat.hpp"
#include "tests/support/spec_fixtures.hpp"

namespace dvrdiff::splat {
namespace {

Spec splat_spec(int size) { return test::preset_at("splatting", size); }

// n voxels of constant opacity alpha0 per voxel length along every interior ray: the splats'
// lengths add up to n (each voxel's footprint integrates to the kernel's integral), so the
// pixel is 1 - (1 - alpha0)^n. The 2-D lattice sum of the footprint ripples: measured at
// sigma 0.7, within 4.4e-5 of the opacity for radius 3 (asserted: 1e-3) and within 1.7e-3
// for the preset's radius 2, where truncation dominates (asserted: 1e-2).
TEST(GaussianSplatting, ConstantFieldIsConstantAwayFromTheBorder) {
  const int n = 12;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 100.0f));
  const double alpha0 = double(0.2f);
  const double expected = 1.0 - std::pow(1.0 - alpha0, n);
  for (const auto& [radius, tolerance] : {std::pair{3.0, 1e-3}, std::pair{2.0, 1e-2}}) {
    Spec s = splat_spec(64);
    s.classification.opacity = {{0, alpha0}, {255, alpha0}};
    s.classification.color = {{0, alpha0, alpha0, alpha0}};  // AS: associated white
    s.reconstruction.footprint.radius = radius;
    s.reconstruction.footprint.table_size = 1024;
    const Frame f = render(s, v);
    // Interior: pixels whose rays pass more than the radius inside the volume's sides.
    // The window is the grid box (11 voxels wide) over 64 pixels.
    double lo = 1, hi = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const double u = (x + 0.5) * 11.0 / 64.0, w = (y + 0.5) * 11.0 / 64.0;
        if (u < radius || u > 11 - radius || w < radius || w > 11 - radius) continue;
        lo = std::min(lo, double(f.image.at(x, y).a));
        hi = std::max(hi, double(f.image.at(x, y).a));
        EXPECT_NEAR(f.image.at(x, y).a, expected, tolerance * expected) << x << "," << y;
        EXPECT_NEAR(f.image.at(x, y).r, f.image.at(x, y).a, 1e-5);  // white stays white
      }
    EXPECT_LT(hi - lo, tolerance * expected);
  }
}

TEST(GaussianSplatting, BitIdenticalForAnyThreadCountWithRecords) {
  const Volume v = data::marschner_lobb(15);
  Spec s = splat_spec(48);
  s.classification.opacity = {{0, 0.0}, {0.5, 0.0}, {1, 0.4}};
  s.classification.color = {{0, 0, 0, 0}, {1, 0.4, 0.2, 0.1}};
  s.view.eye = {1.3, 0.8, 2.4};
  RenderOptions options;
  options.records = true;
  options.threads = 1;
  const Frame one = render(s, v, options);
  EXPECT_GT(one.records->total(), 0u);
  for (const SampleRecord& r : one.records->records()) EXPECT_LT(r.t0, r.t1);
  for (int threads : {2, 8}) {
    options.threads = threads;
    const Frame many = render(s, v, options);
    EXPECT_EQ(std::memcmp(one.image.pixels().data(), many.image.pixels().data(),
                          one.image.pixels().size() * sizeof(Rgba)), 0);
    EXPECT_TRUE(bitwise_equal(*one.records, *many.records));
  }
}

TEST(GaussianSplatting, TerminationCullsSplats) {
  const int n = 12;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 100.0f));
  Spec s = splat_spec(32);
  s.classification.opacity = {{0, 0.6}, {255, 0.6}};
  const Frame all = render(s, v);
  s.reconstruction.termination = 0.9;
  const Frame culled = render(s, v);
  EXPECT_LT(culled.stats.intervals_composited, all.stats.intervals_composited);
  for (int y = 8; y < 24; ++y)
    for (int x = 8; x < 24; ++x) EXPECT_GE(culled.image.at(x, y).a, 0.9f);
}

TEST(GaussianSplatting, UnsupportedItemsAreSpecErrors) {
  Spec s = splat_spec(8);
  const Volume v = data::make_volume(s.scene.volume);
  s.optical_model = OpticalModel::Mip;
  EXPECT_THROW(render(s, v), Error);
  s = splat_spec(8);
  const Volume rl = Volume::rectilinear({2, 2, 2}, std::vector<float>(8, 1.0f), {{{0, 1}, {0, 2}, {0, 1.5}}});
  EXPECT_THROW(render(s, rl), Error);
}

}  // namespace
}  // namespace dvrdiff::splat
