// Sample records: the one format both engines write. For every pixel, the ordered list
// (front to back) of the contributions that built it: a ray sample, a splat's footprint at
// the pixel, or a projected-cell polygon at the pixel are all one SampleRecord.
// Stored compactly: offsets per pixel plus one flat array (written as an OpenEXR deep image).
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace dvrdiff {

// SampleRecord::source of a contribution that came from no single cell or voxel.
inline constexpr std::uint32_t kNoSource = std::numeric_limits<std::uint32_t>::max();

// One contribution to one pixel.
struct SampleRecord {
  float t0 = 0;  // depth interval along the pixel's view ray (world units from the eye
  float t1 = 0;  // or, for parallel views, from the image plane); t0 <= t1
  float scalar = std::numeric_limits<float>::quiet_NaN();  // reconstructed value; NaN if none
  // The contribution as composited, associated (premultiplied by `alpha`): compositing the
  // records of a pixel front to back with "over" reproduces the pixel (for MIP, the record
  // that was kept).
  float r = 0, g = 0, b = 0;
  float alpha = 0;      // opacity after interval-length correction, [0, 1]
  float alpha_raw = 0;  // opacity before interval-length correction, [0, 1]
  float accumulated_alpha = 0;  // accumulated opacity of the pixel after this record, [0, 1]
  // Where it came from: a cell, numbered i + (nx-1) (j + (ny-1) k) by its lowest corner
  // (i, j, k) (CELL model), or a voxel, numbered Volume::index(i, j, k) (VOXEL model);
  // kNoSource if none or when the number does not fit.
  std::uint32_t source = kNoSource;

  friend bool operator==(const SampleRecord&, const SampleRecord&) = default;
};

// All records of one frame. Pixels are row-major, y = 0 at the top.
class SampleRecords {
 public:
  SampleRecords() = default;  // 0 x 0
  // Every pixel without records. Throws an Internal error for a negative size.
  SampleRecords(int width, int height);

  int width() const noexcept { return width_; }    // pixels
  int height() const noexcept { return height_; }  // pixels
  std::size_t pixel_count() const noexcept { return offsets_.size() - 1; }  // width * height
  std::size_t total() const noexcept { return records_.size(); }  // records of all pixels

  // Records of pixel p = y * width + x (p < pixel_count(), unchecked), front to back.
  std::span<const SampleRecord> pixel(std::size_t p) const noexcept {
    return {records_.data() + offsets_[p], records_.data() + offsets_[p + 1]};
  }
  std::span<const SampleRecord> pixel(int x, int y) const noexcept {
    return pixel(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                 static_cast<std::size_t>(x));
  }
  // Number of records of pixel p.
  std::size_t count(std::size_t p) const noexcept { return offsets_[p + 1] - offsets_[p]; }

  // pixel_count() + 1 offsets into records(): pixel p holds [offsets[p], offsets[p + 1]).
  const std::vector<std::uint64_t>& offsets() const noexcept { return offsets_; }
  // Every record, pixel after pixel in row-major order.
  const std::vector<SampleRecord>& records() const noexcept { return records_; }

  // Builds from width * height per-pixel lists in row-major pixel order (an Internal error
  // when the number of lists is off).
  static SampleRecords from_lists(int width, int height,
                                  const std::vector<std::vector<SampleRecord>>& per_pixel);
  // Builds from per-tile results: the image is cut into tile x tile squares (tile >= 1
  // pixels; those on the right and bottom edges may be smaller) numbered row-major; tile t
  // holds its pixels' records in its own row-major pixel order, and counts[t] the number
  // per pixel. The records come out in image pixel order.
  static SampleRecords from_tiles(int width, int height, int tile,
                                  const std::vector<std::span<const SampleRecord>>& records,
                                  const std::vector<std::vector<std::uint32_t>>& counts);
  // Builds from width * height counts per pixel and the flat array; throws an Input error
  // when the number of counts or their sum disagrees with the records.
  static SampleRecords from_counts(int width, int height, std::span<const std::uint32_t> counts,
                                   std::vector<SampleRecord> records);

  friend bool operator==(const SampleRecords&, const SampleRecords&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint64_t> offsets_{0};  // pixel_count + 1 entries
  std::vector<SampleRecord> records_;
};

// The Input error RecordBudget throws when a frame's records pass their limit: callers that
// own the limit (the CLI's --max-memory) catch it to say how to change it.
class RecordLimitError : public Error {
 public:
  using Error::Error;
};

// The memory one frame's sample records may take (RenderOptions::max_record_bytes), shared
// by the threads of the render. An engine charges each allocation of records before (or, for
// the growth of one pixel's list, as) it makes it; the charge that takes the total past the
// limit throws an Input error with the bytes charged, the limit and how much of the frame
// was done (so the caller can say which flag to change). Thread-safe.
class RecordBudget {
 public:
  // `limit` in bytes; 0: no limit. `units`: the frame's work units and `unit_name` what they
  // are ("tiles"), for messages; unit_done() counts them.
  RecordBudget(std::uint64_t limit, std::size_t units, const char* unit_name = "tiles") noexcept
      : limit_(limit), units_(units), unit_name_(unit_name) {}

  void charge(std::uint64_t bytes) {
    const std::uint64_t now = charged_.fetch_add(bytes, std::memory_order_relaxed) + bytes;
    if (limit_ != 0 && now > limit_) exceeded(now);
  }
  void charge_records(std::size_t n) { charge(std::uint64_t(n) * sizeof(SampleRecord)); }
  void release(std::uint64_t bytes) noexcept { charged_.fetch_sub(bytes, std::memory_order_relaxed); }
  void unit_done() noexcept { done_.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t charged() const noexcept { return charged_.load(std::memory_order_relaxed); }
  std::uint64_t limit() const noexcept { return limit_; }
  // Throws the budget's error for a frame refused before it is rendered, whose records
  // `from` (what was sampled) puts at `estimate` bytes.
  [[noreturn]] void refuse_estimate(double estimate, const std::string& from) const;

 private:
  [[noreturn]] void exceeded(std::uint64_t now) const;

  std::uint64_t limit_;
  std::size_t units_;
  const char* unit_name_;
  std::atomic<std::uint64_t> charged_{0};
  std::atomic<std::size_t> done_{0};
};

// Asks the kernel to back the untouched memory at [data, data + bytes) with transparent huge
// pages (the 2 MiB-aligned part of it; nothing for less than 4 MiB): a frame's records are
// tens of megabytes written once in order, and faulting them in 4 KiB pages costs more than
// writing them. A hint, ignored where it is not supported.
void advise_huge_pages(void* data, std::size_t bytes) noexcept;
// Faults in the pages of [data, data + bytes) (its whole pages) in one call, writable
// (MADV_POPULATE_WRITE), for memory about to be written whole: one page fault per 4 KiB
// costs microseconds under virtualisation (after advise_huge_pages() where both are wanted).
// A hint too.
void populate_pages(void* data, std::size_t bytes) noexcept;

// Contiguous room for many lists of records, taken by several threads and freed together
// (the ray caster's tiles keep theirs here until the frame gathers them). Blocks of at
// least 64 MiB are mapped on transparent huge pages where the kernel allows it
// (madvise(MADV_HUGEPAGE)), so that writing a frame's records faults a few 2 MiB pages
// instead of thousands of 4 KiB ones; a list never spans two blocks. Thread-safe.
class RecordArena {
 public:
  RecordArena() = default;
  RecordArena(const RecordArena&) = delete;
  RecordArena& operator=(const RecordArena&) = delete;
  ~RecordArena();
  // Room for n records, to be written before they are read (null for n = 0); valid until
  // the arena is destroyed. Throws std::bad_alloc when no memory can be mapped.
  SampleRecord* take(std::size_t n);

 private:
  struct Block {
    void* mapping = nullptr;
    std::size_t mapped = 0;    // bytes
    SampleRecord* records = nullptr;  // the first 2 MiB boundary in the mapping
    std::size_t capacity = 0, used = 0;  // records
  };
  std::mutex mutex_;
  std::vector<Block> blocks_;
};

// "12.0 GiB", "512 MiB", "1.00 MiB", "800 B": a byte count for messages (binary units, three
// significant digits, rounded down so that a count just above a limit never reads as below it).
std::string format_bytes(std::uint64_t bytes);

// Bitwise equality of size, offsets and every field of every record (so NaN scalars compare
// equal to NaN, and -0 differs from +0): what a file round trip must keep.
bool bitwise_equal(const SampleRecords& a, const SampleRecords& b) noexcept;

}  // namespace dvrdiff
