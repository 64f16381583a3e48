// The screen footprint of one truncated Gaussian voxel under a core Camera: the EWA ellipse
// (Zwicker et al. 2001) with the kernel's exact truncated line integral as its profile.
//
// A voxel at world point c on a grid of spacing s = (sx, sy, sz) is the kernel
// h(x) = g(S^-1 (x - c)), g the isotropic truncated Gaussian of `Gaussian` (sigma, radius R
// in index units), S = diag(s); its world covariance is Sigma = sigma^2 S^2. Along a ray
// o + t r (r unit, t world length) the index-space line is y0 + t e with e = S^-1 r, so
//
//     integral of h along the ray = F_R(r_perp) / |e|                                (exact)
//
// with F_R the isotropic truncated footprint (Gaussian::footprint) and r_perp the distance of
// the index-space line from the kernel's centre. For parallel views r_perp^2 is a quadratic
// form in the pixel offset q from the projected centre: r_perp^2 = sigma^2 q^T V^-1 q with
// V = J W Sigma W^T J^T the screen covariance (footprints/ewa.hpp). For perspective views the
// same form with J the Jacobian at the centre is EWA's local affine approximation (error
// O((sigma s / z)^2)). The low-pass filter replaces V by V + l I (l = 0.3 px^2 when
// footprint.low_pass is true) and multiplies by sqrt(det V / det(V + l I)), which keeps the
// splat's integral over the image; splats then never get narrower than sqrt(l) px.
//
// Normalised by the kernel's integral I (Gaussian::integral, index units^3), the footprint is
// the world length of material the voxel stands for along the pixel's ray:
//
//     length(q) = scale * F_R(r),  r^2 = q^T form q,  form = sigma^2 (V + l I)^-1,
//     scale = sqrt(det V / det(V + l I)) / (|S^-1 r_c| I)           (r_c: the centre's ray)
//
// Perspective rays diverge: the factor 1 / |S^-1 r| of the pixel's own ray direction r is
// exact and cheap, so a renderer multiplies by ray_norm / |S^-1 r(q)| (ray_norm = |S^-1 r_c|;
// inverse_ray_norm() gives 1 / |S^-1 r|). That leaves the conic's affine approximation,
// whose error falls as (sigma s / z)^2.
//
// so that the lengths of a constant field's voxels add up to the ray's chord (up to the
// kernel's lattice ripple, docs/footprints.md).
#pragma once

#include "pipeline/camera.hpp"
#include "footprints/ewa.hpp"
#include "footprints/gaussian.hpp"

namespace dvrdiff::footprints {

struct SplatShape {
  double x = 0, y = 0;  // projected centre, pixels (y = 0 at the top, centres at k + 0.5)
  double depth = 0;     // the centre's distance along its ray (Camera convention)
  Mat2 form{};          // r^2 (index units^2) = q^T form q for a pixel offset q
  double scale = 0;     // world length per unit of F_R
  double ray_norm = 1;  // |S^-1 r_c| of the centre's unit ray direction r_c
  double half_width = 0, half_height = 0;  // pixel half extents of the ellipse r = R
  bool visible = false;  // false: the kernel's support reaches the eye plane (perspective)

  // r^2 at the pixel offset (dx, dy).
  double r2(double dx, double dy) const noexcept {
    return form[0][0] * dx * dx + (form[0][1] + form[1][0]) * dx * dy + form[1][1] * dy * dy;
  }
};

class SplatGeometry {
 public:
  // `low_pass`: the screen-space variance added to V, pixels^2 (0: none).
  SplatGeometry(const Camera& camera, const Gaussian& kernel, const Vec3& spacing, double low_pass);

  // The footprint of the voxel centred at `world`. Parallel views: the same form, scale and
  // extents for every voxel (computed once). Perspective: per voxel; voxels whose support
  // is not wholly in front of the eye plane (centre depth <= R * max spacing) are not
  // visible.
  SplatShape shape(const Vec3& world) const noexcept;

  // The kernel's chord along `ray` (unit direction): the closest approach to the centre in
  // index space, t_mid, and the half-length of the chord through the radius-R ball at the
  // index distance sqrt(r2) (r2 < R^2), in world units along the ray.
  struct Chord {
    double t_mid = 0, half = 0;
  };
  Chord chord(const Ray& ray, const Vec3& world, double r2) const noexcept;

  // 1 / |S^-1 d| for a unit ray direction d (index units per world unit, inverted).
  double inverse_ray_norm(const Vec3& d) const noexcept;

  const EwaCamera& ewa() const noexcept { return ewa_; }
  const Gaussian& kernel() const noexcept { return kernel_; }
  double low_pass() const noexcept { return low_pass_; }
  bool perspective() const noexcept { return ewa_.perspective; }

 private:
  SplatShape compute(const Vec3& world, const Vec3& eye_point, const Vec3& ray_dir) const noexcept;

  EwaCamera ewa_;
  Gaussian kernel_;
  Vec3 spacing_, inverse_spacing_;
  Mat3 covariance_{};
  double low_pass_ = 0;
  double integral_ = 1;
  double centre_x_ = 0, centre_y_ = 0;  // the image centre, pixels
  double front_margin_ = 0;             // R * max spacing
  SplatShape parallel_{};               // parallel views: everything but the centre
};

}  // namespace dvrdiff::footprints
