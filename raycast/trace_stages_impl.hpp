// The stages of the ray caster's typed per-sample loop. Every choice that is fixed for a
// frame is a type here, so that the loop instantiated for a frame tests no frame-constant
// flag per sample (pbrt-v4 does the same with its samplers and integrators):
//
//   walk     where the positions come from: the REG lattice from the ray's entry stepped in
//            place (LatticeWalk), or any sampler's list of positions (ListWalk);
//   source   where a sample's colour and opacity come from: classified grid points read
//            through a code table (CodedVoxels<uint8_t|uint16_t>), stored per grid point
//            (StoredVoxels), or the general VolumeSampler::evaluate (GeneralSource);
//   rule     how a sample or an interval becomes a contribution: PointRule (SINGLE DISC /
//            CONST, one position each; in float when the constant is 1) or SegmentRule (the interval between two positions:
//            INTEG, or DISC / CONST with AVERAGING);
//   compositor  front to back at float32, float64 or uint8 opacity (FrontToBack<T, Q>).
//
// Each stage does exactly the arithmetic of the general loop (raycaster.cpp, trace()) in
// the same order, so an image made through the typed loop is bit-identical to the general
// loop's (tested for every preset and variant in tests/raycast/raycaster_test.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pipeline/composite.hpp"
#include "pipeline/volume_sampler.hpp"
#include "raycast/empty_space.hpp"

namespace dvrdiff::raycast::stages {

// ---- sources -------------------------------------------------------------------------

// Classified grid points: RGBA per data value, one code per grid point.
template <class Code>
struct CodedVoxels {
  static constexpr bool kCoded = true;
  const Code* codes;
  const std::array<float, 4>* table;
  // Per table entry: whether it can make the rule's contribution non-zero. Any component
  // for every rule; the opacity alone for PointRule<false> (NAS: colour times opacity),
  // whose contribution is exactly empty whenever the interpolated opacity is 0.
  const std::uint8_t* nonzero;
  [[gnu::always_inline]] const std::array<float, 4>* corner(std::size_t i) const noexcept { return &table[codes[i]]; }
  // False when none of the eight corners of the cell at `base` can contribute: the sample
  // is then taken as {0, 0, 0, 0} (exactly the interpolated value, or, under the opacity
  // flags, a value the rule turns into the same empty contribution) without the eight
  // RGBA reads.
  [[gnu::always_inline]] bool any_nonzero(std::size_t base, std::size_t sy, std::size_t sz) const noexcept {
    const Code* c = codes + base;
    return (nonzero[c[0]] | nonzero[c[1]] | nonzero[c[sy]] | nonzero[c[sy + 1]] | nonzero[c[sz]] |
            nonzero[c[sz + 1]] | nonzero[c[sz + sy]] | nonzero[c[sz + sy + 1]]) != 0;
  }
  static constexpr const char* name() noexcept {
    return sizeof(Code) == 1 ? "voxels_u8" : "voxels_u16";
  }
};

// Classified grid points stored one RGBA each (float data, gradients or shading).
struct StoredVoxels {
  static constexpr bool kCoded = false;
  const std::array<float, 4>* rgba;
  [[gnu::always_inline]] const std::array<float, 4>* corner(std::size_t i) const noexcept { return &rgba[i]; }
  static constexpr const char* name() noexcept { return "voxels_rgba"; }
};

// A COLOR / COLOR_OW sample: the classified colours interpolated at the index position,
// trilinearly from the eight corners inside the grid (as VolumeSampler::interpolate_voxels),
// through the sampler's general filter loop elsewhere or for other filters.
template <class Voxels, bool Trilinear>
struct VoxelSource {
  static constexpr bool kVoxels = true;
  Voxels voxels;
  const VolumeSampler* sampler;
  std::int64_t nx, ny, nz;
  std::size_t sy, sz;

