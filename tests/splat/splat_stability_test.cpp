// Hard cases of the object-order engine (ctest -L stability): voxels far below a pixel
// (a dense 256 x 256 x 48 volume into 64^2) and far above (4^3 into 1024^2, and splats
// larger than the int range), sliver and degenerate cell polygons, a perspective eye inside
// the volume. Every image is finite and bounded (0 <= colour <= alpha <= 1), follows the
// exact chord law where one exists, and is bit-identical for 1, 2 and 3 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "pipeline/camera.hpp"
#include "specs/presets.hpp"
#include "splat/coherent_projection.hpp"
#include "splat/splat.hpp"

namespace dvrdiff::splat {
namespace {

Volume constant(Dims d, float value, std::array<double, 3> spacing = {1, 1, 1}) {
  return Volume(d, std::vector<float>(std::size_t(d[0] * d[1] * d[2]), value), spacing);
}

// A dense, smooth, non-constant volume: every voxel visible.
Volume dense(Dims d) {
  std::vector<float> v(std::size_t(d[0] * d[1] * d[2]));
  std::size_t at = 0;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        v[at++] = float(120 + 60 * std::sin(0.05 * double(i)) * std::cos(0.07 * double(j)) + 40 * std::sin(0.11 * double(k)));
  return Volume(d, std::move(v));
}

void expect_bounded(const Frame& f, const std::string& what) {
  int bad = 0;
  for (const Rgba& p : f.image.pixels()) {
    const bool ok = std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a) &&
                    p.a >= 0 && p.a <= 1 && p.r >= 0 && p.g >= 0 && p.b >= 0 && p.r <= p.a + 1e-6f &&
                    p.g <= p.a + 1e-6f && p.b <= p.a + 1e-6f;
    if (!ok && bad++ < 3) ADD_FAILURE() << what << ": pixel " << p.r << " " << p.g << " " << p.b << " " << p.a;
  }
}

// Renders with 1, 2 and 3 threads (records kept until `records_alpha`, if > 0): all
// bit-identical; returns the first.
Frame deterministic(const Spec& s, const Volume& v, const std::string& what, double records_alpha = 1.0) {
  RenderOptions options;
  options.records = records_alpha > 0;
  if (options.records) options.records_alpha = records_alpha;
  options.threads = 1;
  Frame one = render(s, v, options);
  expect_bounded(one, what);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const Frame f = render(s, v, options);
    EXPECT_EQ(std::memcmp(one.image.pixels().data(), f.image.pixels().data(), one.image.pixels().size() * sizeof(Rgba)), 0)
        << what << ", " << threads << " threads";
    if (options.records) {
      EXPECT_TRUE(bitwise_equal(*one.records, *f.records)) << what << ", " << threads << " threads";
    }
    EXPECT_EQ(one.stats.intervals_composited, f.stats.intervals_composited) << what;
  }
  return one;
}

Spec splat_spec(int size, bool sheets, bool low_pass) {
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = size;
  s.classification.opacity = {{0, 0}, {60, 0}, {255, 0.3}};
  s.classification.color = {{0, 0, 0, 0}, {60, 0, 0, 0}, {255, 0.3, 0.2, 0.1}};
  s.reconstruction.footprint.sheet_buffer = sheets;
  s.reconstruction.footprint.low_pass = low_pass;
  return s;
}

Spec projection_spec(int size) {
  Spec s = preset_spec("coherent-projection");
  s.image.width = s.image.height = size;
  s.classification.opacity = {{0, 0}, {60, 0}, {255, 0.3}};
  s.classification.color = {{0, 1, 0.5, 0.2}, {255, 0.2, 0.6, 1}};
  return s;
}

// [t0, t1] of the ray in the box, t >= 0.
double chord(const Ray& r, const Box& box) {
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (r.direction[a] == 0) {
      if (r.origin[a] < box.lo[a] || r.origin[a] > box.hi[a]) return 0;
      continue;
    }
    double u = (box.lo[a] - r.origin[a]) / r.direction[a], w = (box.hi[a] - r.origin[a]) / r.direction[a];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u), t1 = std::min(t1, w);
  }
  return std::max(0.0, t1 - t0);
}

