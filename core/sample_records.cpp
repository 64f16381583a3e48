#include "core/sample_records.hpp"

#include <cstring>
#include <string>

#include "core/error.hpp"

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
