// RenderOptions::max_record_bytes: a frame whose sample records would need more memory than
// the limit stops with a RecordLimitError (an Input error, exit 3 in the CLI) instead of
// running the machine out of memory; under the limit, the frame is bit for bit the frame
// rendered without one. Every preset, 1 and 2 threads. Rows of docs/robustness.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "specs/presets.hpp"
#include "model/sample_records.hpp"
#include "render/render.hpp"

namespace dvrdiff {
namespace {

// A soft ball in 20³ voxels: every engine records several contributions per pixel.
Volume ball() {
  const int n = 20;
  std::vector<float> v(std::size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::hypot(x - 9.5, y - 9.5, z - 9.5) / 9.5;
        v[std::size_t((z * n + y) * n + x)] = float(std::max(0.0, 255.0 * (1.0 - r * r)));
      }
  return Volume({n, n, n}, std::move(v));
}

Spec small(std::string_view preset) {
  Spec s = preset_spec(preset);
  s.image.width = s.image.height = 48;
  return s;
}

bool same_image(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (std::size_t i = 0; i < a.pixels().size(); ++i) {
    const Rgba &p = a.pixels()[i], &q = b.pixels()[i];
    if (std::memcmp(&p, &q, sizeof p) != 0) return false;
  }
  return true;
}

TEST(RecordLimit, UnderTheLimitTheFrameIsTheUnlimitedOne) {
  const Volume volume = ball();
  for (const auto& info : preset_infos()) {
    const Spec spec = small(info.name);
    RenderOptions free;
    free.records = true;
    free.threads = 1;
    const Frame reference = render(spec, volume, free);
    ASSERT_TRUE(reference.records) << info.name;
    const std::uint64_t bytes = reference.records->records().size() * sizeof(SampleRecord);
    ASSERT_GT(reference.records->records().size(), std::size_t(48 * 48)) << info.name << ": too few records to test";
    for (int threads : {1, 2}) {
      RenderOptions limited = free;
      limited.threads = threads;
      // Each engine holds a tile's (or a pixel's) lists and the gathered frame at once, and a
      // pixel's list grows by doubling: 4x the records is enough for all of them.
      limited.max_record_bytes = 4 * bytes;
      const Frame f = render(spec, volume, limited);
      ASSERT_TRUE(f.records) << info.name;
      EXPECT_TRUE(bitwise_equal(*f.records, *reference.records)) << info.name << ", " << threads << " threads";
      EXPECT_TRUE(same_image(f.image, reference.image)) << info.name << ", " << threads << " threads";
    }
  }
}

TEST(RecordLimit, OverTheLimitTheRenderStopsWithAnInputError) {
  const Volume volume = ball();
  for (const auto& info : preset_infos()) {
    const Spec spec = small(info.name);
    RenderOptions o;
    o.records = true;
    const Frame reference = render(spec, volume, o);
    const std::uint64_t bytes = reference.records->records().size() * sizeof(SampleRecord);
    for (int threads : {1, 2}) {
      o.threads = threads;
      o.max_record_bytes = bytes / 4;
      try {
        (void)render(spec, volume, o);
        ADD_FAILURE() << info.name << ": rendered " << bytes << " bytes of records under a limit of " << bytes / 4;
      } catch (const RecordLimitError& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("sample records need more than the limit of " + format_bytes(bytes / 4), 0), 0u)
            << info.name << ": " << m;
      }
    }
    // Without records, the limit is not consulted.
    RenderOptions image_only;
    image_only.max_record_bytes = 1;
    EXPECT_TRUE(same_image(render(spec, volume, image_only).image, reference.image)) << info.name;
  }
}

// With 256 tiles or more under a limit, the ray caster first renders 1 in 64 of its tiles
// (at least 16) to estimate the frame's records: a frame estimated at over twice the limit
// is refused before the rest is rendered, and a frame that goes on is still the same bits.
TEST(RecordLimit, RayCasterEstimatesFromASampleOfTiles) {
  const Volume volume = ball();
  for (std::string_view preset : {"levoy", "shear-warp", "voltx", "opacity-weighting"}) {
    Spec spec = preset_spec(preset);
    spec.image.width = spec.image.height = 256;  // 256 tiles of 16x16
    RenderOptions free;
    free.records = true;
    const Frame reference = render(spec, volume, free);
    const std::uint64_t bytes = reference.records->records().size() * sizeof(SampleRecord);
    RenderOptions o = free;
    o.max_record_bytes = bytes / 8;
    try {
      (void)render(spec, volume, o);
      ADD_FAILURE() << preset << ": rendered under a limit of an eighth of its records";
    } catch (const RecordLimitError& e) {
      EXPECT_NE(std::string(e.what()).find(" for the whole frame, estimated from 16 of 256 tiles spread over the image"),
                std::string::npos)
          << preset << ": " << e.what();
    }
    for (int threads : {1, 2}) {
      o.threads = threads;
      o.max_record_bytes = 4 * bytes;
      const Frame f = render(spec, volume, o);
      EXPECT_TRUE(bitwise_equal(*f.records, *reference.records)) << preset << ", " << threads << " threads";
      EXPECT_TRUE(same_image(f.image, reference.image)) << preset << ", " << threads << " threads";
      FrameStats expected = reference.stats;  // the counters; the times and threads are this run's
      expected.threads = f.stats.threads;
      expected.render_ms = f.stats.render_ms, expected.setup_ms = f.stats.setup_ms;
      expected.embree_ms = f.stats.embree_ms;
      EXPECT_EQ(f.stats.to_json().dump(), expected.to_json().dump()) << preset << ": the counters differ";
    }
  }
}

TEST(RecordLimit, BudgetCountsAndReports) {
  RecordBudget budget(1000, 4);
  budget.charge(600);
  budget.unit_done();
  budget.release(100);
  EXPECT_EQ(budget.charged(), 500u);
  budget.charge(500);  // exactly the limit: allowed
  try {
    budget.charge(1);
    FAIL() << "1001 bytes under a limit of 1000";
  } catch (const RecordLimitError& e) {
    EXPECT_STREQ(e.what(),
                 "sample records need more than the limit of 1000 B: 1001 B after 1 of 4 tiles (about 3.91 KiB for "
                 "the whole frame at that rate)");
  }
  RecordBudget none(0, 1);
  none.charge(std::uint64_t(1) << 62);  // 0: no limit
  EXPECT_EQ(none.charged(), std::uint64_t(1) << 62);
  RecordBudget first(10, 3, "batches of splats");
  try {
    first.charge(11);
    FAIL();
  } catch (const RecordLimitError& e) {
    EXPECT_STREQ(e.what(), "sample records need more than the limit of 10 B (passed before the first of 3 batches of "
                           "splats was done)");
  }
}

TEST(RecordLimit, FormatBytesNeverRoundsUpToTheLimit) {
  EXPECT_EQ(format_bytes(0), "0 B");
  EXPECT_EQ(format_bytes(1023), "1023 B");
  EXPECT_EQ(format_bytes(1024), "1.00 KiB");
  EXPECT_EQ(format_bytes(1024 * 1024 - 1), "1023 KiB");
  EXPECT_EQ(format_bytes(1024 * 1024), "1.00 MiB");
  EXPECT_EQ(format_bytes(1024 * 1024 + 1), "1.00 MiB");
  EXPECT_EQ(format_bytes(std::uint64_t(12) << 30), "12.0 GiB");
  EXPECT_EQ(format_bytes(std::uint64_t(1) << 63), "8.00 EiB");
}

}  // namespace
}  // namespace dvrdiff