// Sub-pixel voxels: 192 x 192 x 32 into 48^2 (4 voxels a pixel across, as 512^3 into
// 128^2), every voxel visible; splats with termination at 0.95 (FB), cells BF.
TEST(SplatStability, DenseSubPixelVolume) {
  const Volume v = dense({192, 192, 32});
  for (bool sheets : {false, true})
    for (bool low_pass : {false, true}) {
      Spec s = splat_spec(48, sheets, low_pass);
      s.view.eye = {1.4, 0.8, 2.3};
      s.reconstruction.termination = 0.95;
      s.classification.opacity = {{0, 0}, {60, 0}, {255, 0.9}};
      const std::string what = std::string("dense splats") + (sheets ? ", sheets" : "") + (low_pass ? ", low-pass" : "");
      Frame f;
      if (low_pass) {
        f = deterministic(s, v, what, 0.05);
      } else {
        f = render(s, v);
        expect_bounded(f, what);
      }
      EXPECT_GT(f.stats.samples, 1000000u) << what;
      int opaque = 0;
      for (const Rgba& p : f.image.pixels()) opaque += p.a > 0.95f;
      EXPECT_GT(opaque, 600) << what;  // a dense volume: no holes between sub-pixel splats
    }
  Spec s = projection_spec(48);
  s.view.eye = {1.4, 0.8, 2.3};
  splat::ProjectionCounts counts;
  const Frame f = deterministic(s, v, "dense cells", 0.05);
  (void)render_coherent_projection(s, v, {}, &counts);
  EXPECT_GT(counts.cells, 1000000u);
  int opaque = 0;
  for (const Rgba& p : f.image.pixels()) opaque += p.a > 0.95f;
  EXPECT_GT(opaque, 600);
}

// The low-pass filter keeps the energy of sub-pixel splats: a constant dense field (4
// voxels a pixel) still splats to its chord law in the interior, with and without it
// (measured 1.2e-4 and 8.9e-5 relative; asserted 1e-2).
TEST(SplatStability, SubPixelConstantFieldFollowsTheChord) {
  const Volume v = constant({160, 160, 32}, 100.0f);
  for (bool low_pass : {false, true}) {
    Spec s = splat_spec(40, false, low_pass);
    s.classification.opacity = {{0, 0.02}, {255, 0.02}};
    s.classification.color = {{0, 0.02, 0.02, 0.02}};
    s.reconstruction.footprint.radius = 3;
    s.view.eye = {0.5, 0.5, 2.5};
    const Frame f = render(s, v);
    expect_bounded(f, "constant sub-pixel splats");
    const double expected = 1 - std::pow(1 - double(0.02f), 32);
    double worst = 0;
    for (int y = 8; y < 32; ++y)
      for (int x = 8; x < 32; ++x) worst = std::max(worst, std::fabs(f.image.at(x, y).a - expected) / expected);
    EXPECT_LT(worst, 1e-2) << (low_pass ? "low-pass" : "no low-pass");
  }
}

// Huge splats and cells: 4^3 into 1024^2 (a cell is ~340 px), and splats far beyond the
// int range of pixel bounds (radius 4e9 px): constant fields follow the chord law.
TEST(SplatStability, HugeFootprints) {
  const Volume v = constant({4, 4, 4}, 100.0f);
  Spec s = splat_spec(1024, false, true);
  s.classification.opacity = {{0, 0.2}, {255, 0.2}};
  s.classification.color = {{0, 0.2, 0.2, 0.2}};
  s.view.eye = {1.3, 0.9, 2.4};
  s.view.parallel_extent = 3;  // a voxel is ~110 px, a splat ~450 px across
  const Frame every = deterministic(s, v, "huge splats", 0);
  s.reconstruction.footprint.sheet_buffer = true;
  const Frame sheets = render(s, v);
  expect_bounded(sheets, "huge splats, sheets");
  for (std::size_t p = 0; p < every.image.pixels().size(); ++p)
    ASSERT_NEAR(every.image.pixels()[p].a, sheets.image.pixels()[p].a, 1e-5);

  Spec c = projection_spec(1024);
  c.classification.opacity = {{0, 0.2}, {255, 0.2}};
  c.view.eye = {1.3, 0.9, 2.4};
  const Frame cells = deterministic(c, v, "huge cells", 0);
  const Camera camera(c.view, grid_box(v), 1024, 1024);
  int covered = 0;
  for (int y = 0; y < 1024; y += 7)
    for (int x = 0; x < 1024; x += 7) {
      const double l = chord(camera.ray(x + 0.5, y + 0.5), grid_box(v));
      ASSERT_NEAR(cells.image.at(x, y).a, 1 - std::pow(1 - double(0.2f), l), 2e-5) << x << "," << y;
      covered += l > 0;
    }
  EXPECT_GT(covered, 5000);

  // Splats of 4e9 px radius: the pixel bounds are clamped in double before any conversion.
  const Volume small = constant({5, 5, 5}, 100.0f);
  Spec tiny = splat_spec(8, false, false);
  tiny.classification.opacity = {{0, 0.2}, {255, 0.2}};
  tiny.classification.color = {{0, 0.2, 0.2, 0.2}};
  tiny.view.parallel_extent = 1e-9;
  const Frame f = deterministic(tiny, small, "splats beyond the int range");
  // Every pixel sees the same column of splats (the view is a 4e-9 wide window).
  for (const Rgba& p : f.image.pixels()) {
    EXPECT_GT(p.a, 0.5f);
    EXPECT_EQ(p.a, f.image.pixels()[0].a);
  }
}

