#include "filters/reconstruct.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace dvrdiff {
namespace {

// A gradient's derivative and cross weights share one index range per axis (their union,
// padded with zero weights), so one pass over the samples serves all three components.
constexpr int kMaxExtent = 2 * kMaxKernelPieces;

// Reads inside the grid, no checks (the caller checked the whole block), in the samples'
// stored type (every one exact as a double).
template <class T>
struct InteriorFetch {
  const T* base;
  std::int64_t sy, sz;
  double operator()(int a, int b, int c) const noexcept { return double(base[a + b * sy + c * sz]); }
};

// Reads that may leave the grid, answered by the boundary rule.
struct BoundedFetch {
  const Volume* volume;
  std::int64_t i0, j0, k0;
  Boundary boundary;
  double operator()(int a, int b, int c) const noexcept {
    return volume->at(i0 + a, j0 + b, k0 + c, boundary);
  }
};

bool block_inside(const Volume& v, const std::int64_t lo[3], int n) noexcept {
  const Dims& d = v.dims();
  for (int a = 0; a < 3; ++a)
    if (lo[a] < 0 || lo[a] + n > d[a]) return false;
  return true;
}

// Calls body(fetch) with the fetch that fits the block [lo, lo + n)^3.
template <class Body>
auto with_fetch(const Volume& v, const std::int64_t lo[3], int n, Boundary boundary,
                Body&& body) noexcept {
  if (block_inside(v, lo, n)) {
    return v.visit([&](auto samples) {
      using T = typename decltype(samples)::value_type;
      const InteriorFetch<std::remove_const_t<T>> f{samples.data() + v.index(lo[0], lo[1], lo[2]), v.dims()[0],
                                                    v.dims()[0] * v.dims()[1]};
      return body(f);
    });
  }
  const BoundedFetch f{&v, lo[0], lo[1], lo[2], boundary};
  return body(f);
}

// sum_c wz[c] sum_b wy[b] sum_a wx[a] f(a,b,c). P > 0 fixes the extent at compile time (the
// loops unroll); P == 0 uses n. Both do the same operations in the same order.
template <int P, class Fetch>
double convolve_value(int n, const double* wx, const double* wy, const double* wz,
                      const Fetch& f) noexcept {
  const int N = P > 0 ? P : n;
  double sum = 0.0;
  for (int c = 0; c < N; ++c) {
    double sy = 0.0;
    for (int b = 0; b < N; ++b) {
      double sx = 0.0;
      for (int a = 0; a < N; ++a) sx += wx[a] * f(a, b, c);
      sy += wy[b] * sx;
    }
    sum += wz[c] * sy;
  }
  return sum;
}

struct AxisWeights {
  double d[kMaxExtent];  // derivative kernel
  double c[kMaxExtent];  // cross kernel
};

template <int P, class Fetch>
std::array<double, 3> convolve_gradient(int n, const AxisWeights& X, const AxisWeights& Y,
                                        const AxisWeights& Z, const Fetch& f) noexcept {
  const int N = P > 0 ? P : n;
  double gx = 0.0, gy = 0.0, gz = 0.0;
  for (int c = 0; c < N; ++c) {
    double px = 0.0, py = 0.0, pz = 0.0;
    for (int b = 0; b < N; ++b) {
      double sd = 0.0, sc = 0.0;
      for (int a = 0; a < N; ++a) {
        const double v = f(a, b, c);
        sd += X.d[a] * v;
        sc += X.c[a] * v;
      }
      px += Y.c[b] * sd;
      py += Y.d[b] * sc;
      pz += Y.c[b] * sc;
    }
    gx += Z.c[c] * px;
    gy += Z.c[c] * py;
    gz += Z.d[c] * pz;
  }
  return {gx, gy, gz};
}

template <int P>
float value_with(const Volume& v, const double (&w)[3][kMaxKernelPieces],
                 const std::int64_t lo[3], int n, Boundary boundary) noexcept {
  return with_fetch(v, lo, n, boundary, [&](const auto& f) {
    return static_cast<float>(convolve_value<P>(n, w[0], w[1], w[2], f));
  });
}

template <int P>
std::array<float, 3> gradient_with(const Volume& v, const AxisWeights (&w)[3],
                                   const std::int64_t lo[3], int n, Boundary boundary) noexcept {
  return with_fetch(v, lo, n, boundary, [&](const auto& f) {
    const std::array<double, 3> g = convolve_gradient<P>(n, w[0], w[1], w[2], f);
    return std::array<float, 3>{static_cast<float>(g[0]), static_cast<float>(g[1]),
                                static_cast<float>(g[2])};
  });
}

float value_impl(const Volume& v, const Kernel& k, const Vec3& p, Boundary boundary,
                 bool fast) noexcept {
  DVRDIFF_DCHECK(k.pieces >= 1 && k.pieces <= kMaxKernelPieces);
  double w[3][kMaxKernelPieces];
  std::int64_t lo[3];
  for (int a = 0; a < 3; ++a) {
    DVRDIFF_DCHECK(std::isfinite(p[a]) && std::fabs(p[a]) < 1e9);
    lo[a] = k.weights(p[a], w[a]);
  }
  const int n = k.pieces;
  if (fast) {
    switch (n) {
      case 1: return value_with<1>(v, w, lo, n, boundary);
      case 2: return value_with<2>(v, w, lo, n, boundary);
      case 3: return value_with<3>(v, w, lo, n, boundary);
      case 4: return value_with<4>(v, w, lo, n, boundary);
      case 6: return value_with<6>(v, w, lo, n, boundary);
      case 8: return value_with<8>(v, w, lo, n, boundary);
      default: break;
    }
  }
  return value_with<0>(v, w, lo, n, boundary);
}

std::array<float, 3> gradient_impl(const Volume& v, const Kernel& deriv, const Kernel& cross,
                                   const Vec3& p, Boundary boundary, bool fast) noexcept {
  DVRDIFF_DCHECK(deriv.pieces >= 1 && deriv.pieces <= kMaxKernelPieces);
  DVRDIFF_DCHECK(cross.pieces >= 1 && cross.pieces <= kMaxKernelPieces);
  AxisWeights w[3];
  std::int64_t lo[3];
  std::int64_t hi[3];
  int jd[3], jc[3];
  double wd[3][kMaxKernelPieces], wc[3][kMaxKernelPieces];
  int n = 0;
  for (int a = 0; a < 3; ++a) {
    DVRDIFF_DCHECK(std::isfinite(p[a]) && std::fabs(p[a]) < 1e9);
    jd[a] = deriv.weights(p[a], wd[a]);
    jc[a] = cross.weights(p[a], wc[a]);
    lo[a] = std::min(jd[a], jc[a]);
    hi[a] = std::max(jd[a] + deriv.pieces, jc[a] + cross.pieces);
    n = std::max(n, static_cast<int>(hi[a] - lo[a]));
  }
  DVRDIFF_DCHECK(n <= kMaxExtent);
  for (int a = 0; a < 3; ++a) {
    std::fill(w[a].d, w[a].d + n, 0.0);
    std::fill(w[a].c, w[a].c + n, 0.0);
    std::copy(wd[a], wd[a] + deriv.pieces, w[a].d + (jd[a] - lo[a]));
    std::copy(wc[a], wc[a] + cross.pieces, w[a].c + (jc[a] - lo[a]));
  }
  if (fast) {
    switch (n) {
      case 2: return gradient_with<2>(v, w, lo, n, boundary);
      case 3: return gradient_with<3>(v, w, lo, n, boundary);
      case 4: return gradient_with<4>(v, w, lo, n, boundary);
      case 5: return gradient_with<5>(v, w, lo, n, boundary);
      case 6: return gradient_with<6>(v, w, lo, n, boundary);
      case 8: return gradient_with<8>(v, w, lo, n, boundary);
      default: break;
    }
  }
  return gradient_with<0>(v, w, lo, n, boundary);
}

// Linear weights on one axis for nodes at integer + offset: returns the first node index m
// (node position m + offset) and its weight 1 - t; the next node gets t.
std::int64_t linear_node(double x, double offset, double& t) noexcept {
  const double u = x - offset;
  const double fl = std::floor(u);
  t = u - fl;
  return static_cast<std::int64_t>(fl);
}

}  // namespace

