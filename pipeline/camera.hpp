// Cameras: parallel and perspective, one ray through each pixel centre (or an N x N regular
// pattern of sub-pixel rays). Pixel (x, y) has y = 0 at the top; the image's x axis is
// forward x up. Parallel rays start on the plane through the eye perpendicular to the view
// direction, and t is the distance from that plane; perspective rays start at the eye.
#pragma once

#include <array>

#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

using Vec3d = std::array<double, 3>;

struct Ray {
  Vec3d origin;     // world
  Vec3d direction;  // world, unit length
};

// The principal axis of a view direction over a grid of `spacing`: the axis of the largest
// |forward_a| / spacing_a (the direction in index units), ties to the lower axis (x before y
// before z). Both engines slice, order and shear by it (the ray caster's VS planes, the
// object-order traversal and sheet buffers).
int principal_axis(const Vec3d& forward, const std::array<double, 3>& spacing) noexcept;

// The world-space box of a volume's grid points (the CELL model's domain).
struct Box {
  Vec3d lo, hi;
};
Box grid_box(const Volume& volume);
Box grid_box(const GridGeometry& grid);

class Camera {
 public:
  // `box` gives the frame of the view's bbox units.
  Camera(const ViewSpec& view, const Box& box, int width, int height);

  // The ray through image position (px, py) in pixels (pixel centres at x + 0.5).
  Ray ray(double px, double py) const noexcept;
  // The ray through the centre of sub-pixel (sx, sy) of an n x n pattern in pixel (x, y).
  Ray ray(int x, int y, int sx, int sy, int n) const noexcept {
    return ray(x + (sx + 0.5) / n, y + (sy + 0.5) / n);
  }

  bool perspective() const noexcept { return perspective_; }
  const Vec3d& eye() const noexcept { return eye_; }
  const Vec3d& forward() const noexcept { return forward_; }
  const Vec3d& right() const noexcept { return right_; }
  const Vec3d& up() const noexcept { return up_; }

  // Image size in pixels.
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  // The projection's scale (pixels are square): pixels per world unit on the view plane for
  // parallel views, the focal length in pixels (height / (2 tan(fov / 2))) for perspective
  // ones. With it the Jacobian of the projection at eye-space (x right, y down, z forward)
  // is [[s, 0, 0], [0, s, 0]] (parallel) or [[s/z, 0, -s x/z^2], [0, s/z, -s y/z^2]].
  double pixel_scale() const noexcept { return 0.5 * height_ / half_height_; }

 private:
  bool perspective_ = false;
  Vec3d eye_{}, forward_{}, right_{}, up_{};
  double half_width_ = 1, half_height_ = 1;  // parallel: world; perspective: tangents
  int width_ = 1, height_ = 1;
};

}  // namespace dvrdiff