// Slivers and degenerate polygons: views on an axis, a hair off it, at the region ties and
// in coordinate planes, on cubic and flat cells: every pixel follows the chord law and the
// records' intervals add up to the chord (no pixel missed or covered twice).
TEST(SplatStability, SliverAndDegenerateCellPolygons) {
  const Volume cube = constant({5, 4, 6}, 80.0f);
  const Volume flat = constant({5, 4, 6}, 80.0f, {1.0, 1e-4, 1.0});
  const Vec3 directions[] = {{0, 0, -1},       {1e-7, 0, -1}, {1e-12, 1e-12, -1}, {-1, -1, -1},
                             {1, 0.3, -1},     {0, 1, -1},    {0.4, 0, -1},       {1e-9, -1, -1e-9},
                             {0.3, -0.2, -1}};
  for (const Volume* v : {&cube, &flat})
    for (const Vec3& d : directions) {
      Spec s = projection_spec(40);
      s.classification.opacity = {{0, 0.25}, {255, 0.25}};
      s.view.units = ViewUnits::World;
      const Box box = grid_box(*v);
      const Vec3 c{0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]), 0.5 * (box.lo[2] + box.hi[2])};
      s.view.look_at = c;
      s.view.eye = {c[0] - 20 * d[0], c[1] - 20 * d[1], c[2] - 20 * d[2]};
      s.view.up = std::fabs(d[1]) > 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      s.view.parallel_extent = 9;
      const std::string what = "direction " + std::to_string(d[0]) + "," + std::to_string(d[1]) + "," +
                               std::to_string(d[2]) + (v == &flat ? " (flat cells)" : "");
      const Frame f = deterministic(s, *v, what);
      const Camera camera(s.view, box, 40, 40);
      const double unit = v == &flat ? 1e-4 : 1.0;
      int failures = 0;
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
          const double l = chord(camera.ray(x + 0.5, y + 0.5), box);
          double sum = 0;
          for (const SampleRecord& r : f.records->pixel(x, y)) sum += double(r.t1) - double(r.t0);
          const double expected = 1 - std::pow(1 - double(0.25f), l / unit);
          if ((std::fabs(sum - l) > 1e-4 || std::fabs(f.image.at(x, y).a - expected) > 2e-5) && failures++ < 3)
            ADD_FAILURE() << what << ": pixel " << x << "," << y << " chord " << l << " records " << sum << " alpha "
                          << f.image.at(x, y).a << " expected " << expected;
        }
    }
}

// Pixel centres exactly on projected cell corners and edges, where several polygons (of
// one cell and of its neighbours) meet: a view along the diagonal puts a cell's near and far
// corners (and the centre of all its polygons) on the middle pixel; a view along (1, 0, 1)
// puts cell edges through pixel centres. Each is covered exactly once: the chord law and the
// records' intervals hold at every pixel, for the translated template (regular grid) and
// for cells decomposed one by one (rectilinear grid).
TEST(SplatStability, PixelCentresOnSharedVerticesAndEdges) {
  for (int n : {2, 5})
    for (bool rectilinear : {false, true})
      for (const Vec3& d : {Vec3{1, 1, 1}, Vec3{1, 0, 1}, Vec3{0, 0, 1}}) {
        std::vector<double> axis;
        for (int i = 0; i < n; ++i) axis.push_back(i);
        const std::vector<float> values(std::size_t(n * n * n), 80.0f);
        const Volume v = rectilinear ? Volume::rectilinear({n, n, n}, values, {axis, axis, axis})
                                     : Volume({n, n, n}, values);
        for (int size : {1, 3, 17}) {
          Spec s = projection_spec(size);
          s.classification.opacity = {{0, 0.25}, {255, 0.25}};
          s.view.units = ViewUnits::World;
          const double c = n - 1.0;
          s.view.look_at = {c, c, c};
          s.view.eye = {c + 20 * d[0], c + 20 * d[1], c + 20 * d[2]};
          s.view.parallel_extent = size == 17 ? 0.5 * c : c;
          const std::string what = std::to_string(n) + "^3" + (rectilinear ? " rectilinear" : "") + ", view " +
                                   std::to_string(d[0]) + "," + std::to_string(d[1]) + "," + std::to_string(d[2]) +
                                   ", " + std::to_string(size) + " px";
          const Frame f = deterministic(s, v, what);
          const Camera camera(s.view, grid_box(v), size, size);
          for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
              double l = chord(camera.ray(x + 0.5, y + 0.5), grid_box(v));
              double sum = 0;
              for (const SampleRecord& r : f.records->pixel(x, y)) sum += double(r.t1) - double(r.t0);
              // A ray in the volume's own boundary face (the middle row and column here) is
              // on the outer edge of the tiling: the tie rule gives it to the inside or not.
              bool boundary = false;
              for (double dx : {-1e-6, 1e-6})
                for (double dy : {-1e-6, 1e-6}) boundary = boundary || chord(camera.ray(x + 0.5 + dx, y + 0.5 + dy), grid_box(v)) == 0;
              if (boundary && sum == 0) l = 0;
              EXPECT_NEAR(sum, l, 1e-4) << what << " pixel " << x << "," << y;
              EXPECT_NEAR(f.image.at(x, y).a, 1 - std::pow(1 - double(0.25f), l), 2e-5) << what << " pixel " << x << "," << y;
            }
        }
      }
}

