// EWA ellipses: known screen covariances for axis views of isotropic and anisotropic grids,
// rotation invariance, the perspective scale f/z, the low-pass minimum width, and the
// covariance against the second moments of a densely sampled, projected 3-D Gaussian.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pipeline/camera.hpp"
#include "footprints/cell_projection.hpp"
#include "footprints/ewa.hpp"
#include "footprints/splat_footprint.hpp"

namespace dvrdiff::footprints {
namespace {

constexpr double kPi = std::numbers::pi;

// Parallel camera looking down -z from (0, 0, 10), 10 pixels per world unit.
EwaCamera axis_camera(bool perspective = false, double scale = 10.0) {
  return ewa_camera({0, 0, 10}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}, perspective, scale);
}

Vec3 rotate_about(const Vec3& v, const Vec3& axis, double angle) {
  // Rodrigues, axis unit length.
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
  const Vec3 x{axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2],
               axis[0] * v[1] - axis[1] * v[0]};
  Vec3 r{};
  for (int i = 0; i < 3; ++i) r[i] = v[i] * c + x[i] * s + axis[i] * d * (1 - c);
  return r;
}

TEST(Ewa, IsotropicAxisViewIsACircle) {
  const Mat2 v = screen_covariance(voxel_covariance(0.7, {1, 1, 1}), axis_camera(), {0.3, 0.2, 0});
  EXPECT_NEAR(v[0][0], 49.0, 1e-12);  // (sigma * pixels per unit)^2 = 7^2
  EXPECT_NEAR(v[1][1], 49.0, 1e-12);
  EXPECT_NEAR(v[0][1], 0.0, 1e-12);
  const EwaEllipse e = ewa_ellipse(v, 0.0, 3.0);
  EXPECT_NEAR(e.radius, 21.0, 1e-12);
  EXPECT_NEAR(e.smallest_sigma(), 7.0, 1e-12);
}

TEST(Ewa, AnisotropicSpacingGivesTheAxes) {
  const Mat3 c = voxel_covariance(0.5, {1, 2, 3});
  const Mat2 vz = screen_covariance(c, axis_camera(), {0, 0, 0});
  EXPECT_NEAR(vz[0][0], 25.0, 1e-12);   // (0.5 * 1 * 10)^2
  EXPECT_NEAR(vz[1][1], 100.0, 1e-12);  // (0.5 * 2 * 10)^2
  // Looking down -x with up = z: right = forward x up = +y, so screen x is y, screen y is -z.
  const EwaCamera cx = ewa_camera({10, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}, false, 10);
  const Mat2 vx = screen_covariance(c, cx, {0, 0, 0});
  EXPECT_NEAR(vx[0][0], 100.0, 1e-12);  // y spacing 2
  EXPECT_NEAR(vx[1][1], 225.0, 1e-12);  // z spacing 3
  EXPECT_NEAR(vx[0][1], 0.0, 1e-12);
}

TEST(Ewa, DeterminantIsRotationInvariant) {
  const Mat3 c = voxel_covariance(0.7, {1, 1.5, 2});
  // Rolling the camera about its view axis keeps the ellipse's area and eigenvalues.
  const Mat2 v0 = screen_covariance(c, axis_camera(), {0, 0, 0});
  for (double a : {0.3, 1.0, 2.2}) {
    const Vec3 right = rotate_about({1, 0, 0}, {0, 0, -1}, a);
    const Vec3 up = rotate_about({0, 1, 0}, {0, 0, -1}, a);
    const Mat2 v = screen_covariance(c, ewa_camera({0, 0, 10}, {0, 0, -1}, right, up, false, 10),
                                     {0, 0, 0});
    EXPECT_NEAR(detail::determinant(v), detail::determinant(v0), 1e-9);
    EXPECT_NEAR(v[0][0] + v[1][1], v0[0][0] + v0[1][1], 1e-9);
  }
  // An isotropic kernel has the same determinant from every direction.
  const Mat3 iso = voxel_covariance(0.7, {1, 1, 1});
  for (double a : {0.4, 1.3}) {
    const Vec3 fwd = rotate_about({0, 0, -1}, {0.6, 0.8, 0}, a);
    const Vec3 up = rotate_about({0, 1, 0}, {0.6, 0.8, 0}, a);
    const Vec3 right{fwd[1] * up[2] - fwd[2] * up[1], fwd[2] * up[0] - fwd[0] * up[2],
                     fwd[0] * up[1] - fwd[1] * up[0]};
    const Mat2 v = screen_covariance(iso, ewa_camera({0, 0, 0}, fwd, right, up, false, 10), {0, 0, 0});
    EXPECT_NEAR(detail::determinant(v), 49.0 * 49.0, 1e-8);
  }
}

