// A scalar field on a regular or rectilinear grid, its samples kept in the file's type (8- and
// 16-bit integers as they are, a quarter or half of float32) or as float32.
// Index space: sample (i,j,k) sits at integer position (i,j,k), x fastest in memory.
// World position: origin + spacing * index (regular) or (x[i], y[j], z[k]) (rectilinear).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "base/enum_table.hpp"

namespace dvrdiff {

// The sample type of a volume's file, and of its samples in memory (Volume::storage_type()).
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

// The samples of a volume as stored: float32, or unsigned 8-bit, unsigned 16-bit or signed
// 16-bit integers (every one exact as a float32, which is what reads return).
using Samples = std::variant<std::vector<float>, std::vector<std::uint8_t>, std::vector<std::uint16_t>,
                             std::vector<std::int16_t>>;

// Where a volume's samples sit, without the samples: enough to place rays and sample
// positions over a volume that is held elsewhere (a brick-parallel render's ranks each hold
// one brick of it). Volume::geometry() gives a volume's.
struct GridGeometry {
  Dims dims{0, 0, 0};
  GridKind grid = GridKind::Regular;
  std::array<double, 3> spacing{1, 1, 1};  // as Volume::spacing()
  std::array<double, 3> origin{0, 0, 0};   // as Volume::origin()
  std::array<std::vector<double>, 3> coords;  // rectilinear grids only
  // As Volume::coordinate(): world coordinate of grid line i on `axis` (unchecked).
  double coordinate(int axis, std::int64_t i) const noexcept {
    if (grid == GridKind::Rectilinear) return coords[axis][static_cast<std::size_t>(i)];
    return origin[axis] + spacing[axis] * static_cast<double>(i);
  }
};

// An immutable scalar volume: dims, samples (x fastest) in their stored type, and the grid that
// places them in world space. Constructed valid or not at all (constructors throw Input errors).
class Volume {
 public:
  Volume() = default;  // an empty volume (dims 0): only to be assigned to
  // A regular grid. `values` holds dims[0]*dims[1]*dims[2] samples, x fastest, kept in their
  // type; `spacing` is the world distance between neighbouring samples per axis (finite, > 0);
  // `origin` the world position of sample (0,0,0) (finite). `source_type` records the file's
  // sample type for float32 samples (an integer file read with scaling, say); integer samples
  // are their own source type. Throws an Input error when dims are < 1 or exceed
  // kMaxVolumeSamples, the number of values is off, or spacing/origin are invalid.
  // Non-finite samples are kept (readers reject them unless allowed) but not in range().
  Volume(Dims dims, Samples values, std::array<double, 3> spacing = {1, 1, 1},
         std::array<double, 3> origin = {0, 0, 0}, ScalarType source_type = ScalarType::F32);
  // The same for float32 samples (also from a braced list of numbers).
  Volume(Dims dims, std::vector<float> values, std::array<double, 3> spacing = {1, 1, 1},
         std::array<double, 3> origin = {0, 0, 0}, ScalarType source_type = ScalarType::F32)
      : Volume(dims, Samples(std::move(values)), spacing, origin, source_type) {}
  // A rectilinear grid: coords[a] has dims[a] finite, strictly increasing world coordinates
  // of the sample planes on axis a. Throws an Input error otherwise (and as above).
  static Volume rectilinear(Dims dims, Samples values, std::array<std::vector<double>, 3> coords,
                            ScalarType source_type = ScalarType::F32);
  static Volume rectilinear(Dims dims, std::vector<float> values, std::array<std::vector<double>, 3> coords,
                            ScalarType source_type = ScalarType::F32) {
    return rectilinear(dims, Samples(std::move(values)), std::move(coords), source_type);
  }

