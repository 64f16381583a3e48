// RecordBands: the bands of rows a comparison renders records in cover the image once, in
// order, in multiples of 16 rows, sized from the densest band so far and growing at most
// fourfold from band to band.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "workflow/memory_limit.hpp"

namespace dvrdiff::workflow {
namespace {

// The bands of an image `height` rows high whose row y holds records_per_row(y) records.
std::vector<std::array<int, 2>> bands_of(int height, const std::function<std::size_t(int)>& records_per_row,
                                         std::uint64_t target = kRecordBandBytes) {
  RecordBands bands(height, target);
  std::vector<std::array<int, 2>> out;
  std::array<int, 2> rows{};
  while (bands.next(rows)) {
    std::size_t n = 0;
    for (int y = rows[0]; y < rows[1]; ++y) n += records_per_row(y);
    out.push_back(rows);
    bands.done(n);
    if (out.size() > 1000) break;
  }
  EXPECT_EQ(bands.count(), int(out.size()));
  return out;
}

void expect_cover(const std::vector<std::array<int, 2>>& bands, int height) {
  int at = 0, last = 0;
  for (const auto& b : bands) {
    EXPECT_EQ(b[0], at);
    EXPECT_GT(b[1], b[0]);
    EXPECT_TRUE((b[1] - b[0]) % kRecordBandRows == 0 || b[1] == height) << b[0] << ", " << b[1];
    if (last) {
      EXPECT_LE(b[1] - b[0], 4 * last) << "grows at most fourfold";
    }
    last = b[1] - b[0];
    at = b[1];
  }
  EXPECT_EQ(at, height);
}

TEST(RecordBands, DenseFramesTakeManyBandsSparseOnesFew) {
  // 20 M records over 256 rows (Gaussian splatting of the MRI head): 3 MB a row, so bands
  // of the smallest height, each within the target.
  const std::size_t dense = 20'000'000 / 256;
  const auto many = bands_of(256, [&](int) { return dense; });
  expect_cover(many, 256);
  EXPECT_EQ(many.size(), 16u);
  // A frame of few records: 16 rows, then as many as the growth allows.
  const auto few = bands_of(256, [](int) { return std::size_t(100); });
  expect_cover(few, 256);
  ASSERT_EQ(few.size(), 3u);
  EXPECT_EQ(few[1][1] - few[1][0], 64);
  // Empty rows at the top, then dense ones: the growth bound keeps the first dense band at
  // 4 x 16 rows, and the estimate then brings the bands back down.
  const auto mixed = bands_of(256, [&](int y) { return y < 16 ? std::size_t(0) : dense; });
  expect_cover(mixed, 256);
  EXPECT_EQ(mixed[1][1] - mixed[1][0], 64);
  for (std::size_t b = 2; b < mixed.size(); ++b) EXPECT_EQ(mixed[b][1] - mixed[b][0], 16);
  // Heights off the 16-row grid, and an image smaller than one band.
  expect_cover(bands_of(40, [&](int) { return dense; }), 40);
  expect_cover(bands_of(250, [](int) { return std::size_t(3); }), 250);
  const auto tiny = bands_of(7, [](int) { return std::size_t(1); });
  expect_cover(tiny, 7);
  EXPECT_EQ(tiny.size(), 1u);
}

}  // namespace
}  // namespace dvrdiff::workflow