TEST(Ewa, PerspectiveScaleAtTheCentreIsFocalOverDepth) {
  const double f = 400;
  const EwaCamera cam = axis_camera(true, f);
  for (double z : {2.0, 5.0, 10.0}) {
    const Vec3 centre{0, 0, 10 - z};  // on the axis, depth z
    const Mat2 v = screen_covariance(voxel_covariance(0.1, {1, 1, 1}), cam, centre);
    EXPECT_NEAR(std::sqrt(v[0][0]), 0.1 * f / z, 1e-12);
    EXPECT_NEAR(std::sqrt(v[1][1]), 0.1 * f / z, 1e-12);
    EXPECT_NEAR(pixel_area_scale(projection_jacobian(cam, to_eye(cam, centre))),
                (f / z) * (f / z), 1e-9);
  }
}

TEST(Ewa, LowPassKeepsSubPixelVoxelsVisible) {
  const EwaCamera cam = axis_camera(false, 0.01);  // a voxel covers 1/100 pixel
  const Mat2 v = screen_covariance(voxel_covariance(0.7, {1, 1, 1}), cam, {0, 0, 0});
  const EwaEllipse e = ewa_ellipse(v);
  EXPECT_GE(e.smallest_sigma(), 0.547);
  EXPECT_NEAR(e.smallest_sigma(), std::sqrt(0.3), 1e-3);
  EXPECT_LT(e.energy_compensation, 1e-3);  // the splat's energy is spread, not increased
  FootprintSpec spec;
  EXPECT_EQ(low_pass_variance(spec), kLowPassVariance);
  spec.low_pass = false;
  EXPECT_EQ(low_pass_variance(spec), 0.0);
}

TEST(Ewa, EllipseConicRadiusAndIntegral) {
  const Mat2 v{{{9.0, 2.5}, {2.5, 4.0}}};
  const EwaEllipse e = ewa_ellipse(v, 0.3, 3.0);
  // conic * covariance = I
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double p = e.conic[i][0] * e.covariance[0][j] + e.conic[i][1] * e.covariance[1][j];
      EXPECT_NEAR(p, i == j ? 1.0 : 0.0, 1e-14);
    }
  // Every point of the cutoff ellipse lies within the radius, and one touches it.
  double farthest = 0;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2 * kPi * k / 3600;
    const Vec2 d{std::cos(a), std::sin(a)};
    const double m = e.conic[0][0] * d[0] * d[0] + 2 * e.conic[0][1] * d[0] * d[1] +
                     e.conic[1][1] * d[1] * d[1];
    farthest = std::max(farthest, 3.0 / std::sqrt(m));
  }
  EXPECT_LE(farthest, e.radius * (1 + 1e-12));
  EXPECT_NEAR(farthest, e.radius, 1e-4 * e.radius);
  // The normalised ellipse integrates to 1 over the pixel plane; the compensated,
  // unnormalised one to the integral without the low-pass, 2 pi sqrt(det V).
  double s = 0, su = 0;
  const double h = 0.05;
  for (double y = -20; y < 20; y += h)
    for (double x = -20; x < 20; x += h) {
      s += e({x, y});
      su += e.energy_compensation * e({x, y}) / e.peak;
    }
  EXPECT_NEAR(s * h * h, 1.0, 1e-6);
  EXPECT_NEAR(su * h * h, 2 * kPi * std::sqrt(detail::determinant(v)), 1e-5);
}

TEST(Ewa, MatchesTheMomentsOfAProjectedGaussian) {
  // An anisotropic Gaussian off-axis under an oblique perspective view: sample it, project
  // every point exactly, and compare the pixel-space second moments with J W Sigma W^T J^T.
  const Mat3 c = voxel_covariance(0.05, {1, 2, 1.5});
  const Vec3 fwd = rotate_about({0, 0, -1}, {0.6, 0.8, 0}, 0.5);
  const Vec3 up = rotate_about({0, 1, 0}, {0.6, 0.8, 0}, 0.5);
  const Vec3 right{fwd[1] * up[2] - fwd[2] * up[1], fwd[2] * up[0] - fwd[0] * up[2],
                   fwd[0] * up[1] - fwd[1] * up[0]};
  const EwaCamera cam = ewa_camera({0, 0, 6}, fwd, right, up, true, 500);
  const Vec3 centre{0.9, -0.6, 0.4};
  const Mat2 v = screen_covariance(c, cam, centre);

  std::mt19937 rng(42);
  std::normal_distribution<double> n01;
  const int n = 400000;
  double m[2] = {0, 0}, s[3] = {0, 0, 0};
  auto pixel = [&](const Vec3& w) {
    const Vec3 e = to_eye(cam, w);
    return Vec2{cam.focal * e[0] / e[2], cam.focal * e[1] / e[2]};
  };
  for (int i = 0; i < n; ++i) {
    // c is diagonal: sample each axis.
    const Vec3 w{centre[0] + std::sqrt(c[0][0]) * n01(rng), centre[1] + std::sqrt(c[1][1]) * n01(rng),
                 centre[2] + std::sqrt(c[2][2]) * n01(rng)};
    const Vec2 p = pixel(w);
    m[0] += p[0];
    m[1] += p[1];
    s[0] += p[0] * p[0];
    s[1] += p[0] * p[1];
    s[2] += p[1] * p[1];
  }
  m[0] /= n;
  m[1] /= n;
  const double sxx = s[0] / n - m[0] * m[0], sxy = s[1] / n - m[0] * m[1],
               syy = s[2] / n - m[1] * m[1];
  const double scale = std::sqrt(v[0][0] * v[0][0] + 2 * v[0][1] * v[0][1] + v[1][1] * v[1][1]);
  const double diff = std::sqrt((sxx - v[0][0]) * (sxx - v[0][0]) +
                                2 * (sxy - v[0][1]) * (sxy - v[0][1]) +
                                (syy - v[1][1]) * (syy - v[1][1]));
  EXPECT_LT(diff / scale, 0.02);
  EXPECT_GT(std::fabs(v[0][1]), 0.05 * scale);  // the case is genuinely oblique
}