float reconstruct_value(const Volume& volume, const Kernel& kernel, const Vec3& p,
                        Boundary boundary) noexcept {
  return value_impl(volume, kernel, p, boundary, true);
}

std::array<float, 3> reconstruct_gradient(const Volume& volume, const Kernel& deriv,
                                          const Kernel& cross, const Vec3& p,
                                          Boundary boundary) noexcept {
  return gradient_impl(volume, deriv, cross, p, boundary, true);
}

std::array<float, 3> centdiff_gradient_trilinear(const Volume& volume, const Vec3& p,
                                                 double scale, Boundary boundary) noexcept {
  double t[3];
  std::int64_t c0[3];
  for (int a = 0; a < 3; ++a) c0[a] = linear_node(p[a], 0.0, t[a]);
  // The stencils of the 8 corners span [c0 - 1, c0 + 2] on every axis.
  const std::int64_t lo[3] = {c0[0] - 1, c0[1] - 1, c0[2] - 1};
  return with_fetch(volume, lo, 4, boundary, [&](const auto& f) {
    double g[3] = {0.0, 0.0, 0.0};
    for (int c = 1; c <= 2; ++c) {
      const double wz = c == 1 ? 1.0 - t[2] : t[2];
      for (int b = 1; b <= 2; ++b) {
        const double wy = b == 1 ? 1.0 - t[1] : t[1];
        for (int a = 1; a <= 2; ++a) {
          const double w = (a == 1 ? 1.0 - t[0] : t[0]) * wy * wz;
          g[0] += w * (scale * (f(a + 1, b, c) - f(a - 1, b, c)));
          g[1] += w * (scale * (f(a, b + 1, c) - f(a, b - 1, c)));
          g[2] += w * (scale * (f(a, b, c + 1) - f(a, b, c - 1)));
        }
      }
    }
    return std::array<float, 3>{static_cast<float>(g[0]), static_cast<float>(g[1]),
                                static_cast<float>(g[2])};
  });
}

