// The body of the every-splat lane kernels (splat/every_splat_lanes.hpp), included once by
// each translation unit that builds them for an instruction set. Internal linkage only: no
// function here may be merged with another unit's copy built for other instructions.
#pragma once

#ifdef __AVX2__
#include <immintrin.h>
#endif

#include "base/lane_math_impl.hpp"
#include "splat/every_splat_lanes.hpp"

namespace dvrdiff::splat::lanes {
namespace {

using dvrdiff::lanes::D;
using dvrdiff::lanes::M;
using dvrdiff::lanes::select;
using dvrdiff::lanes::splat;

// detail::pixel_span and the Splatter's ellipse_row, with the same operations (std::max and
// std::min as they compare, NaN included) and compiler built-ins in place of the library's
// functions, which may be built for another instruction set.
struct RowSpan {
  int lo, hi;
};
[[gnu::always_inline]] inline RowSpan pixel_span(double lo, double hi, int first, int last) noexcept {
  if (!(lo <= hi)) return {0, -1};
  double a = __builtin_ceil(lo - 0.5), b = __builtin_floor(hi - 0.5);
  const double f = double(first), l = double(last);
  a = a < f ? f : a;  // std::max(a, f)
  b = l < b ? l : b;  // std::min(b, l)
  if (!(a <= b)) return {0, -1};
  return {int(a), int(b)};
}
[[gnu::always_inline]] inline RowSpan ellipse_row(const SplatTerms& s, double dy) noexcept {
  const double b = s.m01 * dy, disc = b * b - s.m00 * (s.m11 * dy * dy - s.ellipse_r2);
  if (!(disc > 0)) return {0, -1};
  const double root = __builtin_sqrt(disc);
  return pixel_span(s.sx + (-b - root) / s.m00, s.sx + (-b + root) / s.m00, s.x_lo, s.x_hi);
}

// The scalar typed loop (gaussian_splatting.cpp, splat_tile_typed) on W pixels of a row at
// once; see there for each step.
// Single: the pixels accumulate at float32 opacity (FrontToBack<float, false>, in float
// lanes), else at float64 (FrontToBack<double, false>).
template <int W, bool Perspective, bool Power, bool Associated, bool Single>
void every_splat(const FrameTerms& f, const SplatTerms& s, const Planes& planes, Counts& counts) {
  const D<W> zero = splat<W>(0.0), one = splat<W>(1.0);
  const D<W> cull = splat<W>(f.cull), radius2 = splat<W>(f.radius2), table_scale = splat<W>(f.table_scale);
  const D<W> sx = splat<W>(s.sx), m00 = splat<W>(s.m00), cross = splat<W>(s.cross), scale = splat<W>(s.scale);
  const bool unit_one = f.unit == 1.0;
  const D<W> unit = splat<W>(f.unit);
  const double a = s.a;
  const D<W> av = splat<W>(a), log_keep = splat<W>(s.log_keep), neg_a = splat<W>(-a);
  const D<W> mr = splat<W>(s.mr), mg = splat<W>(s.mg), mb = splat<W>(s.mb);
  const bool a_positive = a > 0.0, a_full = a >= 1.0, a_small = !(a > 1e-8);
  D<W> lane;
  for (int i = 0; i < W; ++i) lane[i] = double(i);
  // Three passes over the splat's groups of W pixels (one group: W neighbours in a row of
  // the tile), each a loop of independent iterations with no branch on the lanes' data, so
  // that the processor overlaps many groups' long chains of dependent operations:
  //   1. the footprint: which lanes are live and the length of material they see;
  //   2. the material's corrected opacity and colour over that length;
  //   3. "over" into the tile's planes.
  // Each pixel takes at most one contribution per splat, so the passes change no result.
  constexpr int kGroups = kPlane * kPlane / W;
  int offset[kGroups];  // the group's first pixel in the planes
  M<W> live[kGroups];
  D<W> value[kGroups];  // the length, then the corrected opacity
  D<W> factor[kGroups];  // the colour factor
  D<W> r2s[kGroups];     // r^2, for the records (only with counts.taken)
  const bool take = counts.taken != nullptr;
  int n = 0;
  const double* const irn_base = Perspective ? f.inverse_ray_norm : nullptr;
  for (int y = s.y_lo; y <= s.y_hi; ++y) {
    const double dy = y + 0.5 - s.sy;
    const RowSpan span = ellipse_row(s, dy);
    const int lo = span.lo - s.x0, hi = span.hi - s.x0;
    if (lo > hi) continue;
    const D<W> dyv = splat<W>(dy), row_term = splat<W>(s.m11 * dy * dy);
    const D<W> lo_v = splat<W>(double(lo)), hi_v = splat<W>(double(hi));
    const int row = (y - s.y0) * kPlane;
    const double* const pa = planes.a + row;
    for (int g = lo & ~(W - 1); g <= hi; g += W, ++n) {
      const D<W> local = splat<W>(double(g)) + lane;  // the lanes' pixel offsets in the tile
      D<W> px_a;
      __builtin_memcpy(&px_a, pa + g, sizeof(px_a));
      const D<W> dx = (splat<W>(double(s.x0)) + local + splat<W>(0.5)) - sx;
      const D<W> r2 = m00 * dx * dx + cross * dx * dyv + row_term;
      M<W> on = (local >= lo_v) & (local <= hi_v) & ~(px_a >= cull) & (r2 < radius2);
      // RadialTable::lookup_r2, with r^2 taken as 0 where the lane is not live (its index
      // then stays in the table).
      const D<W> x = select<W>(on, r2, zero) * table_scale;
      const D<W> whole = dvrdiff::lanes::truncate<W>(x);
      const M<W> index = dvrdiff::lanes::integer_bits<W>(whole);
      const D<W> t = x - whole;
      D<W> e0, e1;
#ifdef __AVX2__
      if constexpr (W == 4) {
        e0 = (D<W>)_mm256_i64gather_pd(f.table, (__m256i)index, 8);
        e1 = (D<W>)_mm256_i64gather_pd(f.table + 1, (__m256i)index, 8);
      } else
#endif
        for (int i = 0; i < W; ++i) e0[i] = f.table[index[i]], e1[i] = f.table[index[i] + 1];
      D<W> length = scale * (e0 + t * (e1 - e0));
      if constexpr (Perspective) {
        D<W> norm;
        __builtin_memcpy(&norm, irn_base + std::size_t(y) * std::size_t(f.width) + std::size_t(s.x0 + g),
                         sizeof(norm));
        length *= splat<W>(s.ray_norm) * norm;
      }
      offset[n] = row + g;
      live[n] = on & (length > zero);
      value[n] = length;
      if (take) r2s[n] = r2;
    }
  }
  for (int i = 0; i < n; ++i) {
    const D<W> ratio = unit_one ? value[i] : value[i] / unit;
    // SplatRule's corrected opacity and colour factor.
    D<W> ac;
    if (!a_positive) ac = zero;
    else if constexpr (!Power) ac = dvrdiff::lanes::one_minus_exp<W>(neg_a * ratio);
    else if (a_full) ac = one;
    else ac = select<W>(ratio == one, av, dvrdiff::lanes::one_minus_exp<W>(ratio * log_keep));
    ac = select<W>(ratio > zero, ac, zero);
    D<W> k = ac;
    if constexpr (Associated) {
      if (!a_small) k = ac / av;
      else if constexpr (Power) k = ratio * (one + (one - ratio) * av / splat<W>(2.0));
      else k = ratio * (one - av * ratio / splat<W>(2.0));
      if constexpr (Power) k = select<W>(ratio == one, one, k);
    }
    value[i] = ac;
    factor[i] = k;
  }
  // Counted in lanes (a true mask is -1), added up at the end.
  M<W> composited = (M<W>)splat<W>(0.0), culled = composited;
  for (int i = 0; i < n; ++i) {
    const D<W> ac = value[i], k = factor[i];
    const D<W> cr = mr * k, cg = mg * k, cb = mb * k;
    const M<W> on = live[i] & ~((ac == zero) & (cr == zero) & (cg == zero) & (cb == zero));  // Contribution::empty
    double* const pr = planes.r + offset[i];
    double* const pg = planes.g + offset[i];
    double* const pb = planes.b + offset[i];
    double* const pa = planes.a + offset[i];
    D<W> px_r, px_g, px_b, px_a;
    __builtin_memcpy(&px_r, pr, sizeof(px_r));
    __builtin_memcpy(&px_g, pg, sizeof(px_g));
    __builtin_memcpy(&px_b, pb, sizeof(px_b));
    __builtin_memcpy(&px_a, pa, sizeof(px_a));
    const D<W> before = px_a;
    if constexpr (Single) {
      // FrontToBack<float, false>::add in float lanes: w = 1 - a; r += w * float(c.r); ...
      using dvrdiff::lanes::F;
      using dvrdiff::lanes::to_doubles;
      using dvrdiff::lanes::to_floats;
      const F<W> a_f = to_floats<W>(px_a);
      const F<W> w = 1.0f - a_f;
      px_r = select<W>(on, to_doubles<W>(to_floats<W>(px_r) + w * to_floats<W>(cr)), px_r);
      px_g = select<W>(on, to_doubles<W>(to_floats<W>(px_g) + w * to_floats<W>(cg)), px_g);
      px_b = select<W>(on, to_doubles<W>(to_floats<W>(px_b) + w * to_floats<W>(cb)), px_b);
      px_a = select<W>(on, to_doubles<W>(a_f + w * to_floats<W>(ac)), px_a);
    } else {
      const D<W> keep = one - px_a;
      px_r = select<W>(on, px_r + keep * cr, px_r);
      px_g = select<W>(on, px_g + keep * cg, px_g);
      px_b = select<W>(on, px_b + keep * cb, px_b);
      px_a = select<W>(on, px_a + keep * ac, px_a);
    }
    __builtin_memcpy(pr, &px_r, sizeof(px_r));
    __builtin_memcpy(pg, &px_g, sizeof(px_g));
    __builtin_memcpy(pb, &px_b, sizeof(px_b));
    __builtin_memcpy(pa, &px_a, sizeof(px_a));
    composited -= on;
    culled -= on & (px_a >= cull);
    if (take)
      for (int j = 0; j < W; ++j)
        if (on[j]) counts.taken[counts.taken_count++] = {offset[i] + j, r2s[i][j], ac[j], cr[j], cg[j], cb[j], before[j], px_a[j]};
  }
  for (int i = 0; i < W; ++i) {
    counts.composited += std::uint64_t(composited[i]);
    counts.culled += std::uint64_t(culled[i]);
  }
}

// The kernels of one lane count, indexed by (perspective, power, associated, single).
template <int W>
Kernel pick(bool perspective, bool power, bool associated, bool single) {
  static constexpr Kernel kernels[16] = {
      &every_splat<W, false, false, false, false>, &every_splat<W, false, false, false, true>,
      &every_splat<W, false, false, true, false>,  &every_splat<W, false, false, true, true>,
      &every_splat<W, false, true, false, false>,  &every_splat<W, false, true, false, true>,
      &every_splat<W, false, true, true, false>,   &every_splat<W, false, true, true, true>,
      &every_splat<W, true, false, false, false>,  &every_splat<W, true, false, false, true>,
      &every_splat<W, true, false, true, false>,   &every_splat<W, true, false, true, true>,
      &every_splat<W, true, true, false, false>,   &every_splat<W, true, true, false, true>,
      &every_splat<W, true, true, true, false>,    &every_splat<W, true, true, true, true>};
  return kernels[(perspective ? 8 : 0) + (power ? 4 : 0) + (associated ? 2 : 0) + (single ? 1 : 0)];
}

}  // namespace
}  // namespace dvrdiff::splat::lanes
