#include "footprints/ewa.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dvrdiff::footprints {

EwaCamera ewa_camera(const Vec3& eye, const Vec3& forward, const Vec3& right, const Vec3& up,
                     bool perspective, double scale) {
  EwaCamera c;
  c.eye = eye;
  c.view = {right, Vec3{-up[0], -up[1], -up[2]}, forward};
  c.perspective = perspective;
  (perspective ? c.focal : c.pixels_per_unit) = scale;
  return c;
}

Mat3 voxel_covariance(double sigma, const Vec3& s) {
  const double s2 = sigma * sigma;
  return {{{s2 * s[0] * s[0], 0, 0}, {0, s2 * s[1] * s[1], 0}, {0, 0, s2 * s[2] * s[2]}}};
}

Vec3 to_eye(const EwaCamera& c, const Vec3& w) noexcept {
  const Vec3 d{w[0] - c.eye[0], w[1] - c.eye[1], w[2] - c.eye[2]};
  Vec3 e{};
  for (int i = 0; i < 3; ++i) e[i] = c.view[i][0] * d[0] + c.view[i][1] * d[1] + c.view[i][2] * d[2];
  return e;
}

Mat23 projection_jacobian(const EwaCamera& c, const Vec3& p) noexcept {
  if (!c.perspective) {
    const double s = c.pixels_per_unit;
    return {{{s, 0, 0}, {0, s, 0}}};
  }
  const double f = c.focal, z = p[2];
  return {{{f / z, 0, -f * p[0] / (z * z)}, {0, f / z, -f * p[1] / (z * z)}}};
}

double pixel_area_scale(const Mat23& j) noexcept {
  return std::fabs(j[0][0] * j[1][1] - j[0][1] * j[1][0]);
}

Mat2 screen_covariance(const Mat3& sigma, const EwaCamera& c, const Vec3& centre) noexcept {
  const Mat23 j = projection_jacobian(c, to_eye(c, centre));
  // T = J W (2x3), V = T Sigma T^T.
  Mat23 t{};
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) t[r][k] += j[r][m] * c.view[m][k];
  Mat2 v{};
  for (int r = 0; r < 2; ++r)
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) v[r][s] += t[r][k] * sigma[k][m] * t[s][m];
  return v;
}

Vec2 eigenvalues(const Mat2& m) noexcept {
  const double mid = 0.5 * (m[0][0] + m[1][1]);
  const double half = 0.5 * (m[0][0] - m[1][1]);
  const double rad = std::sqrt(half * half + m[0][1] * m[1][0]);
  return {mid + rad, mid - rad};
}

EwaEllipse ewa_ellipse(const Mat2& v, double low_pass, double cutoff) {
  EwaEllipse e;
  e.covariance = v;
  e.covariance[0][0] += low_pass;
  e.covariance[1][1] += low_pass;
  const double det = detail::determinant(e.covariance);
  e.conic = {{{e.covariance[1][1] / det, -e.covariance[0][1] / det},
              {-e.covariance[1][0] / det, e.covariance[0][0] / det}}};
  e.radius = cutoff * std::sqrt(eigenvalues(e.covariance)[0]);
  e.peak = 1.0 / (2 * std::numbers::pi * std::sqrt(det));
  const double det_v = detail::determinant(v);
  e.energy_compensation = det_v > 0 ? std::sqrt(det_v / det) : 0.0;
  return e;
}

double EwaEllipse::operator()(const Vec2& q) const noexcept {
  const double p = conic[0][0] * q[0] * q[0] + (conic[0][1] + conic[1][0]) * q[0] * q[1] +
                   conic[1][1] * q[1] * q[1];
  return peak * std::exp(-0.5 * p);
}

double EwaEllipse::smallest_sigma() const noexcept {
  return std::sqrt(std::max(0.0, eigenvalues(covariance)[1]));
}
double EwaEllipse::largest_sigma() const noexcept { return std::sqrt(eigenvalues(covariance)[0]); }

double low_pass_variance(const FootprintSpec& spec) noexcept {
  return spec.low_pass ? kLowPassVariance : 0.0;
}

}  // namespace dvrdiff::footprints
