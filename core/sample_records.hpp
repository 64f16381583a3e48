// Sample records: the one format both engines write. For every pixel, the ordered list
// (front to back) of the contributions that built it: a ray sample, a splat's footprint at
// the pixel, or a projected-cell polygon at the pixel are all one SampleRecord.
// Stored compactly: offsets per pixel plus one flat array (written as an OpenEXR deep image).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace dvrdiff {

inline constexpr std::uint32_t kNoSource = std::numeric_limits<std::uint32_t>::max();

struct SampleRecord {
  float t0 = 0;  // depth interval along the pixel's view ray (world units from the eye
  float t1 = 0;  // or, for parallel views, from the image plane); t0 <= t1
  float scalar = std::numeric_limits<float>::quiet_NaN();  // reconstructed value; NaN if none
  // The contribution as composited, associated (premultiplied by `alpha`): compositing the
  // records of a pixel front to back with "over" reproduces the pixel (for MIP, the record
  // that was kept).
  float r = 0, g = 0, b = 0;
  float alpha = 0;      // opacity after interval-length correction
  float alpha_raw = 0;  // opacity before interval-length correction
  float accumulated_alpha = 0;  // accumulated opacity of the pixel after this record
  std::uint32_t source = kNoSource;  // linear cell or voxel index, kNoSource if none

  friend bool operator==(const SampleRecord&, const SampleRecord&) = default;
};

// All records of one frame. Pixels are row-major, y = 0 at the top.
class SampleRecords {
 public:
  SampleRecords() = default;
  SampleRecords(int width, int height);  // every pixel without records

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  std::size_t pixel_count() const noexcept { return offsets_.size() - 1; }
  std::size_t total() const noexcept { return records_.size(); }

  // Records of pixel p = y * width + x, front to back.
  std::span<const SampleRecord> pixel(std::size_t p) const noexcept {
    return {records_.data() + offsets_[p], records_.data() + offsets_[p + 1]};
  }
  std::span<const SampleRecord> pixel(int x, int y) const noexcept {
    return pixel(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                 static_cast<std::size_t>(x));
  }
  std::size_t count(std::size_t p) const noexcept { return offsets_[p + 1] - offsets_[p]; }

  const std::vector<std::uint64_t>& offsets() const noexcept { return offsets_; }
  const std::vector<SampleRecord>& records() const noexcept { return records_; }

  // Builds from per-pixel lists (e.g. one per tile, gathered in pixel order).
  static SampleRecords from_lists(int width, int height,
                                  const std::vector<std::vector<SampleRecord>>& per_pixel);
  // Builds from per-tile results: the image is cut into tile x tile squares numbered
  // row-major; tile t holds its pixels' records in its own row-major pixel order, and
  // counts[t] the number per pixel. The records come out in image pixel order.
  static SampleRecords from_tiles(int width, int height, int tile,
                                  const std::vector<std::vector<SampleRecord>>& records,
                                  const std::vector<std::vector<std::uint32_t>>& counts);
  // Builds from counts per pixel and the flat array; throws when they disagree.
  static SampleRecords from_counts(int width, int height, std::span<const std::uint32_t> counts,
                                   std::vector<SampleRecord> records);

  friend bool operator==(const SampleRecords&, const SampleRecords&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint64_t> offsets_{0};  // pixel_count + 1 entries
  std::vector<SampleRecord> records_;
};

// Bitwise equality (NaN scalars compare equal to NaN): what a file round trip must keep.
bool bitwise_equal(const SampleRecords& a, const SampleRecords& b) noexcept;

}  // namespace dvrdiff
