// A scalar field on a regular or rectilinear grid, stored as float32 whatever the file type.
// Index space: sample (i,j,k) sits at integer position (i,j,k), x fastest in memory.
// World position: origin + spacing * index (regular) or (x[i], y[j], z[k]) (rectilinear).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/enum_table.hpp"

namespace dvrdiff {

enum class ScalarType { U8, U16, I16, F32 };
inline constexpr EnumEntry<ScalarType> kScalarTypes[] = {
    {ScalarType::U8, "uint8", "unsigned 8-bit integer", "uchar"},
    {ScalarType::U16, "uint16", "unsigned 16-bit integer", "ushort"},
    {ScalarType::I16, "int16", "signed 16-bit integer", "short"},
    {ScalarType::F32, "float32", "IEEE 754 single precision", "float"},
};
std::size_t scalar_type_size(ScalarType type) noexcept;

enum class GridKind { Regular, Rectilinear };
inline constexpr EnumEntry<GridKind> kGridKinds[] = {
    {GridKind::Regular, "R", "regular grid: origin and one spacing per axis", "REGULAR"},
    {GridKind::Rectilinear, "RL", "rectilinear grid: one coordinate array per axis",
     "RECTILINEAR"},
};

// How reads outside the grid are answered (a spec item: reconstruction.boundary and
// gradient.boundary).
enum class Boundary { Zero, Clamp };
inline constexpr EnumEntry<Boundary> kBoundaries[] = {
    {Boundary::Zero, "zero", "pad with zeros outside the grid", "ZERO"},
    {Boundary::Clamp, "clamp", "repeat the nearest edge sample", "CLAMP"},
};

using Dims = std::array<std::int64_t, 3>;

// Largest number of samples a volume may hold (2^32: 16 GiB as float32).
inline constexpr std::int64_t kMaxVolumeSamples = std::int64_t{1} << 32;

// Product of dims, or throws an Input error naming `what` when a dim is < 1 or the
// product overflows or exceeds kMaxVolumeSamples.
std::int64_t checked_sample_count(const Dims& dims, const std::string& what);

struct ValueRange {
  float min = 0.0f;
  float max = 0.0f;
};

class Volume {
 public:
  Volume() = default;
  // A regular grid. Throws when dims, spacing or the number of values are invalid.
  Volume(Dims dims, std::vector<float> values, std::array<double, 3> spacing = {1, 1, 1},
         std::array<double, 3> origin = {0, 0, 0}, ScalarType source_type = ScalarType::F32);
  // A rectilinear grid: coords[a] has dims[a] strictly increasing entries.
  static Volume rectilinear(Dims dims, std::vector<float> values,
                            std::array<std::vector<double>, 3> coords,
                            ScalarType source_type = ScalarType::F32);

  const Dims& dims() const noexcept { return dims_; }
  std::int64_t sample_count() const noexcept { return static_cast<std::int64_t>(values_.size()); }
  GridKind grid() const noexcept { return grid_; }
  // Regular: the spacing. Rectilinear: the mean spacing per axis.
  const std::array<double, 3>& spacing() const noexcept { return spacing_; }
  const std::array<double, 3>& origin() const noexcept { return origin_; }
  // World coordinate of grid line `i` on `axis` (valid for 0 <= i < dims[axis]).
  double coordinate(int axis, std::int64_t i) const noexcept;
  // Rectilinear coordinate arrays (empty for a regular grid).
  const std::array<std::vector<double>, 3>& coordinates() const noexcept { return coords_; }
  ScalarType source_type() const noexcept { return source_type_; }
  ValueRange range() const noexcept { return range_; }

  std::span<const float> values() const noexcept { return values_; }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return static_cast<std::size_t>(i + dims_[0] * (j + dims_[1] * k));
  }
  float at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return values_[index(i, j, k)];
  }
  // A read that may fall outside the grid, answered by the boundary rule.
  float at(std::int64_t i, std::int64_t j, std::int64_t k, Boundary boundary) const noexcept {
    if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) {
      if (boundary == Boundary::Zero) return 0.0f;
      i = i < 0 ? 0 : (i >= dims_[0] ? dims_[0] - 1 : i);
      j = j < 0 ? 0 : (j >= dims_[1] ? dims_[1] - 1 : j);
      k = k < 0 ? 0 : (k >= dims_[2] ? dims_[2] - 1 : k);
    }
    return at(i, j, k);
  }

 private:
  void finish();  // validates and caches the value range

  Dims dims_{0, 0, 0};
  GridKind grid_ = GridKind::Regular;
  std::array<double, 3> spacing_{1, 1, 1};
  std::array<double, 3> origin_{0, 0, 0};
  std::array<std::vector<double>, 3> coords_;
  ScalarType source_type_ = ScalarType::F32;
  ValueRange range_;
  std::vector<float> values_;
};

}  // namespace dvrdiff
