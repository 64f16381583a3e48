#include "model/volume.hpp"

#include <algorithm>
#include <cmath>

namespace dvrdiff {

std::size_t scalar_type_size(ScalarType type) noexcept {
  switch (type) {
    case ScalarType::U8: return 1;
    case ScalarType::U16:
    case ScalarType::I16: return 2;
    case ScalarType::F32: return 4;
  }
  return 0;
}

std::int64_t checked_sample_count(const Dims& dims, const std::string& what) {
  std::int64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 1)
      throw_input_error(what + ": dimension " + std::to_string(a) + " is " +
                        std::to_string(dims[a]) + " (expected at least 1)");
    if (count > kMaxVolumeSamples / dims[a])
      throw_input_error(what + ": dimensions " + std::to_string(dims[0]) + "x" +
                        std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                        " exceed the limit of " + std::to_string(kMaxVolumeSamples) +
                        " samples");
    count *= dims[a];
  }
  return count;
}

Volume::Volume(Dims dims, Samples values, std::array<double, 3> spacing,
               std::array<double, 3> origin, ScalarType source_type)
    : dims_(dims), spacing_(spacing), origin_(origin), source_type_(source_type),
      samples_(std::make_shared<const Samples>(std::move(values))) {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(spacing_[a]) && spacing_[a] > 0.0))
      throw_input_error("volume: spacing on axis " + std::to_string(a) + " is " +
                        std::to_string(spacing_[a]) + " (expected a finite value > 0)");
    if (!std::isfinite(origin_[a]))
      throw_input_error("volume: origin on axis " + std::to_string(a) + " is not finite");
  }
  finish();
}

Volume Volume::rectilinear(Dims dims, Samples values, std::array<std::vector<double>, 3> coords,
                           ScalarType source_type) {
  Volume v;
  v.dims_ = dims;
  v.grid_ = GridKind::Rectilinear;
  v.source_type_ = source_type;
  v.samples_ = std::make_shared<const Samples>(std::move(values));
  checked_sample_count(dims, "volume");
  for (int a = 0; a < 3; ++a) {
    const auto& c = coords[a];
    if (static_cast<std::int64_t>(c.size()) != dims[a])
      throw_input_error("volume: axis " + std::to_string(a) + " has " + std::to_string(c.size()) +
                        " coordinates for " + std::to_string(dims[a]) + " samples");
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!std::isfinite(c[i]))
        throw_input_error("volume: coordinate " + std::to_string(i) + " on axis " +
                          std::to_string(a) + " is not finite");
      if (i > 0 && !(c[i] > c[i - 1]))
        throw_input_error("volume: coordinates on axis " + std::to_string(a) +
                          " are not strictly increasing at index " + std::to_string(i));
    }
    v.origin_[a] = c.front();
    v.spacing_[a] = c.size() > 1 ? (c.back() - c.front()) / double(c.size() - 1) : 1.0;
  }
  v.coords_ = std::move(coords);
  v.finish();
  return v;
}

double Volume::coordinate(int axis, std::int64_t i) const noexcept {
  if (grid_ == GridKind::Rectilinear) return coords_[axis][static_cast<std::size_t>(i)];
  return origin_[axis] + spacing_[axis] * static_cast<double>(i);
}

void Volume::finish() {
  count_ = checked_sample_count(dims_, "volume");
  constexpr ScalarType kTypes[] = {ScalarType::F32, ScalarType::U8, ScalarType::U16, ScalarType::I16};
  storage_ = kTypes[samples_->index()];
  if (storage_ != ScalarType::F32) source_type_ = storage_;
  std::size_t size = 0;
  std::visit([&](const auto& v) {
    size = v.size();
    data_ = v.data();
  }, *samples_);
  if (static_cast<std::int64_t>(size) != count_)
    throw_input_error("volume: " + std::to_string(size) + " values for " + std::to_string(count_) + " samples");
  // Non-finite samples (allowed only by a reader flag) do not enter the range.
  float lo = INFINITY, hi = -INFINITY;
  bool integral = true;
  visit([&](auto samples) {
    for (const auto s : samples) {
      const float v = static_cast<float>(s);
      if (!std::isfinite(v)) {
        integral = false;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      integral = integral && v == std::nearbyint(v);
    }
  });
  integral_ = integral;
  range_ = lo <= hi ? ValueRange{lo, hi} : ValueRange{0.0f, 0.0f};
}

std::vector<float> Volume::float_values() const {
  return visit([](auto samples) { return std::vector<float>(samples.begin(), samples.end()); });
}

Volume crop(const Volume& volume, const Dims& lo, const Dims& hi) {
  const Dims& n = volume.dims();
  Dims d{};
  for (int a = 0; a < 3; ++a) {
    if (!(0 <= lo[a] && lo[a] < hi[a] && hi[a] <= n[a]))
      throw_input_error("crop: grid points " + std::to_string(lo[a]) + " to " + std::to_string(hi[a]) +
                        " on axis " + std::to_string(a) + " (expected a non-empty range inside 0 to " +
                        std::to_string(n[a]) + ")");
    d[a] = hi[a] - lo[a];
  }
  Samples samples = volume.visit([&](auto all) -> Samples {
    using T = typename decltype(all)::value_type;
    std::vector<T> out(std::size_t(d[0] * d[1] * d[2]));
    std::size_t at = 0;
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j) {
        const auto row = all.begin() + std::ptrdiff_t(volume.index(lo[0], j, k));
        std::copy(row, row + std::ptrdiff_t(d[0]), out.begin() + std::ptrdiff_t(at));
        at += std::size_t(d[0]);
      }
    return out;
  });
  if (volume.grid() == GridKind::Rectilinear) {
    std::array<std::vector<double>, 3> coords;
    for (int a = 0; a < 3; ++a) {
      const auto& c = volume.coordinates()[a];
      coords[a].assign(c.begin() + std::ptrdiff_t(lo[a]), c.begin() + std::ptrdiff_t(hi[a]));
    }
    return Volume::rectilinear(d, std::move(samples), std::move(coords), volume.source_type());
  }
  std::array<double, 3> origin{};
  for (int a = 0; a < 3; ++a) origin[a] = volume.coordinate(a, lo[a]);
  return Volume(d, std::move(samples), volume.spacing(), origin, volume.source_type());
}

}  // namespace dvrdiff
