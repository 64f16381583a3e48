// Footprint tables (Westover 1990): a footprint sampled once, looked up per pixel. The
// radial table is indexed by r^2 (no square root per pixel) and interpolated linearly; the
// 2-D table covers [-R, R]^2 and is interpolated bilinearly. table_error measures how far a
// table is from the function it tabulates. Index (voxel) units.
#pragma once

#include <functional>
#include <vector>

#include "footprints/footprint.hpp"

namespace dvrdiff::footprints {

// size entries at r^2 = i R^2 / (size - 1), i = 0..size-1; 0 for r >= R.
class RadialTable {
 public:
  // f(r) is sampled at r = sqrt(r^2_i). size >= 2, radius > 0.
  RadialTable(const std::function<double(double r)>& f, double radius, int size);

  double lookup_r2(double r2) const noexcept {
    if (!(r2 < radius2_)) return 0.0;
    const double x = r2 * scale_;
    const int i = static_cast<int>(x);
    const double t = x - i;
    const double* e = &entries_[static_cast<std::size_t>(i)];
    return e[0] + t * (e[1] - e[0]);
  }
  double operator()(const Vec2& q) const noexcept { return lookup_r2(q[0] * q[0] + q[1] * q[1]); }
  double lookup(double r) const noexcept { return lookup_r2(r * r); }

  double radius() const noexcept { return radius_; }
  int size() const noexcept { return static_cast<int>(entries_.size()) - 1; }
  double entry(int i) const noexcept { return entries_[static_cast<std::size_t>(i)]; }
  // What lookup_r2 reads, for kernels that do its arithmetic themselves: the entries
  // (size + 1, the last repeated), the index scale and R^2.
  const double* data() const noexcept { return entries_.data(); }
  double index_scale() const noexcept { return scale_; }
  double radius2() const noexcept { return radius2_; }

 private:
  double radius_, radius2_, scale_;  // scale_ = (size - 1) / R^2
  std::vector<double> entries_;      // size + 1: a copy of the last entry guards i + 1
};

// size x size entries at u, v = -R + 2R i / (size - 1); 0 outside [-R, R]^2.
class Table2D {
 public:
  Table2D(const std::function<double(const Vec2& q)>& f, double radius, int size);

  double operator()(const Vec2& q) const noexcept;

  double radius() const noexcept { return radius_; }
  int size() const noexcept { return size_; }
  const std::vector<double>& entries() const noexcept { return entries_; }

 private:
  double radius_, scale_;  // scale_ = (size - 1) / (2 R)
  int size_;
  std::vector<double> entries_;  // row-major, v rows of u
};

// Max and RMS of |table - exact| over `samples` points: radial tables at r uniform in
// [0, R) (offset off the table nodes), 2-D tables on a samples x samples grid over [-R, R]^2.
// max_at is where the largest error is (r for radial tables; |q| for 2-D ones).
struct TableError {
  double max = 0;
  double rms = 0;
  double max_at = 0;
};
TableError table_error(const RadialTable& table, const std::function<double(double r)>& exact,
                       int samples);
TableError table_error(const Table2D& table, const std::function<double(const Vec2& q)>& exact,
                       int samples);

}  // namespace dvrdiff::footprints
