// Shared by the io tests: a scratch directory per test, float bit patterns that stress a
// lossless round trip, and bitwise comparison of images.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "model/image.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff::io::test {

// A fresh directory per test (tests/support/temp_dir.hpp).
class ScratchDir : public dvrdiff::test::TempDir {
 public:
  ScratchDir() : TempDir("dvrdiff-io") {}
};

// Floats that a lossy or converting path would change: -0.0, denormals, huge values,
// infinities, NaNs with payloads, and ordinary values.
inline float tricky_float(std::mt19937& rng) {
  static constexpr std::uint32_t kSpecial[] = {
      0x80000000u,  // -0.0
      0x00000001u,  // smallest denormal
      0x807fffffu,  // largest negative denormal
      0x7f7fffffu,  // FLT_MAX
      0xff7fffffu,  // -FLT_MAX
      0x7f800000u,  // +inf
      0xff800000u,  // -inf
      0x7fc00001u,  // quiet NaN with payload
      0xffa5a5a5u,  // negative signalling-pattern NaN
      0x3f800000u,  // 1
  };
  const std::uint32_t pick = rng() % 16;
  if (pick < std::size(kSpecial)) return std::bit_cast<float>(kSpecial[pick]);
  if (pick < 13) return std::uniform_real_distribution<float>(-2.0f, 2.0f)(rng);
  return std::bit_cast<float>(static_cast<std::uint32_t>(rng()));  // any bit pattern
}

inline bool same_bits(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// Equal size, channel names (in order) and every value bit for bit.
inline ::testing::AssertionResult images_bitwise_equal(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    return ::testing::AssertionFailure() << "sizes differ";
  if (std::memcmp(a.pixels().data(), b.pixels().data(), a.pixel_count() * sizeof(Rgba)) != 0)
    return ::testing::AssertionFailure() << "RGBA values differ";
  if (a.channels().size() != b.channels().size())
    return ::testing::AssertionFailure() << "channel counts differ";
  for (std::size_t c = 0; c < a.channels().size(); ++c) {
    const auto& x = a.channels()[c];
    const auto& y = b.channels()[c];
    if (x.name != y.name)
      return ::testing::AssertionFailure() << "channel " << c << ": " << x.name << " vs " << y.name;
    if (std::memcmp(x.values.data(), y.values.data(), x.values.size() * sizeof(float)) != 0)
      return ::testing::AssertionFailure() << "channel " << x.name << " values differ";
  }
  return ::testing::AssertionSuccess();
}

// Truncates `path` to half its size.
inline void truncate_to_half(const std::filesystem::path& path) {
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
}

// Runs f, expects a dvrdiff::Error of `kind`, and returns it.
template <class F>
Error expect_error(ErrorKind kind, F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    return e;
  }
  ADD_FAILURE() << "no dvrdiff::Error thrown";
  return Error(ErrorKind::Internal, "");
}

// Whether the error's message names `path`.
inline bool names(const Error& e, const std::filesystem::path& path) {
  return std::string(e.what()).find(path.string()) != std::string::npos;
}

}  // namespace dvrdiff::io::test
