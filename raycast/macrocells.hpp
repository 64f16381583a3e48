// Macrocells: a coarse grid over the volume's cells that stores, per macrocell, the range
// of values a reconstruction filter can produce anywhere inside it. The ray caster's
// empty-space bounds (raycast/empty_space.hpp) are built from the macrocells whose range
// the transfer function maps to non-zero opacity. docs/empty-space.md has the rules.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::raycast {

// An axis-aligned box in the volume's index space (closed).
struct Box {
  Vec3 lo{0, 0, 0};
  Vec3 hi{0, 0, 0};
  friend bool operator==(const Box&, const Box&) = default;
};

// Inclusive ranges of grid-point indices per axis; may reach outside the grid, where the
// boundary rule answers.
struct GridWindow {
  std::array<std::int64_t, 3> lo{0, 0, 0};
  std::array<std::int64_t, 3> hi{0, 0, 0};
};

struct MacrocellOptions {
  int size = 8;                // macrocell edge in cells (reconstruction.macrocell_size)
  double kernel_radius = 1.0;  // R: the filter is zero outside (-R, R); nearest 0.5,
                               // trilinear 1, Catmull-Rom and B-spline 2
  // Whether k(-R) = k(R) = 0, as for every continuous kernel (tent, Catmull-Rom,
  // B-spline): then a grid point exactly R away is never read. The default, false, also
  // counts points exactly R away, which a kernel that jumps at its support's end reads
  // (the box of nearest, 1 on [-1/2, 1/2); Teem's tmf:n,n,1, 1/2 at x = -1). Set it from
  // the kernel: kernel_zero_at_radius = k(-R) == 0 && k(R) == 0.
  bool kernel_zero_at_radius = false;
  double overshoot = 0.0;  // ranges widen by overshoot * (max - min) on both sides:
                           // 0 for non-negative kernels, kernel_overshoot() otherwise
  DataLocation data_location = DataLocation::Cell;  // CELL [0,n-1]^3, VOXEL [-1/2,n-1/2]^3
  Boundary boundary = Boundary::Clamp;              // reads outside the grid
  friend bool operator==(const MacrocellOptions&, const MacrocellOptions&) = default;
};

// Relative padding added to every range so that float rounding in the renderer's
// reconstruction cannot step outside it: lo and hi move out by kRangePad * max(|lo|, |hi|).
inline constexpr double kRangePad = 1e-5;

struct MacrocellGrid {
  Dims volume_dims{0, 0, 0};
  Dims count{0, 0, 0};  // macrocells per axis: max(1, ceil((n - 1) / size))
  MacrocellOptions options;
  std::vector<float> lo, hi;  // per macrocell, x fastest: the reachable value range

  std::size_t cell_count() const noexcept { return lo.size(); }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return static_cast<std::size_t>(i + count[0] * (j + count[1] * k));
  }
  // The index-space region of macrocell (i,j,k): cells [m*size, min((m+1)*size, n-1)] per
  // axis; in the VOXEL model the first and last macrocell reach out to -1/2 and n-1/2.
  Box box(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept;
  // The model's domain: the union of all macrocell boxes.
  Box domain() const noexcept;
  // The grid points a sample anywhere in box(i,j,k) can read: per axis the integers j
  // with |x - j| <= R for some x in [x0, x1], i.e. ceil(x0 - R) ... floor(x1 + R); with
  // kernel_zero_at_radius, |x - j| < R, i.e. floor(x0 - R) + 1 ... ceil(x1 + R) - 1
  // (trilinear: exactly the corners of the macrocell's cells).
  GridWindow window(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept;
};

// Builds the ranges. Throws a Spec error for size < 1, kernel_radius <= 0 or a negative or
// non-finite overshoot. Runs in parallel over macrocells; the result does not depend on
// the thread count.
MacrocellGrid build_macrocells(const Volume& volume, const MacrocellOptions& options);

// Which macrocells can contribute (1) or are empty (0), for the DATA pipeline: the
// transfer function is asked once per macrocell whether any value in [lo, hi] has
// non-zero opacity. Never called per sample.
std::vector<std::uint8_t> occupancy(
    const MacrocellGrid& grid, const std::function<bool(float lo, float hi)>& range_has_opacity);

// Occupancy for the COLOR pipelines (classified at grid points, then interpolated): a
// macrocell is non-empty when any grid point of its window has non-zero opacity.
// `grid_opacity` holds one opacity per grid point (x fastest); window points outside the
// grid use the boundary rule: Clamp repeats the edge, Zero uses `outside_opacity` (the
// opacity the renderer gives a padded point). Throws when the size does not match.
std::vector<std::uint8_t> occupancy_from_opacity(const MacrocellGrid& grid,
                                                 std::span<const float> grid_opacity,
                                                 float outside_opacity = 0.0f);

// The overshoot of a separable 3-D reconstruction with the 1-D kernel `kernel` of radius
// `radius`: the largest total |negative weight| of the 3-D weights over all sample
// positions, so that the reconstruction stays in [min - o (max - min), max + o (max - min)]
// of the samples it reads. Computed from the kernel's weights at 4096 positions per unit
// interval, plus a Lipschitz margin for the positions in between. The kernel must be a
// partition of unity (sum of weights 1 within 1e-6; throws a Spec error otherwise).
// Catmull-Rom gives ((1 + 2/8)^3 - 1) / 2 = 0.4766 (plus the margin).
double kernel_overshoot(const std::function<double(double)>& kernel, double radius);

}  // namespace dvrdiff::raycast
