// Empty-space bounds: the non-empty macrocells of a MacrocellGrid as boxes in an Intel
// Embree 3 scene, and per ray the sorted, merged parameter intervals where any of them
// lies. The ray caster samples only inside these intervals; skipping the rest never
// changes an image (docs/empty-space.md states why, and the epsilon that makes it so).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/enum_table.hpp"
#include "raycast/macrocells.hpp"

namespace dvrdiff::raycast {

// A ray in the volume's index space: p(t) = origin + t * direction. The direction need not
// be unit length (t is the caller's parameter, usually world distance); both must be
// finite.
struct Ray {
  Vec3 origin{0, 0, 0};
  Vec3 direction{0, 0, 1};
};

// A closed parameter interval [t0, t1] along a ray.
struct Interval {
  double t0 = 0;
  double t1 = 0;
  friend bool operator==(const Interval&, const Interval&) = default;
};

// How Embree finds the boxes a ray meets (see docs/empty-space.md for the measurements).
enum class EmptySpaceMethod { UserBoxes, Triangles };
inline constexpr EnumEntry<EmptySpaceMethod> kEmptySpaceMethods[] = {
    {EmptySpaceMethod::UserBoxes, "user_boxes",
     "user geometry: the intersect callback records each box's interval and rejects the hit"},
    {EmptySpaceMethod::Triangles, "triangles",
     "12 triangles per box: an intersection filter collects every hit and rejects it"},
};

// Whether non-empty macrocells are merged into fewer, larger boxes before the scene build.
enum class BoxMerge { None, XRuns, Greedy };
inline constexpr EnumEntry<BoxMerge> kBoxMerges[] = {
    {BoxMerge::None, "none", "one box per non-empty macrocell"},
    {BoxMerge::XRuns, "x_runs", "one box per run of non-empty macrocells along x"},
    {BoxMerge::Greedy, "greedy", "x runs, then equal runs merged along y, then along z"},
};

// Every box grows by this much (index units, i.e. 1/1024 of a cell) on every side, so that
// rays grazing a face, edge or corner, and sample positions computed in float, are inside.
inline constexpr double kEmptySpaceEpsilon = 1.0 / 1024.0;

struct EmptySpaceOptions {
  EmptySpaceMethod method = EmptySpaceMethod::UserBoxes;
  BoxMerge merge = BoxMerge::Greedy;
  double epsilon = kEmptySpaceEpsilon;  // box widening, index units (> 0)
  bool fast_paths = true;  // all_empty / none_empty answer without Embree (off: tests, bench)
  std::string device_config = {};  // rtcNewDevice configuration string, e.g. "threads=2"
};

class EmptySpaceBounds {
 public:
  // `occupied` has one entry per macrocell (MacrocellGrid::index order): non-zero means
  // the macrocell can contribute. Builds the Embree scene; throws an Internal Error on
  // Embree's first error and a Spec error when `occupied` has the wrong size or the
  // epsilon is not > 0.
  EmptySpaceBounds(const MacrocellGrid& grid, std::span<const std::uint8_t> occupied,
                   const EmptySpaceOptions& options = {});
  ~EmptySpaceBounds();
  EmptySpaceBounds(EmptySpaceBounds&&) noexcept;
  EmptySpaceBounds& operator=(EmptySpaceBounds&&) noexcept;
  EmptySpaceBounds(const EmptySpaceBounds&) = delete;
  EmptySpaceBounds& operator=(const EmptySpaceBounds&) = delete;

  bool all_empty() const noexcept;   // no macrocell can contribute: no intervals at all
  bool none_empty() const noexcept;  // every macrocell can: one interval, the domain chord
  const EmptySpaceOptions& options() const noexcept;
  // The model's domain (MacrocellGrid::domain), not widened.
  const Box& domain() const noexcept;
  // The boxes in the scene, after merging and widened by the epsilon.
  std::span<const Box> boxes() const noexcept;

  // Replaces `out` with the sorted, disjoint intervals of [t_min, t_max] in which the ray
  // is inside some non-empty (widened) box. Intervals that touch or overlap are merged.
  // Thread-safe; each thread passes its own `out` (its capacity is reused, so a warm
  // buffer does not allocate). t_min may be -inf and t_max +inf.
  void intervals(const Ray& ray, double t_min, double t_max, std::vector<Interval>& out) const;
  // The same for several rays at once, in one Embree stream query (rtcIntersect1M) for
  // those that need the scene: each query's `out` gets exactly what intervals() gives for
  // it alone (tested). Rays that are neighbours (a tile's row) share Embree's traversal.
  struct Query {
    Ray ray;
    double t_min, t_max;
    std::vector<Interval>* out;
  };
  void intervals(std::span<const Query> queries) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The closed-box slab test of docs/formulas.md §11 (d_a == 0 tested exactly, so -0.0 is
// parallel too). Returns whether the line meets the box, with its [t0, t1].
bool slab_interval(const Box& box, const Vec3& origin, const Vec3& direction, double& t0,
                   double& t1) noexcept;

// Sorts and merges in place: afterwards the intervals are disjoint and increasing, and
// intervals that touched (t0 <= previous t1) are one.
void merge_intervals(std::vector<Interval>& intervals);

// `box` grown by `amount` on every side.
Box widened(const Box& box, double amount) noexcept;

}  // namespace dvrdiff::raycast
