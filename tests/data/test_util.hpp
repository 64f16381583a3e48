// Helpers for the data tests: a fresh temporary folder per test, file writing, a check of
// the dvrdiff::Error a call throws, and a small volume exercising each sample type.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "model/volume.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff::data::testing {

// A fresh directory per test (tests/support/temp_dir.hpp).
class TempDir : public dvrdiff::test::TempDir {
 public:
  TempDir() : dvrdiff::test::TempDir("dvrdiff-data") {}
};

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The message of the dvrdiff::Error that `f` throws (fails the test if it throws none or
// throws one of another kind).
template <class F>
std::string error_of(F&& f, ErrorKind kind = ErrorKind::Input) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(kind)) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no dvrdiff::Error thrown";
  return {};
}

// A 5x4x3 volume whose values fit `type` and include its extremes.
inline Volume sample_volume(ScalarType type) {
  const Dims dims{5, 4, 3};
  std::vector<float> v(60);
  for (int n = 0; n < 60; ++n) {
    switch (type) {
      case ScalarType::U8: v[n] = float((n * 37) % 256); break;
      case ScalarType::U16: v[n] = float((n * 4099) % 65536); break;
      case ScalarType::I16: v[n] = float((n * 4099) % 65536 - 32768); break;
      case ScalarType::F32: v[n] = std::ldexp(float(n) - 29.3f, n % 40 - 20); break;
    }
  }
  if (type == ScalarType::U8) v[1] = 255, v[2] = 0;
  if (type == ScalarType::U16) v[1] = 65535;
  if (type == ScalarType::I16) v[1] = 32767, v[2] = -32768;
  if (type == ScalarType::F32) v[1] = -0.0f, v[2] = 1e-42f, v[3] = 3.4e38f;  // denormal too
  return Volume(dims, std::move(v), {0.5, 1.25, 3}, {-1, 0.1, 7}, type);
}

}  // namespace dvrdiff::data::testing