// Perspective views straight down a grid line and a hair off it: the side faces of the
// cells below the eye are (nearly) edge-on. Chord law and coverage as above.
TEST(SplatStability, PerspectiveSlivers) {
  const Volume v = constant({5, 4, 6}, 80.0f);
  for (double off : {0.0, 1e-9, 1e-6}) {
    Spec s = projection_spec(40);
    s.classification.opacity = {{0, 0.25}, {255, 0.25}};
    s.view.projection = Projection::Perspective;
    s.view.units = ViewUnits::World;
    s.view.eye = {2.0 + off, 2.0, 25.0};
    s.view.look_at = {2.0 + off, 2.0, 2.5};
    s.view.fov = 15;
    const std::string what = "perspective, " + std::to_string(off) + " off a grid line";
    const Frame f = deterministic(s, v, what);
    const Camera camera(s.view, grid_box(v), 40, 40);
    int failures = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        const double l = chord(camera.ray(x + 0.5, y + 0.5), grid_box(v));
        double sum = 0;
        for (const SampleRecord& r : f.records->pixel(x, y)) sum += double(r.t1) - double(r.t0);
        const double expected = 1 - std::pow(1 - double(0.25f), l);
        if ((std::fabs(sum - l) > 1e-4 || std::fabs(f.image.at(x, y).a - expected) > 2e-5) && failures++ < 3)
          ADD_FAILURE() << what << ": pixel " << x << "," << y << " chord " << l << " records " << sum;
      }
  }
}

// A perspective eye inside the volume: the cells around the eye reach the eye plane, have
// no bounded projection and are ray-cast per pixel; the rest are projected. Every pixel is
// the chord law of its ray's part in front of the eye. Gaussian splatting drops the voxels
// whose kernel reaches the eye plane (docs/splat.md) and stays finite and bounded.
TEST(SplatStability, PerspectiveEyeInsideTheVolume) {
  const Volume v = constant({9, 9, 9}, 50.0f);
  Spec s = projection_spec(40);
  s.classification.opacity = {{0, 0.1}, {255, 0.1}};
  s.view.projection = Projection::Perspective;
  s.view.units = ViewUnits::World;
  s.view.eye = {3.3, 4.1, 2.7};
  s.view.look_at = {8, 7, 6};
  s.view.fov = 100;
  splat::ProjectionCounts counts;
  (void)render_coherent_projection(s, v, {}, &counts);
  EXPECT_GT(counts.raycast_cells, 0u);
  const Frame f = deterministic(s, v, "eye inside, cells");
  const Camera camera(s.view, grid_box(v), 40, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const double l = chord(camera.ray(x + 0.5, y + 0.5), grid_box(v));
      ASSERT_NEAR(f.image.at(x, y).a, 1 - std::pow(1 - double(0.1f), l), 2e-5) << x << "," << y;
    }

  Spec g = splat_spec(40, false, true);
  g.view = s.view;
  const Frame splats = deterministic(g, constant({9, 9, 9}, 200.0f), "eye inside, splats");
  EXPECT_GT(splats.stats.samples, 0u);
}

}  // namespace
}  // namespace dvrdiff::splat
