#include "model/sample_records.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>
#include <utility>

#include "base/error.hpp"

namespace dvrdiff {
namespace {

SampleRecord rec(float t0, float alpha) {
  SampleRecord r;
  r.t0 = t0;
  r.t1 = t0 + 1;
  r.alpha = alpha;
  return r;
}

TEST(SampleRecords, OffsetsFollowPixelOrder) {
  std::vector<std::vector<SampleRecord>> lists(6);
  lists[0] = {rec(0, 0.1f), rec(1, 0.2f)};
  lists[4] = {rec(5, 0.5f)};
  const auto r = SampleRecords::from_lists(3, 2, lists);
  EXPECT_EQ(r.total(), 3u);
  EXPECT_EQ(r.count(0), 2u);
  EXPECT_EQ(r.count(1), 0u);
  EXPECT_EQ(r.pixel(1, 1).size(), 1u);
  EXPECT_EQ(r.pixel(1, 1)[0].t0, 5.0f);
  EXPECT_EQ(r.offsets().back(), 3u);
}

TEST(SampleRecords, FromCountsChecksTheTotal) {
  const std::uint32_t counts[] = {1, 0, 2, 0};
  std::vector<SampleRecord> recs = {rec(0, 0), rec(1, 0), rec(2, 0)};
  const auto r = SampleRecords::from_counts(2, 2, counts, recs);
  EXPECT_EQ(r.pixel(0, 1).size(), 2u);
  recs.pop_back();
  try {
    SampleRecords::from_counts(2, 2, counts, recs);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sample records: counts add up to 3 but 2 records are present");
  }
}

TEST(SampleRecords, BitwiseEqualTreatsNanAsEqualAndSignedZeroAsDifferent) {
  std::vector<std::vector<SampleRecord>> a(1), b(1);
  a[0] = {rec(0, 0.5f)};
  b[0] = {rec(0, 0.5f)};
  const auto ra = SampleRecords::from_lists(1, 1, a);
  auto rb = SampleRecords::from_lists(1, 1, b);
  EXPECT_TRUE(std::isnan(ra.records()[0].scalar));
  EXPECT_TRUE(bitwise_equal(ra, rb));
  EXPECT_FALSE(ra == rb);  // operator== follows IEEE: NaN != NaN
  b[0][0].t0 = -0.0f;
  a[0][0].t0 = 0.0f;
  EXPECT_FALSE(bitwise_equal(SampleRecords::from_lists(1, 1, a), SampleRecords::from_lists(1, 1, b)));
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// A 3 x 2 image in tiles of 2: tile 0 holds pixels (0,0) (1,0) (0,1) (1,1), tile 1 the
// 1-wide column (2,0) (2,1); records come out in image pixel order.
TEST(SampleRecords, FromTilesGathersInPixelOrder) {
  auto r = [](float t) {
    SampleRecord s;
    s.t0 = t;
    return s;
  };
  const std::vector<std::vector<SampleRecord>> records = {{r(0), r(1), r(1.5f), r(3)}, {r(2), r(5)}};
  const std::vector<std::vector<std::uint32_t>> counts = {{1, 2, 0, 1}, {1, 1}};
  const auto s = SampleRecords::from_tiles(3, 2, 2, {records[0], records[1]}, counts);
  ASSERT_EQ(s.total(), 6u);
  EXPECT_EQ(s.pixel(0, 0)[0].t0, 0.0f);
  ASSERT_EQ(s.pixel(1, 0).size(), 2u);
  EXPECT_EQ(s.pixel(1, 0)[1].t0, 1.5f);
  EXPECT_EQ(s.pixel(2, 0)[0].t0, 2.0f);
  EXPECT_EQ(s.pixel(0, 1).size(), 0u);
  EXPECT_EQ(s.pixel(1, 1)[0].t0, 3.0f);
  EXPECT_EQ(s.pixel(2, 1)[0].t0, 5.0f);
}

// The arena hands out disjoint, writable room for lists of any size, from several threads,
// and keeps it until it is destroyed.
TEST(RecordArena, TakesDisjointRoomThatStaysValid) {
  RecordArena arena;
  EXPECT_EQ(arena.take(0), nullptr);
  std::vector<std::pair<SampleRecord*, std::size_t>> lists;
  std::mutex m;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) {
        // Sizes from 1 record to several MiB (one list larger than a 64 MiB block).
        const std::size_t n = i == 49 && t == 0 ? (std::size_t(70) << 20) / sizeof(SampleRecord) : std::size_t(1 + 997 * i);
        SampleRecord* p = arena.take(n);
        for (std::size_t k = 0; k < n; k += 97) p[k].t0 = float(t), p[k].t1 = float(i);
        p[n - 1].t0 = float(t), p[n - 1].t1 = float(i);
        std::lock_guard<std::mutex> lock(m);
        lists.push_back({p, n});
      }
    });
  for (auto& th : threads) th.join();
  std::sort(lists.begin(), lists.end());
  for (std::size_t k = 0; k + 1 < lists.size(); ++k)
    EXPECT_LE(lists[k].first + lists[k].second, lists[k + 1].first) << "lists overlap";
  for (const auto& [p, n] : lists) EXPECT_EQ(p[n - 1].t0, p[0].t0);  // still what was written
}

}  // namespace
}  // namespace dvrdiff
