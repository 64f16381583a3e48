// Gaussian splatting with elliptical (EWA) footprints and with sheet buffers: one voxel's
// splat against the exact line integral of its kernel along every pixel's ray (anisotropic
// spacing, oblique parallel and perspective views), the low-pass filter's minimum width,
// a constant field under perspective, and sheet buffers against composite-every-splat.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "pipeline/camera.hpp"
#include "specs/presets.hpp"
#include "footprints/gaussian.hpp"
#include "splat/splat.hpp"

namespace dvrdiff::splat {
namespace {

constexpr double kAlpha0 = 0.5;

// A 7^3 grid of zeros with one voxel of value 100 at (3, 3, 3): only that voxel is visible.
Volume single_voxel(std::array<double, 3> spacing) {
  std::vector<float> v(7 * 7 * 7, 0.0f);
  v[3 + 7 * (3 + 7 * 3)] = 100.0f;
  return Volume({7, 7, 7}, std::move(v), spacing);
}

// Opacity kAlpha0 at 100, 0 at 0; exponential correction, so that a pixel's opacity gives
// back the splat's length exactly: L = -log(1 - a) u / alpha0.
Spec single_voxel_spec(int size) {
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = size;
  s.classification.opacity = {{0, 0}, {50, 0}, {100, kAlpha0}, {255, kAlpha0}};
  s.classification.color = {{0, 0, 0, 0}, {50, 0, 0, 0}, {100, kAlpha0, kAlpha0, kAlpha0}, {255, kAlpha0, kAlpha0, kAlpha0}};
  s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
  s.reconstruction.footprint.low_pass = false;
  s.reconstruction.footprint.table_size = 1 << 16;
  return s;
}

double length_of(float alpha, double unit) { return -std::log1p(-double(alpha)) * unit / double(float(kAlpha0)); }

// The normalised kernel's line integral along a ray, world units, by the closed form: the
// index-space line y0 + t e meets the truncated isotropic Gaussian at distance r_perp.
double analytic_length(const Ray& ray, const Vec3& centre, const Vec3& spacing, const footprints::Gaussian& g) {
  Vec3 y0, e;
  for (int a = 0; a < 3; ++a) {
    y0[a] = (ray.origin[a] - centre[a]) / spacing[a];
    e[a] = ray.direction[a] / spacing[a];
  }
  const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  const double ye = y0[0] * e[0] + y0[1] * e[1] + y0[2] * e[2];
  const double r2 = std::max(0.0, y0[0] * y0[0] + y0[1] * y0[1] + y0[2] * y0[2] - ye * ye / ee);
  return g.footprint_r2(r2) / (std::sqrt(ee) * g.integral());
}

// The same by direct quadrature of the world-space kernel along the ray (composite Simpson,
// 2000 panels over the chord through the truncation ellipsoid).
double numerical_length(const Ray& ray, const Vec3& centre, const Vec3& spacing, const footprints::Gaussian& g) {
  auto h = [&](double t) {
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      const double y = (ray.origin[a] + t * ray.direction[a] - centre[a]) / spacing[a];
      q += y * y;
    }
    return g.eval_r2(q);
  };
  // Chord of |S^-1 (o + t d - c)| <= R: a quadratic in t.
  double A = 0, B = 0, C = -g.radius * g.radius;
  for (int a = 0; a < 3; ++a) {
    const double y0 = (ray.origin[a] - centre[a]) / spacing[a], e = ray.direction[a] / spacing[a];
    A += e * e, B += 2 * y0 * e, C += y0 * y0;
  }
  const double disc = B * B - 4 * A * C;
  if (disc <= 0) return 0;
  const double t0 = (-B - std::sqrt(disc)) / (2 * A), t1 = (-B + std::sqrt(disc)) / (2 * A);
  const int n = 2000;
  const double step = (t1 - t0) / n;
  double sum = h(t0) + h(t1);
  for (int k = 1; k < n; ++k) sum += h(t0 + k * step) * (k % 2 ? 4 : 2);
  return sum * step / 3 / g.integral();
}

struct Check {
  double worst = 0, peak = 0;
  int covered = 0;
};

template <class Exact>
Check compare_single_voxel(const Spec& s, const Volume& v, Exact exact) {
  const Frame f = render(s, v);
  const Camera camera(s.view, grid_box(v), s.image.width, s.image.height);
  const Vec3 centre{v.coordinate(0, 3), v.coordinate(1, 3), v.coordinate(2, 3)};
  double unit = std::min({v.spacing()[0], v.spacing()[1], v.spacing()[2]});
  Check c;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const double want = exact(camera.ray(x + 0.5, y + 0.5), centre);
      const double got = length_of(f.image.at(x, y).a, unit);
      c.worst = std::max(c.worst, std::fabs(got - want));
      c.peak = std::max(c.peak, want);
      c.covered += want > 0;
    }
  return c;
}

