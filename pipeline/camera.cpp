#include "pipeline/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/vec_math.hpp"

namespace dvrdiff {

Box grid_box(const Volume& v) { return grid_box(v.geometry()); }

Box grid_box(const GridGeometry& v) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = v.coordinate(a, 0);
    b.hi[a] = v.coordinate(a, v.dims[a] - 1);
  }
  return b;
}

Camera::Camera(const ViewSpec& view, const Box& box, int width, int height)
    : perspective_(view.projection == Projection::Perspective), width_(width), height_(height) {
  double scale = 1.0;
  Vec3d centre{0, 0, 0};
  if (view.units == ViewUnits::Bbox) {
    for (int a = 0; a < 3; ++a) {
      centre[a] = 0.5 * (box.lo[a] + box.hi[a]);
      scale = a == 0 ? box.hi[a] - box.lo[a] : std::max(scale, box.hi[a] - box.lo[a]);
    }
    if (!(scale > 0)) scale = 1.0;  // a single grid point
  }
  auto place = [&](const Vec3d& p) {
    if (view.units == ViewUnits::World) return p;
    return Vec3d{centre[0] + (p[0] - 0.5) * scale, centre[1] + (p[1] - 0.5) * scale,
                 centre[2] + (p[2] - 0.5) * scale};
  };
  eye_ = place(view.eye);
  forward_ = unit(difference(place(view.look_at), eye_));
  right_ = unit(cross(forward_, view.up));
  up_ = cross(right_, forward_);
  const double aspect = double(width) / double(height);
  if (perspective_) {
    half_height_ = std::tan(0.5 * view.fov * std::numbers::pi / 180.0);
  } else {
    half_height_ = 0.5 * view.parallel_extent * (view.units == ViewUnits::Bbox ? scale : 1.0);
  }
  half_width_ = half_height_ * aspect;
}

Ray Camera::ray(double px, double py) const noexcept {
  const double u = (2.0 * px / width_ - 1.0) * half_width_;
  const double v = (1.0 - 2.0 * py / height_) * half_height_;
  Ray r;
  if (perspective_) {
    r.origin = eye_;
    r.direction = unit({forward_[0] + u * right_[0] + v * up_[0],
                        forward_[1] + u * right_[1] + v * up_[1],
                        forward_[2] + u * right_[2] + v * up_[2]});
  } else {
    r.origin = {eye_[0] + u * right_[0] + v * up_[0], eye_[1] + u * right_[1] + v * up_[1],
                eye_[2] + u * right_[2] + v * up_[2]};
    r.direction = forward_;
  }
  return r;
}

int principal_axis(const Vec3d& forward, const std::array<double, 3>& spacing) noexcept {
  int best = 0;
  double m = -1;
  for (int a = 0; a < 3; ++a) {
    const double c = std::fabs(forward[a]) / spacing[a];
    if (c > m) m = c, best = a;
  }
  return best;
}

}  // namespace dvrdiff
