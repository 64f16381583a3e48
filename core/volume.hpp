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

// The sample type a volume was stored as in its file (samples are float32 in memory).
enum class ScalarType { U8, U16, I16, F32 };
inline constexpr EnumEntry<ScalarType> kScalarTypes[] = {
    {ScalarType::U8, "uint8", "unsigned 8-bit integer", "uchar"},
    {ScalarType::U16, "uint16", "unsigned 16-bit integer", "ushort"},
    {ScalarType::I16, "int16", "signed 16-bit integer", "short"},
    {ScalarType::F32, "float32", "IEEE 754 single precision", "float"},
};
// Bytes per sample of `type` in a file: 1, 2, 2 or 4.
std::size_t scalar_type_size(ScalarType type) noexcept;

// The grid geometry (the spec item reconstruction.geometry).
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

// Samples per axis (x, y, z); every entry >= 1 in a valid volume.
using Dims = std::array<std::int64_t, 3>;

// Largest number of samples a volume may hold (2^32: 16 GiB as float32).
inline constexpr std::int64_t kMaxVolumeSamples = std::int64_t{1} << 32;

// Product of dims, or throws an Input error naming `what` when a dim is < 1 or the
// product overflows or exceeds kMaxVolumeSamples.
std::int64_t checked_sample_count(const Dims& dims, const std::string& what);

// The smallest and largest finite sample of a volume (both 0 when no sample is finite).
struct ValueRange {
  float min = 0.0f;
  float max = 0.0f;
};

// An immutable scalar volume: dims, float32 samples (x fastest), and the grid that places
// them in world space. Constructed valid or not at all (constructors throw Input errors).
class Volume {
 public:
  Volume() = default;  // an empty volume (dims 0): only to be assigned to
  // A regular grid. `values` holds dims[0]*dims[1]*dims[2] samples, x fastest; `spacing`
  // is the world distance between neighbouring samples per axis (finite, > 0); `origin`
  // the world position of sample (0,0,0) (finite); `source_type` records the file's sample
  // type (it does not convert the values). Throws an Input error when dims are < 1 or exceed
  // kMaxVolumeSamples, the number of values is off, or spacing/origin are invalid.
  // Non-finite samples are kept (readers reject them unless allowed) but not in range().
  Volume(Dims dims, std::vector<float> values, std::array<double, 3> spacing = {1, 1, 1},
         std::array<double, 3> origin = {0, 0, 0}, ScalarType source_type = ScalarType::F32);
  // A rectilinear grid: coords[a] has dims[a] finite, strictly increasing world coordinates
  // of the sample planes on axis a. Throws an Input error otherwise (and as above).
  static Volume rectilinear(Dims dims, std::vector<float> values,
                            std::array<std::vector<double>, 3> coords,
                            ScalarType source_type = ScalarType::F32);

  const Dims& dims() const noexcept { return dims_; }
  // dims[0] * dims[1] * dims[2].
  std::int64_t sample_count() const noexcept { return static_cast<std::int64_t>(values_.size()); }
  GridKind grid() const noexcept { return grid_; }
  // World units per sample step. Regular: the spacing. Rectilinear: the mean spacing per
  // axis, (last - first) / (dims - 1), or 1 for an axis of one sample.
  const std::array<double, 3>& spacing() const noexcept { return spacing_; }
  // World position of sample (0,0,0) (rectilinear: the first coordinate of each axis).
  const std::array<double, 3>& origin() const noexcept { return origin_; }
  // World coordinate of grid line `i` on `axis` (axis 0..2; valid for 0 <= i < dims[axis],
  // unchecked).
  double coordinate(int axis, std::int64_t i) const noexcept;
  // Rectilinear coordinate arrays (empty for a regular grid).
  const std::array<std::vector<double>, 3>& coordinates() const noexcept { return coords_; }
  // The sample type of the file the volume came from (F32 for generated volumes).
  ScalarType source_type() const noexcept { return source_type_; }
  // The finite value range, computed once at construction.
  ValueRange range() const noexcept { return range_; }

  // All samples, x fastest: value (i,j,k) is values()[index(i,j,k)].
  std::span<const float> values() const noexcept { return values_; }
  // Linear index of sample (i,j,k): i + nx (j + ny k). Unchecked: 0 <= i < nx etc.
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return static_cast<std::size_t>(i + dims_[0] * (j + dims_[1] * k));
  }
  // Sample (i,j,k); unchecked, the indices must lie inside the grid.
  float at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return values_[index(i, j, k)];
  }
  // A read that may fall outside the grid, answered by the boundary rule: Zero gives 0,
  // Clamp the nearest edge sample (each index clamped to [0, dims - 1]).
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