// Anisotropic spacing in an oblique parallel view: the ellipse from the screen covariance
// with the kernel's exact truncated profile is the exact line integral, up to the footprint
// table (65536 entries) and float rounding of the image: measured 4.9e-8 of the peak
// against the closed form (asserted 1e-6), 1.3e-5 against direct quadrature of the kernel
// along each ray (the quadrature's own error on near-tangent rays; asserted 1e-4).
TEST(EwaSplatting, AnisotropicObliqueParallelIsTheExactLineIntegral) {
  const Vec3 spacing{1.0, 1.5, 0.75};
  const Volume v = single_voxel(spacing);
  Spec s = single_voxel_spec(64);
  s.view.eye = {1.3, 0.9, 2.4};
  s.view.parallel_extent = 0.7;
  const footprints::Gaussian g = footprints::gaussian(s.reconstruction.footprint);
  const Check analytic = compare_single_voxel(s, v, [&](const Ray& r, const Vec3& c) {
    return analytic_length(r, c, spacing, g);
  });
  EXPECT_GT(analytic.covered, 400);
  EXPECT_LT(analytic.worst, 1e-6 * analytic.peak);
  // The closed form itself against direct quadrature of the world-space kernel.
  const Check numerical = compare_single_voxel(s, v, [&](const Ray& r, const Vec3& c) {
    return numerical_length(r, c, spacing, g);
  });
  EXPECT_LT(numerical.worst, 1e-4 * numerical.peak);
}

// Perspective: EWA's local affine approximation of the projection at the voxel against the
// exact integral along each pixel's diverging ray. Pointwise the error is first order in
// sigma s / z (the exact footprint is skewed by the perspective's odd cubic term, which the
// affine conic cannot follow; its integral and second moments are right to second order):
// measured 1.3 % of the peak at z = 11.75 and 0.55 % at z = 23.5 (asserted 2 % and a
// ratio below 0.6).
TEST(EwaSplatting, PerspectiveMatchesTheExactRayIntegral) {
  const Vec3 spacing{1.0, 1.5, 0.75};
  const Volume v = single_voxel(spacing);
  const footprints::Gaussian g = footprints::gaussian(single_voxel_spec(64).reconstruction.footprint);
  double errors[2];
  for (int m = 0; m < 2; ++m) {
    Spec s = single_voxel_spec(64);
    s.view.projection = Projection::Perspective;
    s.view.units = ViewUnits::World;
    const Vec3 voxel{3.0, 4.5, 2.25}, away{2.0 / 11.75, 1.0 / 11.75, 1.0};
    const double z = m == 0 ? 11.75 : 23.5;
    s.view.eye = {voxel[0] + z * away[0], voxel[1] + z * away[1], voxel[2] + z * away[2]};
    s.view.look_at = {voxel[0] + 0.6, voxel[1] - 0.5, voxel[2]};  // the voxel off the axis
    s.view.fov = m == 0 ? 25 : 12.6;
    const Check c = compare_single_voxel(s, v, [&](const Ray& r, const Vec3& centre) {
      return analytic_length(r, centre, spacing, g);
    });
    EXPECT_GT(c.covered, 200);
    errors[m] = c.worst / c.peak;
  }
  EXPECT_LT(errors[0], 2e-2);
  EXPECT_LT(errors[1], 0.6 * errors[0]);
}

// A voxel of 0.02 px: without the low-pass filter no pixel centre meets its footprint; with
// it (0.3 px^2) the splat is at least sqrt(0.3) px wide, covers the pixels around it, and
// keeps its energy: the lengths times the pixels' world area add up to the voxel's volume,
// up to the sampling of a 0.55 px wide splat at 4 pixel centres (measured 0.953; asserted
// within 10 %).
TEST(EwaSplatting, LowPassMakesSubPixelSplatsCoverPixels) {
  const Volume v = single_voxel({1, 1, 1});
  Spec s = single_voxel_spec(16);
  s.view.parallel_extent = 80;  // 480 world units over 16 px: 1/30 px per voxel
  s.view.look_at = {0.5 + 0.1 / 6, 0.5 + 0.13 / 6, 0.5};  // the voxel off the pixel centres
  s.view.eye = {s.view.look_at[0], s.view.look_at[1], 2.5};
  const Frame sharp = render(s, v);
  int lit = 0;
  for (const Rgba& p : sharp.image.pixels()) lit += p.a > 0;
  EXPECT_EQ(lit, 0);
  s.reconstruction.footprint.low_pass = true;
  const Frame soft = render(s, v);
  const double world_per_pixel = 480.0 / 16.0;
  double volume = 0;
  lit = 0;
  for (const Rgba& p : soft.image.pixels()) {
    lit += p.a > 0;
    volume += length_of(p.a, 1.0) * world_per_pixel * world_per_pixel;
  }
  EXPECT_GE(lit, 4);  // the 2 x 2 pixels around the voxel (it sits near a pixel corner)
  EXPECT_NEAR(volume, 1.0, 0.1);
}