std::array<float, 3> interdiff_gradient(const Volume& volume, const Vec3& p,
                                        Boundary boundary) noexcept {
  // Per axis: the two integer nodes (cross axes) and the two half-integer nodes (the
  // component's own axis; node o + 1/2 holds f(o + 1) - f(o)), as offsets from lo, with their
  // linear weights. floor(p - 1/2) is floor(p) or floor(p) - 1, so reads span [lo, lo + 3].
  std::int64_t lo[3];
  int oi[3][2], oh[3][2];
  double wi[3][2], wh[3][2];
  for (int a = 0; a < 3; ++a) {
    double ti, th;
    const std::int64_t ni = linear_node(p[a], 0.0, ti);
    const std::int64_t nh = linear_node(p[a], 0.5, th);
    lo[a] = ni - 1;
    for (int m = 0; m < 2; ++m) {
      oi[a][m] = static_cast<int>(ni + m - lo[a]);
      oh[a][m] = static_cast<int>(nh + m - lo[a]);
      wi[a][m] = m == 0 ? 1.0 - ti : ti;
      wh[a][m] = m == 0 ? 1.0 - th : th;
    }
  }
  return with_fetch(volume, lo, 4, boundary, [&](const auto& f) {
    double gx = 0.0, gy = 0.0, gz = 0.0;
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          {  // g_x at (oh_x[a] + 1/2, oi_y[b], oi_z[c])
            const int x = oh[0][a], y = oi[1][b], z = oi[2][c];
            gx += wh[0][a] * wi[1][b] * wi[2][c] * (f(x + 1, y, z) - f(x, y, z));
          }
          {
            const int x = oi[0][a], y = oh[1][b], z = oi[2][c];
            gy += wi[0][a] * wh[1][b] * wi[2][c] * (f(x, y + 1, z) - f(x, y, z));
          }
          {
            const int x = oi[0][a], y = oi[1][b], z = oh[2][c];
            gz += wi[0][a] * wi[1][b] * wh[2][c] * (f(x, y, z + 1) - f(x, y, z));
          }
        }
    return std::array<float, 3>{static_cast<float>(gx), static_cast<float>(gy),
                                static_cast<float>(gz)};
  });
}

namespace detail {

float reconstruct_value_generic(const Volume& volume, const Kernel& kernel, const Vec3& p,
                                Boundary boundary) noexcept {
  return value_impl(volume, kernel, p, boundary, false);
}

std::array<float, 3> reconstruct_gradient_generic(const Volume& volume, const Kernel& deriv,
                                                  const Kernel& cross, const Vec3& p,
                                                  Boundary boundary) noexcept {
  return gradient_impl(volume, deriv, cross, p, boundary, false);
}

}  // namespace detail
}  // namespace dvrdiff