  const Dims& dims() const noexcept { return dims_; }
  // dims[0] * dims[1] * dims[2].
  std::int64_t sample_count() const noexcept { return count_; }
  GridKind grid() const noexcept { return grid_; }
  // World units per sample step. Regular: the spacing. Rectilinear: the mean spacing per
  // axis, (last - first) / (dims - 1), or 1 for an axis of one sample.
  const std::array<double, 3>& spacing() const noexcept { return spacing_; }
  // World position of sample (0,0,0) (rectilinear: the first coordinate of each axis).
  const std::array<double, 3>& origin() const noexcept { return origin_; }
  // World coordinate of grid line `i` on `axis` (axis 0..2; valid for 0 <= i < dims[axis],
  // unchecked).
  double coordinate(int axis, std::int64_t i) const noexcept;
  // The grid without the samples.
  GridGeometry geometry() const { return {dims_, grid_, spacing_, origin_, coords_}; }
  // Rectilinear coordinate arrays (empty for a regular grid).
  const std::array<std::vector<double>, 3>& coordinates() const noexcept { return coords_; }
  // The sample type of the file the volume came from (F32 for generated volumes).
  ScalarType source_type() const noexcept { return source_type_; }
  // The type the samples are stored as in memory: U8, U16, I16 or F32.
  ScalarType storage_type() const noexcept { return storage_; }
  // Bytes the samples take: sample_count() * scalar_type_size(storage_type()).
  std::size_t sample_bytes() const noexcept { return std::size_t(count_) * scalar_type_size(storage_); }
  // The finite value range, computed once at construction.
  ValueRange range() const noexcept { return range_; }
  // Whether every sample is a finite integer (always for integer storage; for float32 samples
  // found at construction): the engines may then classify each value once instead of each
  // sample.
  bool integral() const noexcept { return integral_; }

  // Calls f(std::span<const T>) with every sample, x fastest, in the stored type T (float,
  // std::uint8_t, std::uint16_t or std::int16_t): sample (i,j,k) is at index(i,j,k). Loops over
  // the samples are written once this way and compiled for each type.
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit([&](const auto& v) -> decltype(auto) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      return f(std::span<const T>(v.data(), v.size()));
    }, *samples_);
  }
  // The samples as float32, a copy (for writers and tests; engines read them in place).
  std::vector<float> float_values() const;
  // Sample number `index` (= index(i,j,k), < sample_count(), unchecked) as a float.
  float value(std::size_t index) const noexcept {
    switch (storage_) {
      case ScalarType::U8: return static_cast<const std::uint8_t*>(data_)[index];
      case ScalarType::U16: return static_cast<const std::uint16_t*>(data_)[index];
      case ScalarType::I16: return static_cast<const std::int16_t*>(data_)[index];
      case ScalarType::F32: break;
    }
    return static_cast<const float*>(data_)[index];
  }
  // The stored samples' first byte (of storage_type()), for views that keep the type.
  const void* data() const noexcept { return data_; }
  // Linear index of sample (i,j,k): i + nx (j + ny k). Unchecked: 0 <= i < nx etc.
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return static_cast<std::size_t>(i + dims_[0] * (j + dims_[1] * k));
  }
  // Sample (i,j,k); unchecked, the indices must lie inside the grid.
  float at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return value(index(i, j, k));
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
  void finish();  // validates, caches the value range and where the samples are

  Dims dims_{0, 0, 0};
  GridKind grid_ = GridKind::Regular;
  std::array<double, 3> spacing_{1, 1, 1};
  std::array<double, 3> origin_{0, 0, 0};
  std::array<std::vector<double>, 3> coords_;
  ScalarType source_type_ = ScalarType::F32;
  ValueRange range_;
  bool integral_ = true;
  // Shared by copies (a volume never changes), so that a copy is cheap and data_ stays valid.
  std::shared_ptr<const Samples> samples_ = std::make_shared<const Samples>();
  ScalarType storage_ = ScalarType::F32;
  const void* data_ = nullptr;  // the first sample of *samples_
  std::int64_t count_ = 0;
};

// The grid points [lo, hi) of `volume` (0 <= lo < hi <= dims on every axis; an Input error
// otherwise) as a volume of their own, in the same world place: a regular grid's origin
// moves to sample lo, a rectilinear grid keeps its coordinates of those grid lines. The
// samples keep their type.
Volume crop(const Volume& volume, const Dims& lo, const Dims& hi);

}  // namespace dvrdiff