// A constant field under perspective: each pixel's opacity is its ray's chord law, up to
// the kernel's lattice ripple (radius 3: 3.4e-4) and the affine approximation (measured
// 1.1e-3 relative in the interior; asserted 3e-3).
TEST(EwaSplatting, PerspectiveConstantFieldFollowsTheChord) {
  const int n = 16;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 100.0f), {1.0, 1.0, 1.0});
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 48;
  s.classification.opacity = {{0, 0.05}, {255, 0.05}};
  s.classification.color = {{0, 0.05, 0.05, 0.05}};
  s.reconstruction.footprint.radius = 3;
  s.reconstruction.footprint.table_size = 4096;
  s.view.projection = Projection::Perspective;
  s.view.units = ViewUnits::World;
  s.view.eye = {7.7, 7.2, 45.0};
  s.view.look_at = {7.5, 7.5, 7.5};
  s.view.fov = 8;
  const Frame f = render(s, v);
  const Camera camera(s.view, grid_box(v), 48, 48);
  const double alpha0 = double(0.05f);
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const Ray r = camera.ray(x + 0.5, y + 0.5);
      // Interior rays: the chord through the box shrunk by the kernel radius on x and y.
      double t0 = 0, t1 = INFINITY;
      bool inner = true;
      for (int a = 0; a < 3; ++a) {
        double u = (-0.5 - r.origin[a]) / r.direction[a], w = (n - 0.5 - r.origin[a]) / r.direction[a];
        if (u > w) std::swap(u, w);
        t0 = std::max(t0, u), t1 = std::min(t1, w);
      }
      for (int a = 0; a < 2; ++a) {
        const double p0 = r.origin[a] + t0 * r.direction[a], p1 = r.origin[a] + t1 * r.direction[a];
        inner = inner && std::min(p0, p1) > 3.5 && std::max(p0, p1) < n - 4.5;
      }
      if (!inner || !(t1 > t0)) continue;
      const double expected = 1 - std::pow(1 - alpha0, t1 - t0);
      worst = std::max(worst, std::fabs(f.image.at(x, y).a - expected) / expected);
      ++checked;
    }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 3e-3);
}

// Sparse voxels of varied colour, at least 2R apart within each sheet (z), so that along
// every ray each sheet holds at most one splat: sheet buffers and composite-every-splat
// then composite the same contributions in the same order and must agree (to rounding),
// record by record.
TEST(SheetBuffers, AgreeWithCompositeEverySplatWithOneSplatPerSheet) {
  const int n = 12;
  std::vector<float> values(std::size_t(n) * n * n, 0.0f);
  for (int k = 0; k < n; ++k)
    for (int j = 1; j < n; j += 5)
      for (int i = 1 + (k % 2); i < n; i += 5) values[std::size_t(i + n * (j + n * k))] = float(60 + 15 * ((i + 2 * j + 3 * k) % 13));
  const Volume v({n, n, n}, std::move(values));
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 48;
  s.classification.opacity = {{0, 0}, {50, 0}, {255, 0.8}};
  s.classification.color = {{0, 0, 0, 0}, {50, 0, 0, 0}, {150, 0.5, 0.1, 0.0}, {255, 0.2, 0.3, 0.8}};
  s.view.eye = {0.52, 0.47, 2.5};  // a hair off the axis: z stays the principal axis
  for (OpacityCorrection correction : {OpacityCorrection::Power, OpacityCorrection::Exponential})
    for (CompositingDirection direction : {CompositingDirection::FrontToBack, CompositingDirection::BackToFront}) {
      s.color_lighting.opacity_correction = correction;
      s.color_lighting.direction = direction;
      RenderOptions options;
      options.records = true;
      s.reconstruction.footprint.sheet_buffer = false;
      const Frame every = render(s, v, options);
      s.reconstruction.footprint.sheet_buffer = true;
      const Frame sheets = render(s, v, options);
      int lit = 0;
      for (std::size_t p = 0; p < every.image.pixels().size(); ++p) {
        const Rgba a = every.image.pixels()[p], b = sheets.image.pixels()[p];
        EXPECT_NEAR(a.r, b.r, 1e-6);
        EXPECT_NEAR(a.g, b.g, 1e-6);
        EXPECT_NEAR(a.b, b.b, 1e-6);
        EXPECT_NEAR(a.a, b.a, 1e-6);
        lit += a.a > 0.1f;
        const auto ra = every.records->pixel(p), rb = sheets.records->pixel(p);
        ASSERT_EQ(ra.size(), rb.size());
        for (std::size_t q = 0; q < ra.size(); ++q) {
          EXPECT_NEAR(ra[q].t0, rb[q].t0, 1e-5);
          EXPECT_NEAR(ra[q].t1, rb[q].t1, 1e-5);
          EXPECT_EQ(ra[q].source, rb[q].source);
          EXPECT_NEAR(ra[q].alpha, rb[q].alpha, 1e-6);
          EXPECT_NEAR(ra[q].accumulated_alpha, rb[q].accumulated_alpha, 1e-6);
        }
      }
      EXPECT_GT(lit, 300);
    }
}

