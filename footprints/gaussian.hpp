// Gaussian reconstruction kernels and their footprints in closed form (docs/formulas.md §6.1-6.2):
// the truncated isotropic Gaussian of splatting (Westover 1990) and the anisotropic Gaussian
// of EWA (Zwicker et al. 2001). Kernels here are unnormalised (peak 1); divide by integral()
// or by the lattice mean for reconstruction. Index (voxel) units throughout.
#pragma once

#include "specs/spec.hpp"
#include "footprints/footprint.hpp"

namespace dvrdiff::footprints {

// h(x) = exp(-|x|^2 / (2 sigma^2)) for |x| <= radius, 0 outside.
struct Gaussian {
  double sigma = 0.7;
  double radius = 2.0;

  double eval_r2(double r2) const noexcept;
  double eval(const Vec3& x) const noexcept {
    return eval_r2(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  }
  // The line integral of h along any direction at distance r from the centre (exact):
  // exp(-r^2/(2 s^2)) sqrt(2 pi) s erf(sqrt(R^2 - r^2) / (sqrt2 s)) for r < R, else 0.
  double footprint(double r) const noexcept;
  double footprint_r2(double r2) const noexcept;
  // The same for the untruncated Gaussian: sqrt(2 pi) s exp(-r^2/(2 s^2)).
  double footprint_untruncated(double r) const noexcept;
  // The integral of h over R^3 (exact): (2 pi)^{3/2} s^3 [erf(a/sqrt2) - sqrt(2/pi) a e^{-a^2/2}],
  // a = R/s. Untruncated: (2 pi)^{3/2} s^3.
  double integral() const noexcept;
  double integral_untruncated() const noexcept;
};

// The Gaussian of a footprint spec (sigma and radius, voxel units).
Gaussian gaussian(const FootprintSpec& spec);

// sum_j h(x - j) over the integer lattice j in Z^3: the reconstruction of the constant 1 by
// the unnormalised kernel.
double lattice_sum(const Gaussian& g, const Vec3& x) noexcept;

// The lattice sum over the unit cell, on an n^3 grid of offsets: its mean (the normaliser of
// h, so that h / mean reconstructs a constant), and the ripple max |sum/mean - 1|.
// The exact mean is integral() (the cell average of a lattice sum is the kernel's integral),
// so h / integral() is the normalised kernel. Untruncated the ripple is <= 6 exp(-2 pi^2 s^2)
// to first order (Poisson summation): 3.8e-4 at s = 0.7. Measured with truncation: s = 0.7,
// R = 3: 3.4e-4; s = 0.6, R = 2: 0.5 %; s = 0.7, R = 2: 1.5 %; s = 1, R = 2: 5.5 %.
struct LatticeStats {
  double mean = 0;
  double ripple = 0;
};
LatticeStats lattice_stats(const Gaussian& g, int n = 8);

// A 3-D Gaussian exp(-x^T C^{-1} x / 2) (C the covariance) integrated along the direction d,
// the third row of `frame`: exp(-q^T V^{-1} q / 2) * scale at the offset q = (u.x, v.x).
// V is the upper-left 2x2 block of frame C frame^T (the marginal: the inverse of the Schur
// complement of the precision matrix), scale = sqrt(2 pi det C / det V) = sqrt(2 pi / d^T C^-1 d).
struct ProjectedGaussian {
  Mat2 covariance{};
  double scale = 0;
  double operator()(const Vec2& q) const noexcept;
};
ProjectedGaussian project_gaussian(const Mat3& covariance, const Frame& frame);

}  // namespace dvrdiff::footprints
