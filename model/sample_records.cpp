#include "model/sample_records.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>

#include "base/error.hpp"

namespace dvrdiff {

SampleRecords::SampleRecords(int width, int height) : width_(width), height_(height) {
  if (width < 0 || height < 0)
    throw Error(ErrorKind::Internal, "sample records: negative size");
  offsets_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) + 1, 0);
}

SampleRecords SampleRecords::from_lists(int width, int height,
                                        const std::vector<std::vector<SampleRecord>>& per_pixel) {
  SampleRecords out(width, height);
  if (per_pixel.size() != out.pixel_count())
    throw Error(ErrorKind::Internal, "sample records: " + std::to_string(per_pixel.size()) +
                                         " lists for " + std::to_string(out.pixel_count()) +
                                         " pixels");
  std::size_t total = 0;
  for (const auto& list : per_pixel) total += list.size();
  out.records_.reserve(total);
  for (std::size_t p = 0; p < per_pixel.size(); ++p) {
    out.records_.insert(out.records_.end(), per_pixel[p].begin(), per_pixel[p].end());
    out.offsets_[p + 1] = out.records_.size();
  }
  return out;
}

SampleRecords SampleRecords::from_counts(int width, int height,
                                         std::span<const std::uint32_t> counts,
                                         std::vector<SampleRecord> records) {
  SampleRecords out(width, height);
  if (counts.size() != out.pixel_count())
    throw Error(ErrorKind::Input, "sample records: " + std::to_string(counts.size()) +
                                      " counts for " + std::to_string(out.pixel_count()) +
                                      " pixels");
  std::uint64_t sum = 0;
  for (std::size_t p = 0; p < counts.size(); ++p) {
    sum += counts[p];
    out.offsets_[p + 1] = sum;
  }
  if (sum != records.size())
    throw Error(ErrorKind::Input, "sample records: counts add up to " + std::to_string(sum) +
                                      " but " + std::to_string(records.size()) +
                                      " records are present");
  out.records_ = std::move(records);
  return out;
}

SampleRecords SampleRecords::from_tiles(int width, int height, int tile,
                                        const std::vector<std::span<const SampleRecord>>& records,
                                        const std::vector<std::vector<std::uint32_t>>& counts) {
  const int tiles_x = (width + tile - 1) / tile;
  // Where each tile's pixels start in its record list.
  std::vector<std::vector<std::size_t>> starts(counts.size());
  std::size_t total = 0;
  for (std::size_t t = 0; t < counts.size(); ++t) {
    starts[t].resize(counts[t].size());
    std::size_t offset = 0;
    for (std::size_t p = 0; p < counts[t].size(); ++p) {
      starts[t][p] = offset;
      offset += counts[t][p];
    }
    total += offset;
  }
  std::vector<std::uint32_t> pixel_counts(std::size_t(width) * std::size_t(height));
  std::vector<SampleRecord> all;
  all.reserve(total);
  advise_huge_pages(all.data(), total * sizeof(SampleRecord));
  // A tile's pixels of one image row are consecutive in its list: one copy per tile row.
  for (int y = 0; y < height; ++y)
    for (int x0 = 0; x0 < width; x0 += tile) {
      const std::size_t t = std::size_t(y / tile) * std::size_t(tiles_x) + std::size_t(x0 / tile);
      const int tile_width = std::min(tile, width - x0);
      const std::size_t p0 = std::size_t(y % tile) * std::size_t(tile_width);
      std::size_t n = 0;
      for (int i = 0; i < tile_width; ++i) {
        const std::uint32_t c = counts[t][p0 + std::size_t(i)];
        pixel_counts[std::size_t(y) * std::size_t(width) + std::size_t(x0 + i)] = c;
        n += c;
      }
      const auto first = records[t].begin() + std::ptrdiff_t(starts[t][p0]);
      all.insert(all.end(), first, first + std::ptrdiff_t(n));
    }
  return from_counts(width, height, pixel_counts, std::move(all));
}

