#include "footprints/splat_footprint.hpp"
#include "base/vec_math.hpp"

#include <algorithm>
#include <cmath>

namespace dvrdiff::footprints {
namespace {


}  // namespace

SplatGeometry::SplatGeometry(const Camera& camera, const Gaussian& kernel, const Vec3& spacing,
                             double low_pass)
    : ewa_(ewa_camera(camera.eye(), camera.forward(), camera.right(), camera.up(),
                      camera.perspective(), camera.pixel_scale())),
      kernel_(kernel), spacing_(spacing), low_pass_(low_pass) {
  for (int a = 0; a < 3; ++a) inverse_spacing_[a] = 1.0 / spacing[a];
  covariance_ = voxel_covariance(kernel.sigma, spacing);
  integral_ = kernel.integral();
  centre_x_ = 0.5 * camera.width();
  centre_y_ = 0.5 * camera.height();
  front_margin_ = kernel.radius * std::max({spacing[0], spacing[1], spacing[2]});
  if (!ewa_.perspective) parallel_ = compute(camera.eye(), {0, 0, 0}, camera.forward());
}

SplatShape SplatGeometry::compute(const Vec3& world, const Vec3& p, const Vec3& r) const noexcept {
  SplatShape s;
  const Mat2 v = screen_covariance(covariance_, ewa_, world);
  Mat2 w = v;
  w[0][0] += low_pass_;
  w[1][1] += low_pass_;
  const double det_v = detail::determinant(v), det_w = detail::determinant(w);
  if (!(det_v > 0) || !(det_w > 0) || !std::isfinite(det_w)) return s;
  const double s2 = kernel_.sigma * kernel_.sigma;
  s.form = {{{s2 * w[1][1] / det_w, -s2 * w[0][1] / det_w}, {-s2 * w[1][0] / det_w, s2 * w[0][0] / det_w}}};
  const Vec3 e{r[0] * inverse_spacing_[0], r[1] * inverse_spacing_[1], r[2] * inverse_spacing_[2]};
  s.ray_norm = std::sqrt(dot(e, e));
  s.scale = std::sqrt(det_v / det_w) / (s.ray_norm * integral_);
  const double reach = kernel_.radius / kernel_.sigma;
  s.half_width = reach * std::sqrt(w[0][0]);
  s.half_height = reach * std::sqrt(w[1][1]);
  if (ewa_.perspective) {
    s.x = centre_x_ + ewa_.focal * p[0] / p[2];
    s.y = centre_y_ + ewa_.focal * p[1] / p[2];
    s.depth = std::sqrt(dot(p, p));
  } else {
    s.x = centre_x_ + ewa_.pixels_per_unit * p[0];
    s.y = centre_y_ + ewa_.pixels_per_unit * p[1];
    s.depth = p[2];
  }
  s.visible = std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.scale);
  return s;
}

SplatShape SplatGeometry::shape(const Vec3& world) const noexcept {
  const Vec3 p = to_eye(ewa_, world);
  if (!ewa_.perspective) {
    SplatShape s = parallel_;
    s.x = centre_x_ + ewa_.pixels_per_unit * p[0];
    s.y = centre_y_ + ewa_.pixels_per_unit * p[1];
    s.depth = p[2];
    s.visible = s.visible && std::isfinite(s.x) && std::isfinite(s.y);
    return s;
  }
  if (!(p[2] > front_margin_)) return {};  // the support reaches the eye plane
  const double n = std::sqrt(dot(p, p));
  const Vec3 d{world[0] - ewa_.eye[0], world[1] - ewa_.eye[1], world[2] - ewa_.eye[2]};
  return compute(world, p, {d[0] / n, d[1] / n, d[2] / n});
}

SplatGeometry::Chord SplatGeometry::chord(const Ray& ray, const Vec3& world, double r2) const noexcept {
  Vec3 y0, e;
  for (int a = 0; a < 3; ++a) {
    y0[a] = (ray.origin[a] - world[a]) * inverse_spacing_[a];
    e[a] = ray.direction[a] * inverse_spacing_[a];
  }
  const double ee = dot(e, e);
  Chord c;
  c.t_mid = -dot(y0, e) / ee;
  c.half = std::sqrt(std::max(0.0, kernel_.radius * kernel_.radius - r2) / ee);
  return c;
}

double SplatGeometry::inverse_ray_norm(const Vec3& d) const noexcept {
  const Vec3 e{d[0] * inverse_spacing_[0], d[1] * inverse_spacing_[1], d[2] * inverse_spacing_[2]};
  return 1.0 / std::sqrt(dot(e, e));
}

}  // namespace dvrdiff::footprints
