#include "model/volume.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

namespace dvrdiff {
namespace {

TEST(Volume, IndexIsXFastestAndRangeIsCached) {
  std::vector<float> v(2 * 3 * 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i) - 5.0f;
  const Volume vol({2, 3, 4}, v);
  EXPECT_EQ(vol.index(1, 0, 0), 1u);
  EXPECT_EQ(vol.index(0, 1, 0), 2u);
  EXPECT_EQ(vol.index(0, 0, 1), 6u);
  EXPECT_EQ(vol.at(1, 2, 3), 23.0f - 5.0f);
  EXPECT_EQ(vol.range().min, -5.0f);
  EXPECT_EQ(vol.range().max, 18.0f);
}

TEST(Volume, BoundaryRules) {
  const Volume vol({2, 1, 1}, {3.0f, 7.0f});
  EXPECT_EQ(vol.at(-1, 0, 0, Boundary::Zero), 0.0f);
  EXPECT_EQ(vol.at(-1, 0, 0, Boundary::Clamp), 3.0f);
  EXPECT_EQ(vol.at(5, -2, 9, Boundary::Clamp), 7.0f);
  EXPECT_EQ(vol.at(1, 0, 0, Boundary::Zero), 7.0f);
}

TEST(Volume, RejectsBadSpacingAndSizes) {
  try {
    Volume({1, 1, 1}, {0.0f}, {1.0, 0.0, 1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "volume: spacing on axis 1 is 0.000000 (expected a finite value > 0)");
  }
  EXPECT_THROW(Volume({2, 2, 2}, {0.0f}), Error);
  try {
    checked_sample_count({1 << 20, 1 << 20, 1 << 20}, "big.raw");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_STREQ(e.what(),
                 "big.raw: dimensions 1048576x1048576x1048576 exceed the limit of 4294967296 samples");
  }
  EXPECT_THROW(checked_sample_count({0, 1, 1}, "x"), Error);
}

TEST(Volume, RectilinearCoordinates) {
  const Volume vol = Volume::rectilinear({3, 1, 1}, {1, 2, 3}, {{{0.0, 1.0, 4.0}, {2.0}, {5.0}}});
  EXPECT_EQ(vol.grid(), GridKind::Rectilinear);
  EXPECT_DOUBLE_EQ(vol.coordinate(0, 2), 4.0);
  EXPECT_DOUBLE_EQ(vol.spacing()[0], 2.0);
  EXPECT_DOUBLE_EQ(vol.origin()[1], 2.0);
  EXPECT_THROW(Volume::rectilinear({3, 1, 1}, {1, 2, 3}, {{{0.0, 1.0, 1.0}, {2.0}, {5.0}}}),
               Error);
}

TEST(Volume, NonFiniteSamplesStayOutOfTheRange) {
  const Volume vol({3, 1, 1}, {NAN, 2.0f, -1.0f});
  EXPECT_EQ(vol.range().min, -1.0f);
  EXPECT_EQ(vol.range().max, 2.0f);
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

TEST(Volume, IntegerSamplesAreKeptInTheirType) {
  const Volume u8({2, 2, 1}, std::vector<std::uint8_t>{0, 7, 200, 255});
  EXPECT_EQ(u8.storage_type(), ScalarType::U8);
  EXPECT_EQ(u8.source_type(), ScalarType::U8);  // integer samples are their own source type
  EXPECT_EQ(u8.sample_bytes(), 4u);
  EXPECT_EQ(u8.at(0, 1, 0), 200.0f);
  EXPECT_EQ(u8.at(-1, 0, 0, Boundary::Clamp), 0.0f);
  EXPECT_EQ(u8.float_values(), (std::vector<float>{0, 7, 200, 255}));
  EXPECT_EQ(u8.range().min, 0.0f);
  EXPECT_EQ(u8.range().max, 255.0f);
  const Volume i16({3, 1, 1}, std::vector<std::int16_t>{-32768, 0, 32767});
  EXPECT_EQ(i16.storage_type(), ScalarType::I16);
  EXPECT_EQ(i16.sample_bytes(), 6u);
  EXPECT_EQ(i16.range().min, -32768.0f);
  EXPECT_EQ(i16.value(2), 32767.0f);
  const Volume u16({1, 1, 2}, std::vector<std::uint16_t>{65535, 1});
  EXPECT_EQ(u16.at(0, 0, 0), 65535.0f);
  // visit() hands the samples over in their type.
  EXPECT_EQ(u16.visit([](auto s) { return sizeof(s[0]); }), 2u);
  // float32 samples keep the source type they are given.
  const Volume f({1, 1, 1}, {3.0f}, {1, 1, 1}, {0, 0, 0}, ScalarType::U16);
  EXPECT_EQ(f.storage_type(), ScalarType::F32);
  EXPECT_EQ(f.source_type(), ScalarType::U16);
  EXPECT_THROW(Volume({2, 2, 2}, std::vector<std::uint8_t>(7)), Error);
}

TEST(Volume, CopiesShareTheSamplesAndStayValid) {
  std::optional<Volume> a(Volume({2, 1, 1}, std::vector<std::uint8_t>{5, 9}));
  const Volume b = *a;
  Volume c;
  c = *a;
  a.reset();  // the copies keep the samples alive
  EXPECT_EQ(b.at(1, 0, 0), 9.0f);
  EXPECT_EQ(c.at(0, 0, 0), 5.0f);
  EXPECT_EQ(b.data(), c.data());
  Volume d = std::move(c);
  EXPECT_EQ(d.at(1, 0, 0), 9.0f);
}

}  // namespace
}  // namespace dvrdiff
