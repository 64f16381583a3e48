// Splatting against ray casting where both have an exact answer, and where they should be
// close: coherent projection and CF ray casting on a constant slab (1 - exp(-kappa L)) and
// on a Ramp (the trapezoid rule of AVERAGING is exact for an extinction linear along the
// ray), and Gaussian splatting against REG ray casting with a B-spline filter on a smooth
// volume.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/camera.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "splat/splat.hpp"
#include "tests/support/spec_fixtures.hpp"

namespace dvrdiff::splat {
namespace {

// [t0, t1] of the ray inside the box (t >= 0), or t1 < t0.
std::pair<double, double> clip(const Ray& r, const Box& box) {
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (r.direction[a] == 0) {
      if (r.origin[a] < box.lo[a] || r.origin[a] > box.hi[a]) return {1, 0};
      continue;
    }
    double u = (box.lo[a] - r.origin[a]) / r.direction[a], w = (box.hi[a] - r.origin[a]) / r.direction[a];
    if (u > w) std::swap(u, w);
    t0 = std::max(t0, u), t1 = std::min(t1, w);
  }
  return {t0, t1};
}

Spec projection_spec(int size) {
  Spec s = preset_spec("coherent-projection");
  s.image.width = s.image.height = size;
  s.classification.color = {{0, 1, 1, 1}};
  s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
  return s;
}

Spec cell_face_spec(const Spec& projection) { return test::cell_face_reference(projection); }

// Renders `s` with both engines and checks every pixel against `exact(ray)`.
template <class Exact>
void both_against(const Spec& s, const Volume& v, double tolerance, Exact exact, const char* what) {
  RenderOptions options;
  options.records = true;
  const Frame cp = render(s, v, options);
  const Frame ray = raycast::render(cell_face_spec(s), v, options);
  const Camera camera(s.view, grid_box(v), s.image.width, s.image.height);
  double worst_cp = 0, worst_ray = 0;
  int covered = 0;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const double want = exact(camera.ray(x + 0.5, y + 0.5));
      worst_cp = std::max(worst_cp, std::fabs(cp.image.at(x, y).a - want));
      worst_ray = std::max(worst_ray, std::fabs(ray.image.at(x, y).a - want));
      covered += want > 0;
      // The same intervals, record by record.
      const auto a = cp.records->pixel(x, y), b = ray.records->pixel(x, y);
      ASSERT_EQ(a.size(), b.size()) << what << " " << x << "," << y;
      for (std::size_t q = 0; q < a.size(); ++q) {
        EXPECT_NEAR(a[q].t0, b[q].t0, 1e-4);
        EXPECT_NEAR(a[q].t1, b[q].t1, 1e-4);
      }
    }
  EXPECT_GT(covered, s.image.width * s.image.height / 8) << what;
  EXPECT_LT(worst_cp, tolerance) << what << ": coherent projection";
  EXPECT_LT(worst_ray, tolerance) << what << ": CF ray casting";
}

// Constant extinction kappa = alpha0 / u (exponential correction): every pixel is
// 1 - exp(-kappa L) with L its ray's chord, for both engines, in oblique views of an
// anisotropic grid (measured 3.0e-8 for both; asserted 1e-6: float images).
TEST(RayComparison, ConstantSlabFollowsTheExponentialLaw) {
  const Volume v({6, 5, 7}, std::vector<float>(6 * 5 * 7, 80.0f), {1.0, 1.5, 0.75});
  const double alpha0 = double(0.3f), unit = 0.75;
  for (const Vec3& eye : {Vec3{0.5, 0.5, 3.0}, Vec3{1.7, 1.2, 2.4}, Vec3{-0.9, 2.0, 1.9}}) {
    Spec s = projection_spec(40);
    s.classification.opacity = {{0, 0.3}, {255, 0.3}};
    s.view.eye = eye;
    s.view.parallel_extent = 1.6;
    both_against(s, v, 1e-6, [&](const Ray& r) {
      const auto [t0, t1] = clip(r, grid_box(v));
      return t1 > t0 ? -std::expm1(-alpha0 * (t1 - t0) / unit) : 0.0;
    }, "constant slab");
  }
}

