// Where a ray takes its samples: REG (a fixed step from the ray's entry or on global depth
// planes), CF (every crossing of a cell face, or only of faces perpendicular to the
// principal axis), VS (parallel slices, object- or view-aligned). All positions are the
// ray parameter t (world distance along the unit-length ray) inside [t_in, t_out].
#pragma once

#include <vector>

#include "pipeline/camera.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"
#include "raycast/empty_space.hpp"

namespace dvrdiff::raycast {

// REG's jitter: u in [0, 1) for one ray, a hash (splitmix64, chained) of the seed, the
// pixel (x, y) and the subpixel (sx, sy); the ray's lattice moves jitter * u * step.
double jitter_unit(int seed, int x, int y, int sx, int sy) noexcept;

// Per-frame sampling geometry.
class Sampler {
 public:
  // `grid` is the whole volume's (a brick-parallel render's ranks hold one brick of its
  // samples, and place every ray's positions over the whole grid).
  Sampler(const Spec& spec, const GridGeometry& grid, const Camera& camera);

  // The world box of the data location's domain (CELL: grid points; VOXEL: half a spacing
  // more on every side).
  const dvrdiff::Box& domain() const noexcept { return domain_; }
  // Clips the ray to the domain (t >= 0); false when it misses.
  bool clip(const dvrdiff::Ray& ray, double& t_in, double& t_out) const noexcept;
  // The sorted sample positions of the ray on [t_in, t_out] (appended to `out`, cleared
  // first). `with_ends` adds t_in and t_out (interval integration needs the whole chord).
  // `offset` (REG's jitter, >= 0) moves the lattice: from the entry it starts at
  // t_in + offset; on global planes every plane moves `offset` deeper.
  void positions(const dvrdiff::Ray& ray, double t_in, double t_out, bool with_ends,
                 std::vector<double>& out, double offset = 0.0) const;
  // REG from the entry: positions are t_in + k step, so the ones near given intervals can be
  // produced without the others. positions_near() emits, for each interval, the runs of
  // lattice positions whose intervals can touch it (with a margin), separated by NaN; every
  // emitted position equals the one positions() gives.
  bool random_access() const noexcept {
    return sampling_.pattern == SamplingPattern::Regular && sampling_.origin == RegularOrigin::Entry;
  }
  // Returns the number of lattice positions left out.
  std::size_t positions_near(double t_in, double t_out, bool with_ends,
                             const std::vector<Interval>& intervals, std::vector<double>& out) const;
  // The axis slices and principal-face sampling are perpendicular to.
  int principal_axis() const noexcept { return principal_; }
  // Smallest grid spacing: the voxel unit of step, spacing and opacity correction lengths.
  double voxel_unit() const noexcept { return unit_; }
  // Nominal distance between samples (REG step, VS spacing; CF: the voxel unit).
  double nominal_step() const noexcept { return nominal_step_; }

 private:
  void crossings(const dvrdiff::Ray& ray, int axis, const std::vector<double>& planes, double t_in,
                 double t_out, std::vector<double>& out) const;

  SamplingSpec sampling_;
  dvrdiff::Box domain_;
  std::array<std::vector<double>, 3> faces_;  // CF planes per axis (world)
  std::vector<double> slices_;                // VS object-aligned planes (world, principal axis)
  int principal_ = 2;
  double unit_ = 1.0;
  double nominal_step_ = 1.0;
  Vec3d eye_{}, forward_{};
  double first_depth_ = 0.0;  // VS view-aligned: depth of slice 0
};

}  // namespace dvrdiff::raycast
