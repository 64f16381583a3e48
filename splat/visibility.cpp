#include "splat/visibility.hpp"

#include <cmath>

namespace dvrdiff::splat {

std::vector<std::int64_t> outward_order(std::int64_t count, double eye) {
  std::vector<std::int64_t> order;
  order.reserve(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  // The interval holding the eye comes first, then the ones below it downwards, then the
  // ones above it upwards.
  const double m = std::floor(eye);
  const std::int64_t first = m < 0 ? -1 : (m >= double(count) ? count - 1 : std::int64_t(m));
  for (std::int64_t c = first; c >= 0; --c) order.push_back(c);
  for (std::int64_t c = first + 1; c < count; ++c) order.push_back(c);
  return order;
}

namespace {

// Fractional index of the eye along `axis` (lines at grid coordinates), or +-inf for
// parallel views.
double eye_index(const Volume& v, const Camera& camera, int axis) {
  if (!camera.perspective()) return camera.forward()[axis] >= 0 ? -INFINITY : INFINITY;
  const double e = camera.eye()[axis];
  const std::int64_t n = v.dims()[axis];
  if (n == 1) return e < v.coordinate(axis, 0) ? -INFINITY : INFINITY;
  std::int64_t i = 0;
  while (i + 2 < n && v.coordinate(axis, i + 1) <= e) ++i;
  const double c0 = v.coordinate(axis, i), c1 = v.coordinate(axis, i + 1);
  return double(i) + (e - c0) / (c1 - c0);
}

AxisOrder order(const Volume& v, const Camera& camera, bool cells) {
  AxisOrder o;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t count = cells ? std::max<std::int64_t>(v.dims()[a] - 1, 0) : v.dims()[a];
    // Voxel c owns [c - 1/2, c + 1/2): shift the eye by a half.
    const double eye = eye_index(v, camera, a) + (cells ? 0.0 : 0.5);
    o[a] = outward_order(count, eye);
  }
  return o;
}

}  // namespace

AxisOrder cell_order(const Volume& volume, const Camera& camera) { return order(volume, camera, true); }
AxisOrder voxel_order(const Volume& volume, const Camera& camera) { return order(volume, camera, false); }

}  // namespace dvrdiff::splat
