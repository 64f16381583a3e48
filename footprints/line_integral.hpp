// Footprints of separable piecewise-polynomial kernels k(x) k(y) k(z) (filters/filters.hpp:
// tent, Catmull-Rom, B-spline, any tmf kernel) by exact quadrature. Along a line the
// integrand is a polynomial of degree <= 3 * kernel degree between the parameters where a
// coordinate crosses a piece boundary; we split there and use Gauss-Legendre with
// n >= (3 degree + 1) / 2 points per piece, which is exact up to rounding (about 1e-15
// relative). Index (voxel) units.
#pragma once

#include <vector>

#include "filters/filters.hpp"
#include "footprints/footprint.hpp"

namespace dvrdiff::footprints {

// The n-point Gauss-Legendre rule on [-1, 1] (Newton on P_n; n in 1..64): exact for
// polynomials of degree <= 2n - 1.
struct GaussLegendre {
  std::vector<double> nodes, weights;
};
GaussLegendre gauss_legendre(int n);

// The smallest n for which gauss_legendre(n) integrates k(x) k(y) k(z) exactly along a line.
int exact_points(const Kernel& k) noexcept;

class LineIntegrator {
 public:
  // `points` = 0: exact_points(kernel).
  explicit LineIntegrator(Kernel kernel, int points = 0);

  // The integral of k(p_x) k(p_y) k(p_z) over p = origin + t d, t in R (d unit length).
  // Does not allocate (hot-loop safe).
  double integrate(const Vec3& origin, const Vec3& d) const noexcept;
  // The footprint at offset q in `frame` (rows u, v, d): origin = q0 u + q1 v (+ centre).
  double footprint(const Frame& frame, const Vec2& q, const Vec3& centre = {0, 0, 0}) const noexcept;

  const Kernel& kernel() const noexcept { return kernel_; }
  int points() const noexcept { return static_cast<int>(rule_.nodes.size()); }

 private:
  Kernel kernel_;
  GaussLegendre rule_;
};

}  // namespace dvrdiff::footprints
