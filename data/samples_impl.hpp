// Internal to data/: where a file's samples are and how they are laid out, and the one
// loader that reads them (raw or gzip/zlib, any endianness, any stored type, optionally
// scaled) for every reader: 8- and 16-bit integers as they are, everything else as float32. Nothing is half-loaded: the loader returns whole,
// checked samples or throws.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data::detail {

// The sample types volume files store. The four of ScalarType are read as they are; the
// others are converted (docs/data.md, "Stored sample types"): int8 to int16 exactly,
// uint32, int32 and float64 to float32, rounded to nearest.
enum class StoredType { U8, I8, U16, I16, U32, I32, F32, F64 };

std::size_t stored_type_size(StoredType type) noexcept;
// "uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64".
const char* stored_type_name(StoredType type) noexcept;
StoredType stored_type(ScalarType type) noexcept;
// The Volume's source_type for unscaled samples of `type`: itself for the four, int16 for
// int8, float32 for the rest.
ScalarType volume_type(StoredType type) noexcept;

// value * slope + intercept, applied in double to every sample (NIfTI's scl_slope and
// scl_inter). The identity (1, 0) is no scaling.
struct Scaling {
  double slope = 1.0;
  double intercept = 0.0;
  bool applies() const noexcept { return !(slope == 1.0 && intercept == 0.0); }
};

// One file holding a share of the samples (NRRD's "data file: LIST" has several).
struct DataSource {
  std::filesystem::path path;
  std::int64_t start = 0;      // where reading begins (an attached header's length)
  std::int64_t line_skip = 0;  // lines skipped before the data (before decompression)
  std::int64_t byte_skip = 0;  // bytes skipped after the lines (after decompression);
                               // -1: the data is the last bytes of the file (raw only)
};

struct SampleLayout {
  StoredType type = StoredType::U8;
  Endian endian = Endian::Little;
  bool gzip = false;          // a gzip or zlib stream (zlib detects which)
  const char* codec = "gzip";  // its name in messages: "gzip", "zlib"
  Scaling scaling;
  Dims dims{0, 0, 0};
  std::int64_t count = 0;  // product of dims, checked
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::vector<DataSource> sources;  // split evenly, in order
  ReadBox* box = nullptr;  // only these grid points (read_volume(params, box)); null: all
};

// Reads and decodes the samples of `layout` (decode_stored). Errors start with the data
// file's path.
Samples load_samples(const SampleLayout& layout, bool allow_nonfinite);

// The samples as a Volume keeps them: unscaled uint8, uint16 and int16 in their type, int8 as
// int16 (exact), everything else decode_samples() (float32).
Samples decode_stored(const std::string& bytes, StoredType type, Endian endian, const Dims& dims,
                      bool allow_nonfinite, const std::string& what, Scaling scaling = {});

// Decodes `bytes` (count * size of type) into floats, scaled by `scaling`. With
// !allow_nonfinite a NaN or Inf sample throws "<what>: sample K at (i,j,k) is NaN (...)";
// a converted or scaled value beyond the float32 range always throws.
std::vector<float> decode_samples(const std::string& bytes, StoredType type, Endian endian,
                                  const Dims& dims, bool allow_nonfinite, const std::string& what,
                                  Scaling scaling = {});

// Inflates one whole zlib or gzip stream held in memory into exactly `expected` bytes; more
// or fewer, or corrupt data, is an Input error "<what>: ...". Never allocates more than
// expected + 1 bytes.
std::string inflate_exactly(const unsigned char* data, std::size_t size, std::int64_t expected,
                            const std::string& what);

// The first bytes (at most `limit`) that the gzip stream in `path` inflates to, for reading
// the header of a gzip-compressed file; fewer when the stream is shorter. An Input error
// when the file is missing or the stream is corrupt before `limit` bytes.
std::string inflate_prefix(const std::filesystem::path& path, std::size_t limit);

// The whole of a file (at most `limit` bytes, else an Input error naming it).
std::string read_whole_file(const std::filesystem::path& path, std::int64_t limit);

// The samples of one source as they are in the file (before decoding): exactly `expected`
// bytes after the source's start, line skip and byte skip, inflated by zlib (`codec` names
// the stream in messages). Errors start with the source's path.
std::string read_gzip_source(const DataSource& source, std::int64_t expected, const char* codec);

// Helpers of the loaders: "1 byte", "8 bytes"; the truncated-data error; an open file or
// an Input error; the offset after `source.start` and `source.line_skip` lines.
std::string bytes_text(std::int64_t n);
[[noreturn]] void throw_truncated(const std::filesystem::path& path, std::int64_t expected,
                                  std::int64_t found, const char* note = "");
std::ifstream open_input(const std::filesystem::path& path);
std::int64_t skip_lines(std::ifstream& in, const DataSource& source, std::int64_t size);

// The Volume of a layout and its samples, with FileParams' spacing/origin overrides.
Volume finish_volume(const SampleLayout& layout, Samples values, const FileParams& params);

// The words of a header value, split at white space.
std::vector<std::string> split_words(std::string_view text);
// Exactly `n` finite numbers, the words of `text`. Otherwise calls `fail` (which throws) with
// the end of a message for the caller to put its key in front of: " has K values (expected N)"
// or ": \"WORD\" is not a finite number".
std::vector<double> finite_numbers(std::string_view text, std::size_t n,
                                   const std::function<void(const std::string&)>& fail);

// Size of a file, or an Input error "<path>: cannot open (reason)".
std::int64_t file_size_of(const std::filesystem::path& path);

// Round-trip text for a double ("0.1", "1e-07"), as written into headers and messages.
std::string format_number(double value);

}  // namespace dvrdiff::data::detail
