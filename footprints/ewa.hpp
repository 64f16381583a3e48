// EWA resampling footprints of Gaussian voxels in pixel units (Zwicker, Pfister, van Baar &
// Gross, "EWA volume splatting", Vis 2001). The screen covariance is V = J W Sigma W^T J^T
// with W the world->eye rotation and J the local affine approximation of the projection at
// the voxel. The low-pass term follows the 3DGS convention (+0.3 px^2 on the diagonal)
// rather than Zwicker's unit-variance V^h = I; the variance is a parameter. docs/formulas.md §6.2.
#pragma once

#include "specs/spec.hpp"
#include "footprints/footprint.hpp"

namespace dvrdiff::footprints {

using Mat23 = std::array<std::array<double, 3>, 2>;

inline constexpr double kLowPassVariance = 0.3;  // px^2

// Eye space: x right, y down (as pixel rows), z forward, origin at the eye (perspective) or
// on the view plane (parallel). Pixel offsets are measured from the projected centre.
struct EwaCamera {
  Frame view{};      // W: rows right, down, forward (world unit vectors)
  Vec3 eye{0, 0, 0}; // world position of the eye-space origin
  bool perspective = false;
  double pixels_per_unit = 1.0;  // parallel: pixels per world unit
  double focal = 1.0;            // perspective: focal length in pixels, height/(2 tan(fov/2))
};

// The camera of a view with the given right, up (unit, world) and forward vectors.
EwaCamera ewa_camera(const Vec3& eye, const Vec3& forward, const Vec3& right, const Vec3& up,
                     bool perspective, double pixels_per_unit_or_focal);

// Sigma = sigma^2 diag(spacing^2): a kernel of sigma index units on a grid of that spacing.
Mat3 voxel_covariance(double sigma, const Vec3& spacing);

Vec3 to_eye(const EwaCamera& camera, const Vec3& world) noexcept;
// d(pixel)/d(eye) at the eye-space point p: parallel [[s,0,0],[0,s,0]]; perspective
// [[f/z, 0, -f x/z^2], [0, f/z, -f y/z^2]].
Mat23 projection_jacobian(const EwaCamera& camera, const Vec3& eye_point) noexcept;
// Pixels^2 per world unit^2 of the eye-space plane z = const through the point (|det J_xy|):
// the factor that carries a footprint's integral (index/world units) into pixel units.
double pixel_area_scale(const Mat23& jacobian) noexcept;

// V = J W Sigma W^T J^T in pixels^2 for a voxel centred at `world_centre`.
Mat2 screen_covariance(const Mat3& world_covariance, const EwaCamera& camera,
                       const Vec3& world_centre) noexcept;

// The resampling ellipse: V + low_pass I (pixels^2), its conic (inverse), the radius that
// bounds the ellipse q^T conic q <= cutoff^2 (cutoff * sqrt(largest eigenvalue)), the peak
// 1/(2 pi sqrt(det)) of the unit-integral Gaussian, and sqrt(det V / det(V + low_pass I)):
// multiplying an unnormalised exp(-q^T conic q / 2) by it keeps the splat's energy (the
// low-pass spreads the same integral over a larger area).
struct EwaEllipse {
  Mat2 covariance{};
  Mat2 conic{};
  double radius = 0;
  double peak = 0;
  double energy_compensation = 1;
  // peak * exp(-q^T conic q / 2): integrates to 1 over the pixel plane.
  double operator()(const Vec2& q) const noexcept;
  double smallest_sigma() const noexcept;  // sqrt of the smaller eigenvalue, pixels
  double largest_sigma() const noexcept;
};
EwaEllipse ewa_ellipse(const Mat2& covariance, double low_pass = kLowPassVariance,
                       double cutoff = 3.0);

// The low-pass variance a footprint spec asks for: kLowPassVariance, or 0 when disabled.
double low_pass_variance(const FootprintSpec& spec) noexcept;

// The eigenvalues (largest first) of a symmetric 2x2 matrix.
Vec2 eigenvalues(const Mat2& m) noexcept;

}  // namespace dvrdiff::footprints