// SplatGeometry under a core Camera: in an axis view of an isotropic grid the footprint is
// the circle r^2 = (q / (k s))^2 (k pixels per world unit), its scale s / I, its centre the
// point's projection, its extents R k s, and the chord along a pixel's ray +-sqrt(R^2 - r^2) s.
TEST(SplatGeometry, AxisViewOfAnIsotropicGrid) {
  ViewSpec view;
  view.units = ViewUnits::World;
  view.eye = {2, 2, 20};
  view.look_at = {2, 2, 0};
  view.parallel_extent = 8;  // 64 px over 8 world units: k = 8
  const Camera camera(view, Box{{0, 0, 0}, {4, 4, 4}}, 64, 64);
  EXPECT_DOUBLE_EQ(camera.pixel_scale(), 8.0);
  const Gaussian g{0.7, 2.0};
  const double s = 0.5;
  const SplatGeometry geometry(camera, g, {s, s, s}, 0.0);
  const SplatShape shape = geometry.shape({2.5, 1.0, 3.0});
  ASSERT_TRUE(shape.visible);
  const ScreenDepth p = project_point(camera, {2.5, 1.0, 3.0});
  EXPECT_NEAR(shape.x, p.p.x, 1e-12);
  EXPECT_NEAR(shape.y, p.p.y, 1e-12);
  EXPECT_NEAR(shape.depth, p.depth, 1e-12);
  const double k = 8.0;
  EXPECT_NEAR(shape.form[0][0], 1 / (k * s * k * s), 1e-12);
  EXPECT_NEAR(shape.form[1][1], 1 / (k * s * k * s), 1e-12);
  EXPECT_NEAR(shape.form[0][1], 0.0, 1e-15);
  EXPECT_NEAR(shape.scale, s / g.integral(), 1e-15);
  EXPECT_NEAR(shape.half_width, g.radius * k * s, 1e-12);
  // The chord of the ray 1 px from the centre.
  const Ray ray = camera.ray(shape.x + 1.0, shape.y);
  const double r2 = shape.r2(1.0, 0.0);
  const auto chord = geometry.chord(ray, {2.5, 1.0, 3.0}, r2);
  EXPECT_NEAR(chord.t_mid, p.depth, 1e-12);
  EXPECT_NEAR(chord.half, std::sqrt(g.radius * g.radius - r2) * s, 1e-12);
  // The low-pass widens the splat by 0.3 px^2 and keeps its integral.
  const SplatGeometry soft(camera, g, {s, s, s}, 0.3);
  const SplatShape w = soft.shape({2.5, 1.0, 3.0});
  const double v = (g.sigma * k * s) * (g.sigma * k * s);
  EXPECT_NEAR(w.form[0][0], g.sigma * g.sigma / (v + 0.3), 1e-12);
  EXPECT_NEAR(w.scale, shape.scale * v / (v + 0.3), 1e-15);
}

// Perspective: voxels whose kernel reaches the eye plane are not visible.
TEST(SplatGeometry, PerspectiveSupportBehindTheEyeIsNotVisible) {
  ViewSpec view;
  view.projection = Projection::Perspective;
  view.units = ViewUnits::World;
  view.eye = {0, 0, 10};
  view.look_at = {0, 0, 0};
  const Camera camera(view, Box{{0, 0, 0}, {1, 1, 1}}, 32, 32);
  const SplatGeometry geometry(camera, Gaussian{0.7, 2.0}, {1, 1, 1}, 0.3);
  EXPECT_TRUE(geometry.shape({0, 0, 7.9}).visible);
  EXPECT_FALSE(geometry.shape({0, 0, 8.1}).visible);
  EXPECT_FALSE(geometry.shape({0, 0, 12}).visible);
}

}  // namespace
}  // namespace dvrdiff::footprints