// A Ramp with an opacity linear in the data: the extinction is linear along every ray, the
// averaged ends of each cell integrate it exactly, so both engines give
// 1 - exp(-(L / u) alpha(f(midpoint))) (measured 5.0e-8; asserted 1e-6).
TEST(RayComparison, RampMatchesTheAnalyticIntegral) {
  const int n = 6;
  const Volume v = data::ramp(n, RampAxis::XYZ, 0, 255);
  auto alpha = [](double f) { return 0.05 + 0.55 * f / 255; };
  for (const Vec3& eye : {Vec3{0.5, 0.5, 2.5}, Vec3{1.3, 1.1, 2.2}, Vec3{-0.7, 1.9, 1.4}}) {
    Spec s = projection_spec(40);
    s.classification.opacity = {{0, 0.05}, {255, 0.6}};
    s.view.eye = eye;
    both_against(s, v, 1e-6, [&](const Ray& r) {
      const auto [t0, t1] = clip(r, grid_box(v));
      if (!(t1 > t0)) return 0.0;
      const double t = 0.5 * (t0 + t1);
      double sum = 0;
      for (int a = 0; a < 3; ++a) sum += r.origin[a] + t * r.direction[a];
      return -std::expm1(-(t1 - t0) * alpha(255 * sum / (3.0 * (n - 1))));
    }, "ramp");
  }
}

// Gaussian splatting against REG ray casting (VOXEL, step 1/4, AVERAGING) with the cubic
// B-spline, the Gaussian-like approximating filter, on a smooth Gaussian blob. With an
// opacity linear in the data and exponential correction both compute 1 - exp(-int kappa)
// of a smoothed field: the splats classify each voxel and add kappa_k times its footprint,
// which is the line integral of the linear classification of the Gaussian reconstruction,
// against that of the B-spline one. The two filters' variances (0.49 and 1/3 voxel^2)
// smooth the blob (sigma 4 voxels) a little differently (measured 2.7e-3 in opacity;
// asserted 1e-2); the colours follow the opacity (white).
TEST(RayComparison, GaussianSplattingMatchesBSplineRayCastingOnASmoothVolume) {
  const int n = 32;
  std::vector<float> values(std::size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = i - 15.2, y = j - 15.7, z = k - 15.5;
        values[std::size_t(i + n * (j + n * k))] = float(255 * std::exp(-(x * x + y * y + z * z) / (2 * 16.0)));
      }
  const Volume v({n, n, n}, std::move(values));
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 48;
  s.view.eye = {1.3, 0.9, 2.4};
  s.classification.opacity = {{0, 0}, {255, 0.3}};
  s.classification.color = {{0, 0, 0, 0}, {255, 0.3, 0.3, 0.3}};  // AS: white, associated
  s.color_lighting.opacity_correction = OpacityCorrection::Exponential;
  s.reconstruction.footprint.radius = 3;
  s.reconstruction.footprint.low_pass = false;
  const Frame splats = render(s, v);

  Spec r = s;
  r.algorithm.engine = Engine::Raycast;
  r.algorithm.preset.clear();
  r.reconstruction.footprint = {};
  r.reconstruction.sampling = {};
  r.reconstruction.sampling.pattern = SamplingPattern::Regular;
  r.reconstruction.sampling.step = 0.25;
  r.reconstruction.interpolation.kind = FilterKind::BSpline;
  r.color_lighting.composite_color = CompositeColor::Averaging;
  r.color_lighting.opacity_precision = OpacityPrecision::Float64;
  const Frame rays = raycast::render(r, v);
  double worst = 0;
  for (std::size_t p = 0; p < splats.image.pixels().size(); ++p) {
    const Rgba a = splats.image.pixels()[p], b = rays.image.pixels()[p];
    worst = std::max(worst, double(std::fabs(a.a - b.a)));
    EXPECT_NEAR(a.r, a.a, 1e-6);
  }
  EXPECT_LT(worst, 1e-2);
}

}  // namespace
}  // namespace dvrdiff::splat
