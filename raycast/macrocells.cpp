#include "raycast/macrocells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "base/error.hpp"

namespace dvrdiff::raycast {
namespace {

std::int64_t macrocells_along(std::int64_t n, int size) {
  const std::int64_t cells = n - 1;
  return std::max<std::int64_t>(1, (cells + size - 1) / size);
}

// The index-space extent [x0, x1] of macrocell m on one axis.
std::array<double, 2> extent(std::int64_t m, std::int64_t n, std::int64_t count, int size,
                             DataLocation location) {
  double x0 = static_cast<double>(m * size);
  double x1 = static_cast<double>(std::min<std::int64_t>((m + 1) * size, n - 1));
  if (location == DataLocation::Voxel) {
    if (m == 0) x0 = -0.5;
    if (m == count - 1) x1 = static_cast<double>(n) - 0.5;
  }
  return {x0, x1};
}

std::int64_t clamp_index(std::int64_t i, std::int64_t n) {
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

// The window clamped to the grid, and whether it reaches outside.
struct ClampedWindow {
  std::array<std::int64_t, 3> lo, hi;
  bool outside = false;
};

ClampedWindow clamp_window(const GridWindow& w, const Dims& dims) {
  ClampedWindow c;
  for (int a = 0; a < 3; ++a) {
    if (w.lo[a] < 0 || w.hi[a] >= dims[a]) c.outside = true;
    c.lo[a] = clamp_index(w.lo[a], dims[a]);
    c.hi[a] = clamp_index(w.hi[a], dims[a]);
  }
  return c;
}

// Calls f(i, j, k) for every macrocell, in parallel over z slabs.
template <class F>
void for_each_macrocell(const MacrocellGrid& g, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, g.count[2]),
                    [&](const tbb::blocked_range<std::int64_t>& r) {
                      for (std::int64_t k = r.begin(); k != r.end(); ++k)
                        for (std::int64_t j = 0; j < g.count[1]; ++j)
                          for (std::int64_t i = 0; i < g.count[0]; ++i) f(i, j, k);
                    });
}

}  // namespace

Box MacrocellGrid::box(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
  const std::array<std::int64_t, 3> m{i, j, k};
  Box b;
  for (int a = 0; a < 3; ++a) {
    const auto e = extent(m[a], volume_dims[a], count[a], options.size, options.data_location);
    b.lo[a] = e[0];
    b.hi[a] = e[1];
  }
  return b;
}

Box MacrocellGrid::domain() const noexcept {
  Box b;
  const double half = options.data_location == DataLocation::Voxel ? 0.5 : 0.0;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = -half;
    b.hi[a] = static_cast<double>(volume_dims[a] - 1) + half;
  }
  return b;
}

GridWindow MacrocellGrid::window(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
  const Box b = box(i, j, k);
  const double r = options.kernel_radius;
  GridWindow w;
  for (int a = 0; a < 3; ++a) {
    if (options.kernel_zero_at_radius) {
      w.lo[a] = static_cast<std::int64_t>(std::floor(b.lo[a] - r)) + 1;
      w.hi[a] = static_cast<std::int64_t>(std::ceil(b.hi[a] + r)) - 1;
    } else {
      w.lo[a] = static_cast<std::int64_t>(std::ceil(b.lo[a] - r));
      w.hi[a] = static_cast<std::int64_t>(std::floor(b.hi[a] + r));
    }
  }
  return w;
}