// Where they differ: two overlapping voxels of different colours in one sheet. Composite
// every splat puts whichever comes first in the traversal in front of the other (here the
// x order, flipped by a hair of view), so the image depends on that order; the sheet buffer
// adds them, so it does not.
TEST(SheetBuffers, AreOrderIndependentWithinASheet) {
  std::vector<float> values(7 * 7 * 7, 0.0f);
  values[3 + 7 * (3 + 7 * 3)] = 100.0f;
  values[4 + 7 * (3 + 7 * 3)] = 200.0f;
  const Volume v({7, 7, 7}, std::move(values));
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 32;
  s.classification.opacity = {{0, 0}, {50, 0}, {100, 0.9}, {255, 0.9}};
  s.classification.color = {{0, 0, 0, 0}, {50, 0, 0, 0}, {100, 0.9, 0, 0}, {150, 0.9, 0, 0}, {200, 0, 0.9, 0}, {255, 0, 0.9, 0}};
  auto pair = [&](bool sheets) {
    s.reconstruction.footprint.sheet_buffer = sheets;
    s.view.eye = {0.5 + 1e-6, 0.5, 2.5};  // x runs one way ...
    s.view.look_at = {0.5, 0.5, 0.5};
    const Frame a = render(s, v);
    s.view.eye = {0.5 - 1e-6, 0.5, 2.5};  // ... and the other
    const Frame b = render(s, v);
    double diff = 0;
    for (std::size_t p = 0; p < a.image.pixels().size(); ++p)
      diff = std::max({diff, double(std::fabs(a.image.pixels()[p].r - b.image.pixels()[p].r)),
                       double(std::fabs(a.image.pixels()[p].g - b.image.pixels()[p].g))});
    return diff;
  };
  EXPECT_GT(pair(false), 0.05);
  EXPECT_LT(pair(true), 1e-5);
}

// A constant field is the same with sheet buffers: within a sheet the optical depths add,
// and the power law composes exactly, so only rounding differs.
TEST(SheetBuffers, ConstantFieldMatchesCompositeEverySplat) {
  const int n = 10;
  const Volume v({n, n, n}, std::vector<float>(std::size_t(n) * n * n, 100.0f));
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 40;
  s.classification.opacity = {{0, 0.2}, {255, 0.2}};
  s.classification.color = {{0, 0.2, 0.1, 0.05}};
  s.view.eye = {1.3, 0.9, 2.4};
  const Frame every = render(s, v);
  s.reconstruction.footprint.sheet_buffer = true;
  const Frame sheets = render(s, v);
  for (std::size_t p = 0; p < every.image.pixels().size(); ++p) {
    EXPECT_NEAR(every.image.pixels()[p].a, sheets.image.pixels()[p].a, 1e-5);
    EXPECT_NEAR(every.image.pixels()[p].r, sheets.image.pixels()[p].r, 1e-5);
  }
}

TEST(SheetBuffers, NeedIntegratedOpticalDepths) {
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 8;
  s.reconstruction.footprint.sheet_buffer = true;
  const Volume v = single_voxel({1, 1, 1});
  s.color_lighting.integration = ColorIntegration::Discrete;
  EXPECT_THROW(render(s, v), Error);
  s.color_lighting.integration = ColorIntegration::Integrated;
  s.color_lighting.opacity_correction = OpacityCorrection::None;
  EXPECT_THROW(render(s, v), Error);
}

}  // namespace
}  // namespace dvrdiff::splat
