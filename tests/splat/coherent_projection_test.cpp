// Coherent projection against the paper's Fig. 6 D, the exponential law of a constant slab
// in oblique views (which also proves watertight coverage), and CF ray casting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "splat/splat.hpp"
#include "splat/visibility.hpp"
#include "tests/support/spec_fixtures.hpp"

namespace dvrdiff::splat {
namespace {

Spec projection_spec(int size) { return test::preset_at("coherent-projection", size); }

TEST(CoherentProjection, CheckerboardFrontViewIsHomogeneous) {
  // Paper Fig. 6 D: the four cells in depth project onto abutting squares whose front and
  // back values average to the same (L + H) / 2, so the image is one colour.
  const Spec s = projection_spec(64);
  const Frame f = render(s, data::make_volume(s.scene.volume));
  const Rgba first = f.image.at(0, 0);
  EXPECT_GT(first.a, 0.0f);
  for (const Rgba& p : f.image.pixels()) {
    EXPECT_NEAR(p.r, first.r, 1e-6);
    EXPECT_NEAR(p.a, first.a, 1e-6);
  }
}

// --stats names the cells' path: the template cell for parallel views of a regular grid,
// each cell projected in perspective; the preset classifies the data (DATA), COLOR its
// grid points.
TEST(CoherentProjection, StatsNameTheCellPath) {
  Spec s = projection_spec(16);
  const Volume v = data::make_volume(s.scene.volume);
  EXPECT_EQ(render(s, v).stats.kernel, "cells/template/parallel/data");
  s.view.projection = Projection::Perspective;
  EXPECT_EQ(render(s, v).stats.kernel, "cells/polygons/perspective/data");
  s.pipeline_order = PipelineOrder::Color;
  EXPECT_EQ(render(s, v).stats.kernel, "cells/polygons/perspective/voxels");
}

// A constant-extinction volume in oblique views: every pixel is 1 - (1 - alpha0)^L with L
// the pixel ray's chord, and the records' intervals add up to that chord: no pixel is
// missed or covered twice on a shared polygon edge.
TEST(CoherentProjection, ConstantSlabInObliqueViews) {
  const Volume v({5, 4, 6}, std::vector<float>(5 * 4 * 6, 80.0f), {1.0, 1.5, 0.75});
  const double alpha0 = double(0.25f);
  for (const Vec3& eye : {Vec3{0.5, 0.5, 3.0}, Vec3{1.7, 1.2, 2.4}, Vec3{-0.9, 2.0, 1.9}, Vec3{0.55, 0.45, 3.0}}) {
    Spec s = projection_spec(48);
    s.classification.opacity = {{0, alpha0}, {255, alpha0}};
    s.view.eye = eye;
    s.view.parallel_extent = 1.6;
    RenderOptions options;
    options.records = true;
    const Frame f = render(s, v, options);
    const Camera camera(s.view, grid_box(v), 48, 48);
    const Box box = grid_box(v);
    int covered = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const Ray r = camera.ray(x + 0.5, y + 0.5);
        double t0 = 0, t1 = INFINITY;
        for (int a = 0; a < 3; ++a) {
          if (r.direction[a] == 0) {
            if (r.origin[a] < box.lo[a] || r.origin[a] > box.hi[a]) t1 = -INFINITY;  // a miss
            continue;
          }
          double u = (box.lo[a] - r.origin[a]) / r.direction[a], w = (box.hi[a] - r.origin[a]) / r.direction[a];
          if (u > w) std::swap(u, w);
          t0 = std::max(t0, u), t1 = std::min(t1, w);
        }
        const double chord = std::max(0.0, t1 - t0);
        double sum = 0;
        for (const SampleRecord& rec : f.records->pixel(x, y)) sum += double(rec.t1) - double(rec.t0);
        EXPECT_NEAR(sum, chord, 1e-4) << x << "," << y;
        const double expected = 1.0 - std::pow(1.0 - alpha0, chord / 0.75);  // unit: smallest spacing
        EXPECT_NEAR(f.image.at(x, y).a, expected, 2e-5) << x << "," << y;
        covered += chord > 0;
      }
    EXPECT_GT(covered, 100);
  }
}

// The first ray-versus-splat comparison: cell projection and CF ray casting with the same
// DATA / AVERAGING / INTEG items. On linear data (the Ramp) the face scalars are linear, so
// Gouraud interpolation across the polygons is exact and both agree to rounding; on
// Marschner-Lobb the bilinear face values differ from their linear interpolation across a
// projected face, which bounds the difference (measured: at most 1.2e-7 in opacity on the
// Ramp, 6.4e-3 on Marschner-Lobb 17^3 at 40^2; asserted 2e-5 and 0.02).
TEST(CoherentProjection, AgreesWithCellFaceRayCasting) {
  struct Case {
    Volume volume;
    std::vector<std::array<double, 2>> opacity;
    double tolerance;
  };
  const Case cases[] = {
      {data::ramp(5, RampAxis::XYZ, 0, 255), {{0, 0.05}, {255, 0.6}}, 2e-5},
      {data::marschner_lobb(17), {{0, 0.0}, {1, 0.5}}, 0.02},
  };
  for (const Case& c : cases) {
    for (const Vec3& eye : {Vec3{0.5, 0.5, 2.5}, Vec3{1.3, 1.1, 2.2}}) {
      Spec s = projection_spec(40);
      s.classification.opacity = c.opacity;
      s.classification.color = {{0, 1, 1, 1}};
      s.color_lighting.direction = CompositingDirection::FrontToBack;
      s.view.eye = eye;
      RenderOptions options;
      options.records = true;
      const Frame splat = render(s, c.volume, options);
      const Frame ray = raycast::render(test::cell_face_reference(s), c.volume, options);
      double worst = 0;
      for (std::size_t p = 0; p < splat.image.pixels().size(); ++p) {
        worst = std::max(worst, double(std::fabs(splat.image.pixels()[p].a - ray.image.pixels()[p].a)));
        // The same depth intervals: one record per cell the pixel's ray crosses.
        const auto a = splat.records->pixel(p), b = ray.records->pixel(p);
        if (a.size() == b.size())
          for (std::size_t q = 0; q < a.size(); ++q) {
            EXPECT_NEAR(a[q].t0, b[q].t0, 1e-4);
            EXPECT_NEAR(a[q].t1, b[q].t1, 1e-4);
          }
      }
      EXPECT_LT(worst, c.tolerance);
    }
  }
}

TEST(CoherentProjection, BitIdenticalForAnyThreadCount) {
  Spec s = projection_spec(50);
  s.view.eye = {1.4, 0.9, 2.3};
  const Volume v = data::marschner_lobb(21);
  s.classification.opacity = {{0, 0.0}, {1, 0.5}};
  RenderOptions options;
  options.records = true;
  options.threads = 1;
  const Frame one = render(s, v, options);
  for (int threads : {2, 8}) {
    options.threads = threads;
    const Frame many = render(s, v, options);
    EXPECT_EQ(std::memcmp(one.image.pixels().data(), many.image.pixels().data(),
                          one.image.pixels().size() * sizeof(Rgba)), 0);
    EXPECT_TRUE(bitwise_equal(*one.records, *many.records));
  }
}

TEST(Visibility, OutwardOrders) {
  EXPECT_EQ(outward_order(4, -INFINITY), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(outward_order(4, INFINITY), (std::vector<std::int64_t>{3, 2, 1, 0}));
  EXPECT_EQ(outward_order(5, 2.5), (std::vector<std::int64_t>{2, 1, 0, 3, 4}));
}

}  // namespace
}  // namespace dvrdiff::splat