void advise_huge_pages(void* data, std::size_t bytes) noexcept {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void populate_pages(void* data, std::size_t bytes) noexcept {
#ifdef MADV_POPULATE_WRITE
  const auto page = std::uintptr_t(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)data, (void)bytes;
#endif
}

RecordArena::~RecordArena() {
  for (const Block& b : blocks_) ::munmap(b.mapping, b.mapped);
}

SampleRecord* RecordArena::take(std::size_t n) {
  static_assert(std::is_trivially_copyable_v<SampleRecord> && std::is_trivially_destructible_v<SampleRecord>,
                "records are copied into raw memory");
  if (n == 0) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (blocks_.empty() || blocks_.back().capacity - blocks_.back().used < n) {
    constexpr std::size_t kHuge = std::size_t(2) << 20, kMinimum = std::size_t(64) << 20;
    const std::size_t bytes = std::max(kMinimum, (n * sizeof(SampleRecord) + kHuge - 1) / kHuge * kHuge);
    Block b;
    b.mapped = bytes + kHuge;  // room to start on a 2 MiB boundary
    b.mapping = ::mmap(nullptr, b.mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (b.mapping == MAP_FAILED) throw std::bad_alloc();
    const std::uintptr_t first = (reinterpret_cast<std::uintptr_t>(b.mapping) + kHuge - 1) & ~std::uintptr_t(kHuge - 1);
    b.records = reinterpret_cast<SampleRecord*>(first);
    advise_huge_pages(b.records, bytes);
    b.capacity = bytes / sizeof(SampleRecord);
    blocks_.push_back(b);
  }
  Block& b = blocks_.back();
  SampleRecord* out = b.records + b.used;
  b.used += n;
  return out;
}

std::string format_bytes(std::uint64_t bytes) {
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = double(bytes);
  int u = 0;
  while (v >= 1024 && u < 6) v /= 1024, ++u;
  char text[32];
  if (u == 0) {
    std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    const int decimals = v < 10 ? 2 : v < 100 ? 1 : 0;
    const double scale = decimals == 2 ? 100 : decimals == 1 ? 10 : 1;
    std::snprintf(text, sizeof text, "%.*f %s", decimals, std::floor(v * scale) / scale, kUnits[u]);
  }
  return text;
}

namespace {
std::string over_the_limit(std::uint64_t limit) {
  return "sample records need more than the limit of " + format_bytes(limit);
}
}  // namespace

void RecordBudget::refuse_estimate(double estimate, const std::string& from) const {
  throw RecordLimitError(ErrorKind::Input, over_the_limit(limit_) + ": about " +
                                               format_bytes(std::uint64_t(std::min(estimate, 1.8e19))) +
                                               " for the whole frame, estimated from " + from);
}

void RecordBudget::exceeded(std::uint64_t now) const {
  const std::size_t done = done_.load(std::memory_order_relaxed);
  std::string message = over_the_limit(limit_);
  if (done > 0 && done < units_)
    message += ": " + format_bytes(now) + " after " + std::to_string(done) + " of " + std::to_string(units_) + " " +
               unit_name_ + " (about " + format_bytes(std::uint64_t(double(now) * double(units_) / double(done))) +
               " for the whole frame at that rate)";
  else
    message += " (passed before the first of " + std::to_string(units_) + " " + unit_name_ + " was done)";
  throw RecordLimitError(ErrorKind::Input, message);
}

bool bitwise_equal(const SampleRecords& a, const SampleRecords& b) noexcept {
  if (a.width() != b.width() || a.height() != b.height() || a.offsets() != b.offsets())
    return false;
  const auto& ra = a.records();
  const auto& rb = b.records();
  for (std::size_t i = 0; i < ra.size(); ++i) {
    const SampleRecord& x = ra[i];
    const SampleRecord& y = rb[i];
    const float fx[] = {x.t0, x.t1, x.scalar, x.r, x.g, x.b, x.alpha, x.alpha_raw,
                        x.accumulated_alpha};
    const float fy[] = {y.t0, y.t1, y.scalar, y.r, y.g, y.b, y.alpha, y.alpha_raw,
                        y.accumulated_alpha};
    if (std::memcmp(fx, fy, sizeof fx) != 0 || x.source != y.source) return false;
  }
  return true;
}

}  // namespace dvrdiff