  // `skippable` is set when the sample is {0, 0, 0, 0} because no corner can contribute:
  // a point rule's contribution is then empty, and the loop may go straight on.
  [[gnu::always_inline]] PointSample at(const dvrdiff::Ray&, double, const Vec3& p, FrameStats&,
                                        bool& skippable) const noexcept {
    PointSample s;
    skippable = false;
    s.scalar = std::numeric_limits<float>::quiet_NaN();
    // Inside the grid the position is >= 0, where floor is truncation: the integer
    // conversion gives floor(p) without the floor sequence (the same values).
    if (Trilinear && p[0] >= 0 && p[1] >= 0 && p[2] >= 0) {
      const auto i = std::int64_t(p[0]), j = std::int64_t(p[1]), k = std::int64_t(p[2]);
      const double fx = double(i), fy = double(j), fz = double(k);
      if (i + 1 < nx && j + 1 < ny && k + 1 < nz) {
        const std::size_t base = std::size_t(i + nx * (j + ny * k));
        if constexpr (Voxels::kCoded) {
          if (!voxels.any_nonzero(base, sy, sz)) {  // m = {0, 0, 0, 0}, as interpolated
            skippable = true;
            return s;
          }
        }
        const std::array<float, 4>* c[8] = {
            voxels.corner(base),           voxels.corner(base + 1),
            voxels.corner(base + sy),      voxels.corner(base + sy + 1),
            voxels.corner(base + sz),      voxels.corner(base + sz + 1),
            voxels.corner(base + sz + sy), voxels.corner(base + sz + sy + 1)};
        // (p + 0.0 makes a -0.0 position +0.0, as p - floor(p) = -0 - -0 = +0 does.)
        const auto v = dvrdiff::detail::trilinear4(c, float((p[0] + 0.0) - fx), float((p[1] + 0.0) - fy),
                                                   float((p[2] + 0.0) - fz));
        s.m = {v[0], v[1], v[2], std::clamp(v[3], 0.0f, 1.0f)};
        return s;
      }
    }
    s.m = sampler->voxel_material_general(p);
    return s;
  }
  static constexpr const char* name() noexcept { return Voxels::name(); }
};

// Anything else (DATA pipelines: reconstruct, classify, shade): VolumeSampler::evaluate.
struct GeneralSource {
  static constexpr bool kVoxels = false;
  const VolumeSampler* sampler;
  PointSample at(const dvrdiff::Ray& ray, double t, const Vec3& p, FrameStats& stats, bool& skippable) const noexcept {
    skippable = false;
    return sampler->evaluate_at(ray, t, p, stats);  // p: the loop's position of ray(t)
  }
  static constexpr const char* name() noexcept { return "evaluate"; }
};

// ---- rules -----------------------------------------------------------------------------

// SINGLE DISC / CONST: one position, one contribution, IntervalRule's arithmetic for it.
// Associated: Eq. 3 (AS) takes the colour as associated; otherwise Eq. 4 multiplies by alpha.
// Unit: the constant is 1 (DISC, or CONST 1).
template <bool Associated, bool Unit>
struct PointRule {
  static constexpr bool kSegments = false;
  static constexpr bool kNeedsBack = false;
  static constexpr bool kUnit = Unit;
  double constant = 1.0;  // CONST's constant, 1 for DISC (x * 1.0 is x)
  Contribution operator()(const Material& m, const Material&, double) const noexcept {
    const double a = std::clamp(double(m.a), 0.0, 1.0);
    const double w = (Associated ? 1.0 : a) * constant;
    return {m.r * w, m.g * w, m.b * w, a, a};
  }
  // With a unit constant, the contribution in float: operator() multiplies two floats in
  // double, which is exact, so rounding its channels to float gives the float products,
  // and the clamp of a float to [0, 1] is a float. The same bits without the round trip
  // through double, for float32 opacity.
  struct Float {
    float r, g, b, a;
    bool empty() const noexcept { return a == 0 && r == 0 && g == 0 && b == 0; }
  };
  [[gnu::always_inline]] Float in_float(const Material& m) const noexcept {
    static_assert(Unit);
    const float a = std::clamp(m.a, 0.0f, 1.0f);
    const float k = Associated ? 1.0f : a;
    return {m.r * k, m.g * k, m.b * k, a};
  }
  static constexpr const char* name() noexcept {
    if constexpr (Unit) return Associated ? "point_as" : "point_nas";
    return Associated ? "point_as_const" : "point_nas_const";
  }
};

// The interval between two positions: IntervalRule with its integration and averaging fixed.
template <bool Integrated, bool Averaging>
struct SegmentRule {
  static constexpr bool kSegments = true;
  static constexpr bool kNeedsBack = Averaging;
  static constexpr bool kUnit = false;
  IntervalRule rule;
  Contribution operator()(const Material& front, const Material& back, double length) const noexcept {
    return rule.apply<Integrated, Averaging>(front, back, length);
  }
  static constexpr const char* name() noexcept {
    return Integrated ? (Averaging ? "integ_avg" : "integ") : "disc_avg";
  }
};

// ---- walks -----------------------------------------------------------------------------

// Advances `next` past the intervals that end before t0; whether [t0, t1] meets one.
inline bool live(const Interval* intervals, std::size_t count, std::size_t& next, double t0,
                 double t1) noexcept {
  while (next < count && intervals[next].t1 < t0) ++next;
  return next < count && intervals[next].t0 <= t1;
}

// REG from the entry in point mode: the positions t_in + k step, exactly those that
// Sampler::positions (no bounds) or Sampler::positions_near (bounds) produces and in the
// same order, stepped in place instead of written to a list. visit(t0, t1) returns false to
// stop (early termination). Counts what the general loop counts as skipped.
template <class Visit>
[[gnu::always_inline]] inline void lattice_walk(double t_in, double t_out, double step, const Interval* intervals,
                  std::size_t interval_count, bool skipping, FrameStats& stats, Visit&& visit) {
  // The last lattice index K with t_in + K step <= t_out (Sampler::positions_near).
  double last = std::floor((t_out - t_in) / step);
  while (last > 0 && t_in + last * step > t_out) last -= 1.0;
  while (t_in + (last + 1.0) * step <= t_out) last += 1.0;
  std::size_t next_interval = 0;
  // One run of consecutive lattice indices [k0, k1]; `closed` when a gap follows it (its
  // last position then has no successor and is left out, as the general loop leaves out a
  // position followed by the NaN that separates runs).
  auto run = [&](double k0, double k1, bool closed) __attribute__((always_inline)) -> bool {
    for (double k = k0; k <= k1; k += 1.0) {
      const double t0 = t_in + k * step;
      double t1;
      if (k < k1) {
        t1 = t_in + (k + 1.0) * step;
      } else {
        if (closed) return true;
        t1 = t0;
      }
      if (skipping && !live(intervals, interval_count, next_interval, t0, t1)) {
        ++stats.samples_skipped;
        continue;
      }
      if (!visit(t0, t1)) return false;
    }
    return true;
  };
  if (!skipping) {
    run(0.0, last, false);
    return;
  }
  double next = 0.0, emitted = 0.0;
  double r0 = 0.0, r1 = -1.0;  // the open run, empty while r1 < r0
  bool stopped = false;
  for (std::size_t i = 0; i < interval_count; ++i) {
    const Interval& iv = intervals[i];
    const double k0 = std::max(next, std::floor((iv.t0 - t_in) / step) - 1.0);
    const double k1 = std::min(last, std::ceil((iv.t1 - t_in) / step) + 2.0);
    if (k0 > k1) continue;
    if (r1 >= r0 && k0 > next) {
      if (!stopped) stopped = !run(r0, r1, true);
      r0 = k0;
    } else if (r1 < r0) {
      r0 = k0;
    }
    r1 = k1;
    emitted += k1 - k0 + 1.0;
    next = k1 + 1.0;
  }
  if (!stopped && r1 >= r0) run(r0, r1, false);
  // Positions the lattice has but no run emitted (Sampler::positions_near's return value).
  // Counted whole even when the walk stopped early, as positions_near counts them up front
  // (the runs after the stop are emitted there and never walked, as here).
  stats.samples_skipped += std::size_t(last + 1.0 - emitted);
}

}  // namespace dvrdiff::raycast::stages