MacrocellGrid build_macrocells(const Volume& volume, const MacrocellOptions& options) {
  if (options.size < 1)
    throw_spec_error("macrocell size " + std::to_string(options.size) + " (expected >= 1)");
  if (!(std::isfinite(options.kernel_radius) && options.kernel_radius > 0.0))
    throw_spec_error("macrocell kernel radius " + std::to_string(options.kernel_radius) +
                     " (expected a finite value > 0)");
  if (!(std::isfinite(options.overshoot) && options.overshoot >= 0.0))
    throw_spec_error("macrocell overshoot " + std::to_string(options.overshoot) +
                     " (expected a finite value >= 0)");
  const Dims& dims = volume.dims();
  if (volume.sample_count() < 1) throw_spec_error("macrocells: the volume is empty");

  MacrocellGrid g;
  g.volume_dims = dims;
  g.options = options;
  for (int a = 0; a < 3; ++a) g.count[a] = macrocells_along(dims[a], options.size);
  const auto n = static_cast<std::size_t>(g.count[0] * g.count[1] * g.count[2]);
  g.lo.assign(n, 0.0f);
  g.hi.assign(n, 0.0f);

  volume.visit([&](auto values) {
  for_each_macrocell(g, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const ClampedWindow w = clamp_window(g.window(i, j, k), dims);
    float lo = std::numeric_limits<float>::infinity();
    float hi = -lo;
    for (std::int64_t z = w.lo[2]; z <= w.hi[2]; ++z)
      for (std::int64_t y = w.lo[1]; y <= w.hi[1]; ++y) {
        const std::size_t row = volume.index(0, y, z);
        for (std::int64_t x = w.lo[0]; x <= w.hi[0]; ++x) {
          const float v = static_cast<float>(values[row + static_cast<std::size_t>(x)]);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    if (w.outside && options.boundary == Boundary::Zero) {
      lo = std::min(lo, 0.0f);
      hi = std::max(hi, 0.0f);
    }
    const double span = double(hi) - double(lo);
    double lo_d = double(lo) - options.overshoot * span;
    double hi_d = double(hi) + options.overshoot * span;
    const double pad = kRangePad * std::max(std::abs(lo_d), std::abs(hi_d));
    lo_d -= pad;
    hi_d += pad;
    // Round outward so that the float range contains the double one.
    float lo_f = static_cast<float>(lo_d);
    float hi_f = static_cast<float>(hi_d);
    if (double(lo_f) > lo_d) lo_f = std::nextafter(lo_f, -std::numeric_limits<float>::infinity());
    if (double(hi_f) < hi_d) hi_f = std::nextafter(hi_f, std::numeric_limits<float>::infinity());
    const std::size_t m = g.index(i, j, k);
    g.lo[m] = lo_f;
    g.hi[m] = hi_f;
  });
  });
  return g;
}

std::vector<std::uint8_t> occupancy(
    const MacrocellGrid& grid, const std::function<bool(float lo, float hi)>& range_has_opacity) {
  std::vector<std::uint8_t> occ(grid.cell_count(), 0);
  // Serial: the callback need not be thread-safe, and it runs once per macrocell.
  for (std::size_t m = 0; m < occ.size(); ++m)
    occ[m] = range_has_opacity(grid.lo[m], grid.hi[m]) ? 1 : 0;
  return occ;
}

std::vector<std::uint8_t> occupancy_from_opacity(const MacrocellGrid& grid,
                                                 std::span<const float> grid_opacity,
                                                 float outside_opacity) {
  const Dims& dims = grid.volume_dims;
  const auto points = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  if (grid_opacity.size() != points)
    throw_spec_error("macrocell occupancy: " + std::to_string(grid_opacity.size()) +
                     " opacities for " + std::to_string(points) + " grid points");
  std::vector<std::uint8_t> occ(grid.cell_count(), 0);
  const bool outside_counts = grid.options.boundary == Boundary::Zero && outside_opacity != 0.0f;
  for_each_macrocell(grid, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const ClampedWindow w = clamp_window(grid.window(i, j, k), dims);
    bool any = w.outside && outside_counts;
    for (std::int64_t z = w.lo[2]; z <= w.hi[2] && !any; ++z)
      for (std::int64_t y = w.lo[1]; y <= w.hi[1] && !any; ++y) {
        const auto row = static_cast<std::size_t>(dims[0] * (y + dims[1] * z));
        for (std::int64_t x = w.lo[0]; x <= w.hi[0]; ++x)
          if (grid_opacity[row + static_cast<std::size_t>(x)] != 0.0f) {
            any = true;
            break;
          }
      }
    occ[grid.index(i, j, k)] = any ? 1 : 0;
  });
  return occ;
}

double kernel_overshoot(const std::function<double(double)>& kernel, double radius) {
  if (!(std::isfinite(radius) && radius > 0.0))
    throw_spec_error("kernel overshoot: radius " + std::to_string(radius) +
                     " (expected a finite value > 0)");
  constexpr int kSteps = 4096;
  const auto reach = static_cast<std::int64_t>(std::ceil(radius)) + 1;
  // A(x) = sum_j |k(x - j)| over one period x in [0, 1]; the 3-D weights are products, so
  // their absolute sum is A(x) A(y) A(z) and (with sum 1) their negative part is
  // (A^3 - 1) / 2, largest where A is.
  double max_abs = 0.0, max_slope = 0.0, prev = 0.0;
  for (int s = 0; s <= kSteps; ++s) {
    const double x = double(s) / kSteps;
    double sum = 0.0, abs_sum = 0.0;
    for (std::int64_t j = -reach; j <= reach + 1; ++j) {
      const double w = kernel(x - double(j));
      sum += w;
      abs_sum += std::abs(w);
    }
    if (!(std::abs(sum - 1.0) <= 1e-6))
      throw_spec_error("kernel overshoot: the weights at x = " + std::to_string(x) + " sum to " +
                       std::to_string(sum) + " (expected a partition of unity)");
    max_abs = std::max(max_abs, abs_sum);
    if (s > 0) max_slope = std::max(max_slope, std::abs(abs_sum - prev) * kSteps);
    prev = abs_sum;
  }
  // Between two positions A can rise by at most slope * h / 2 above the larger end; take
  // a full step of slope as the margin, plus a little for rounding.
  const double a = max_abs + max_slope / kSteps + 1e-9;
  return (a * a * a - 1.0) / 2.0;
}

}  // namespace dvrdiff::raycast
