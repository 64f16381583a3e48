// Reference reconstruction for the raycast tests: 1-D kernels and a brute-force separable
// 3-D reconstruction that reads the grid through the boundary rule.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

#include "model/volume.hpp"

namespace dvrdiff::raycast::testing {

inline double tent(double x) {
  x = std::abs(x);
  return x < 1.0 ? 1.0 - x : 0.0;
}

// Catmull-Rom (tmf:0,1,3), docs/formulas.md §2.2.
inline double catmull_rom(double x) {
  x = std::abs(x);
  if (x < 1.0) return 1.5 * x * x * x - 2.5 * x * x + 1.0;
  if (x < 2.0) return -0.5 * x * x * x + 2.5 * x * x - 4.0 * x + 2.0;
  return 0.0;
}

// Uniform cubic B-spline (tmf:n,2,2).
inline double bspline(double x) {
  x = std::abs(x);
  if (x < 1.0) return 0.5 * x * x * x - x * x + 2.0 / 3.0;
  if (x < 2.0) return (2.0 - x) * (2.0 - x) * (2.0 - x) / 6.0;
  return 0.0;
}

// sum_ijk f_ijk k(px - i) k(py - j) k(pz - k) over the grid points within `radius`.
inline double reconstruct(const Volume& v, Boundary boundary,
                          const std::function<double(double)>& k, double radius, double px,
                          double py, double pz) {
  const auto lo = [radius](double p) { return static_cast<std::int64_t>(std::floor(p - radius)); };
  const auto hi = [radius](double p) { return static_cast<std::int64_t>(std::ceil(p + radius)); };
  double sum = 0.0;
  for (std::int64_t z = lo(pz); z <= hi(pz); ++z) {
    const double wz = k(pz - double(z));
    if (wz == 0.0) continue;
    for (std::int64_t y = lo(py); y <= hi(py); ++y) {
      const double wy = k(py - double(y));
      if (wy == 0.0) continue;
      for (std::int64_t x = lo(px); x <= hi(px); ++x) {
        const double wx = k(px - double(x));
        if (wx == 0.0) continue;
        sum += double(v.at(x, y, z, boundary)) * wx * wy * wz;
      }
    }
  }
  return sum;
}

// Trilinear in float, the way a renderer computes it (three levels of lerp).
inline float trilinear_float(const Volume& v, Boundary b, double px, double py, double pz) {
  const auto x0 = static_cast<std::int64_t>(std::floor(px));
  const auto y0 = static_cast<std::int64_t>(std::floor(py));
  const auto z0 = static_cast<std::int64_t>(std::floor(pz));
  const float fx = static_cast<float>(px - double(x0));
  const float fy = static_cast<float>(py - double(y0));
  const float fz = static_cast<float>(pz - double(z0));
  const auto lerp = [](float a, float c, float t) { return a + t * (c - a); };
  float c[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      c[dz][dy] = lerp(v.at(x0, y0 + dy, z0 + dz, b), v.at(x0 + 1, y0 + dy, z0 + dz, b), fx);
  return lerp(lerp(c[0][0], c[0][1], fy), lerp(c[1][0], c[1][1], fy), fz);
}

}  // namespace dvrdiff::raycast::testing
