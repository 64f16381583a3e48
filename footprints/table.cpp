#include "footprints/table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/error.hpp"

namespace dvrdiff::footprints {
namespace {

void check(double radius, int size, const char* what) {
  if (!(radius > 0) || size < 2)
    throw Error(ErrorKind::Internal, std::string(what) + ": need radius > 0 and size >= 2");
}

// Running max / sum of squares.
struct Accumulator {
  TableError e;
  double sum2 = 0;
  long n = 0;
  void add(double err, double where) {
    err = std::fabs(err);
    if (err > e.max) e.max = err, e.max_at = where;
    sum2 += err * err;
    ++n;
  }
  TableError done() {
    e.rms = n ? std::sqrt(sum2 / double(n)) : 0.0;
    return e;
  }
};

}  // namespace

RadialTable::RadialTable(const std::function<double(double r)>& f, double radius, int size)
    : radius_(radius), radius2_(radius * radius), scale_(0) {
  check(radius, size, "RadialTable");
  scale_ = (size - 1) / radius2_;
  entries_.resize(static_cast<std::size_t>(size) + 1);
  for (int i = 0; i < size; ++i)
    entries_[static_cast<std::size_t>(i)] = f(std::sqrt(i / scale_));
  entries_[static_cast<std::size_t>(size)] = entries_[static_cast<std::size_t>(size) - 1];
}

Table2D::Table2D(const std::function<double(const Vec2& q)>& f, double radius, int size)
    : radius_(radius), scale_(0), size_(size) {
  check(radius, size, "Table2D");
  scale_ = (size - 1) / (2 * radius);
  entries_.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i)
      entries_[static_cast<std::size_t>(j) * static_cast<std::size_t>(size) +
               static_cast<std::size_t>(i)] = f({-radius + i / scale_, -radius + j / scale_});
}

double Table2D::operator()(const Vec2& q) const noexcept {
  const double x = (q[0] + radius_) * scale_, y = (q[1] + radius_) * scale_;
  const double last = size_ - 1;
  if (!(x >= 0 && x <= last && y >= 0 && y <= last)) return 0.0;
  const int i = std::min(static_cast<int>(x), size_ - 2);
  const int j = std::min(static_cast<int>(y), size_ - 2);
  const double s = x - i, t = y - j;
  const double* e = &entries_[static_cast<std::size_t>(j) * static_cast<std::size_t>(size_) +
                              static_cast<std::size_t>(i)];
  const double* f = e + size_;
  return (1 - t) * ((1 - s) * e[0] + s * e[1]) + t * ((1 - s) * f[0] + s * f[1]);
}

TableError table_error(const RadialTable& table, const std::function<double(double r)>& exact,
                       int samples) {
  Accumulator acc;
  // An irrational offset keeps the samples off the table's nodes.
  const double offset = std::numbers::sqrt2 - 1;
  for (int i = 0; i < samples; ++i) {
    const double r = table.radius() * (i + offset) / samples;
    acc.add(table.lookup(r) - exact(r), r);
  }
  return acc.done();
}

TableError table_error(const Table2D& table, const std::function<double(const Vec2& q)>& exact,
                       int samples) {
  Accumulator acc;
  const double offset = std::numbers::sqrt2 - 1, r = table.radius();
  for (int j = 0; j < samples; ++j)
    for (int i = 0; i < samples; ++i) {
      const Vec2 q{-r + 2 * r * (i + offset) / samples, -r + 2 * r * (j + offset) / samples};
      acc.add(table(q) - exact(q), std::hypot(q[0], q[1]));
    }
  return acc.done();
}

}  // namespace dvrdiff::footprints
