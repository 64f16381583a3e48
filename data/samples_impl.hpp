// Internal to data/: where a file's samples are and how they are laid out, and the one
// loader that reads them (raw or gzip, any endianness) into float32 for every reader.
// Nothing is half-loaded: the loader returns whole, checked samples or throws.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "core/volume_spec.hpp"

namespace dvrdiff::data::detail {

// One file holding a share of the samples (NRRD's "data file: LIST" has several).
struct DataSource {
  std::filesystem::path path;
  std::int64_t start = 0;      // where reading begins (an attached header's length)
  std::int64_t line_skip = 0;  // lines skipped before the data (before decompression)
  std::int64_t byte_skip = 0;  // bytes skipped after the lines (after decompression);
                               // -1: the data is the last bytes of the file (raw only)
};

struct SampleLayout {
  ScalarType type = ScalarType::U8;
  Endian endian = Endian::Little;
  bool gzip = false;
  Dims dims{0, 0, 0};
  std::int64_t count = 0;  // product of dims, checked
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::vector<DataSource> sources;  // split evenly, in order
};

// Reads and decodes the samples of `layout`. Errors start with the data file's path.
std::vector<float> load_samples(const SampleLayout& layout, bool allow_nonfinite);

// Decodes `bytes` (count * size of type) into floats. With !allow_nonfinite a NaN or Inf
// sample throws "<what>: sample K at (i,j,k) is NaN (...)".
std::vector<float> decode_samples(const std::string& bytes, ScalarType type, Endian endian,
                                  const Dims& dims, bool allow_nonfinite, const std::string& what);

// The Volume of a layout and its samples, with FileParams' spacing/origin overrides.
Volume finish_volume(const SampleLayout& layout, std::vector<float> values,
                     const FileParams& params);

// Size of a file, or an Input error "<path>: cannot open (reason)".
std::int64_t file_size_of(const std::filesystem::path& path);

// Round-trip text for a double ("0.1", "1e-07"), as written into headers and messages.
std::string format_number(double value);

}  // namespace dvrdiff::data::detail
