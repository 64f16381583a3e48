// What a footprint is. A splat's footprint is the line integral of a 3-D reconstruction kernel
// along the viewing direction, as a function of the 2-D offset q of the ray from the kernel's
// projected centre (Westover 1990; docs/formulas.md §6.1). The kinds live beside this file:
//   gaussian.*         truncated isotropic and anisotropic Gaussians, closed forms
//   line_integral.*    any separable piecewise-polynomial core Kernel, exact quadrature
//   table.*            footprints tabulated (radial by r^2, or 2-D) and their lookup error
//   ewa.*              EWA screen-space ellipses (Zwicker et al. 2001): pixel units
//   cell_projection.*  projected-cell polygons (coherent projection)
//
// Units: kernels, offsets and footprints are in index (voxel) units unless a name says
// otherwise; a footprint value has units of length (index units). ewa.* converts world-space
// covariances to pixels. See docs/footprints.md.
#pragma once

#include <array>

namespace dvrdiff::footprints {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;
using Mat2 = std::array<std::array<double, 2>, 2>;  // row-major: m[row][column]
using Mat3 = std::array<std::array<double, 3>, 3>;

// A footprint evaluated at a 2-D offset q: any callable double(const Vec2&) is one, e.g.
// [&](const Vec2& q) { return gaussian.footprint(std::hypot(q[0], q[1])); }.

// An orthonormal view frame: rows u (screen x), v (screen y) and d (the viewing direction),
// so that R x gives (u.x, v.x, d.x). Footprint offsets are (u.x, v.x).
using Frame = Mat3;

// A right-handed orthonormal frame whose third row is the unit vector d (any u, v).
Frame frame_from_direction(const Vec3& d);

namespace detail {
inline Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
inline Mat3 transpose(const Mat3& a) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}
inline double determinant(const Mat2& m) { return m[0][0] * m[1][1] - m[0][1] * m[1][0]; }
inline double determinant(const Mat3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}
}  // namespace detail

}  // namespace dvrdiff::footprints
