// The shared sample decoding of data/samples_impl.hpp: every stored type in both byte
// orders, the conversions to float32 and their limits, scaling, and in-memory inflation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "data/samples_impl.hpp"
#include "tests/data/test_util.hpp"
#include "tests/data/volume_writers.hpp"

namespace dvrdiff::data::detail {
namespace {

using testing::error_of;

TEST(Samples, DecodesEveryStoredTypeInBothByteOrders) {
  struct Case {
    StoredType type;
    const char* name;
    std::vector<double> values;
    ScalarType volume;
  };
  const std::vector<Case> cases = {
      {StoredType::U8, "uint8", {0, 255, 7}, ScalarType::U8},
      {StoredType::I8, "int8", {-128, 127, -1}, ScalarType::I16},
      {StoredType::U16, "uint16", {0, 65535, 258}, ScalarType::U16},
      {StoredType::I16, "int16", {-32768, 32767, -2}, ScalarType::I16},
      {StoredType::U32, "uint32", {0, 4294967295.0, 16777217}, ScalarType::F32},
      {StoredType::I32, "int32", {-2147483648.0, 2147483647, -16777217}, ScalarType::F32},
      {StoredType::F32, "float32", {-0.0, 1e-42, 3.4e38}, ScalarType::F32},
      {StoredType::F64, "float64", {0.1, 1e-300, -3.4e38}, ScalarType::F32},
  };
  for (const Case& c : cases)
    for (bool big : {false, true}) {
      SCOPED_TRACE(std::string(c.name) + (big ? " big" : " little"));
      EXPECT_STREQ(stored_type_name(c.type), c.name);
      EXPECT_EQ(volume_type(c.type), c.volume);
      const std::string bytes = testing::encode_values(c.values, c.name, big);
      ASSERT_EQ(bytes.size(), 3 * stored_type_size(c.type));
      const std::vector<float> v = decode_samples(bytes, c.type, big ? Endian::Big : Endian::Little,
                                                  {3, 1, 1}, false, "x");
      ASSERT_EQ(v.size(), 3u);
      for (int n = 0; n < 3; ++n) {
        EXPECT_EQ(v[n], static_cast<float>(c.values[n])) << n;
        EXPECT_EQ(std::signbit(v[n]), std::signbit(c.values[n])) << n;
      }
    }
}

TEST(Samples, ScalesInDoubleAndRefusesValuesBeyondFloat32) {
  const std::string bytes = testing::encode_values({-32768, 3, 32767}, "int16", false);
  const std::vector<float> v =
      decode_samples(bytes, StoredType::I16, Endian::Little, {3, 1, 1}, false, "x", {0.25, 1000});
  EXPECT_EQ(v[0], -7192.0f);
  EXPECT_EQ(v[1], 1000.75f);
  EXPECT_EQ(v[2], 9191.75f);
  EXPECT_EQ(error_of([&] {
              decode_samples(bytes, StoredType::I16, Endian::Little, {3, 1, 1}, false, "x",
                             {1e35, 0});
            }),
            "x: sample 0 at (0,0,0) is -3.2768e+39 after scaling, beyond the float32 range "
            "(expected a magnitude of at most 3.4028234663852886e+38)");
  const std::string doubles = testing::encode_values({1, 2, 3.5e38, 4}, "float64", true);
  EXPECT_EQ(error_of([&] {
              decode_samples(doubles, StoredType::F64, Endian::Big, {2, 2, 1}, true, "y");
            }),
            "y: sample 2 at (0,1,0) is 3.5e+38, beyond the float32 range "
            "(expected a magnitude of at most 3.4028234663852886e+38)");
  const std::string nan = testing::encode_values({1, NAN}, "float64", false);
  EXPECT_EQ(error_of([&] {
              decode_samples(nan, StoredType::F64, Endian::Little, {2, 1, 1}, false, "z");
            }),
            "z: sample 1 at (1,0,0) is NaN (pass allow_nonfinite to accept non-finite samples)");
  EXPECT_TRUE(std::isnan(decode_samples(nan, StoredType::F64, Endian::Little, {2, 1, 1}, true, "z")[1]));
}

TEST(Samples, InflatesExactlyTheExpectedBytes) {
  const std::string data(5000, 'a');
  const std::string z = testing::zlib_bytes(data);
  const auto* p = reinterpret_cast<const unsigned char*>(z.data());
  EXPECT_EQ(inflate_exactly(p, z.size(), 5000, "b"), data);
  EXPECT_EQ(error_of([&] { inflate_exactly(p, z.size(), 4999, "b"); }),
            "b: too much data: expected 4999 bytes after decompression, found more");
  EXPECT_EQ(error_of([&] { inflate_exactly(p, z.size(), 5001, "b"); }),
            "b: truncated data: expected 5001 bytes, found 5000 after decompression");
  EXPECT_EQ(error_of([&] { inflate_exactly(p, z.size() / 2, 5000, "b"); }).substr(0, 40),
            "b: truncated data: expected 5000 bytes, ");
  EXPECT_EQ(error_of([&] {
              inflate_exactly(reinterpret_cast<const unsigned char*>("nonsense"), 8, 10, "b");
            }),
            "b: zlib data is corrupt (zlib: incorrect header check)");
  // A claim of 2^40 bytes over a few bytes of stream fails without allocating the claim.
  EXPECT_EQ(error_of([&] { inflate_exactly(p, z.size(), std::int64_t{1} << 40, "b"); }),
            "b: truncated data: expected 1099511627776 bytes, found 5000 after decompression");
}

}  // namespace
}  // namespace dvrdiff::data::detail
