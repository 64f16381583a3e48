// NRRD volume files (Teem's format, http://teem.sourceforge.net/nrrd/format.html): NRRD0001
// to NRRD0005, attached (.nrrd) or detached (.nhdr) headers, raw or gzip encoding, 3-D scalar
// uint8/uint16/int16/float data on axis-aligned grids. Written files are read by teem-unu.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "base/enum_table.hpp"
#include "model/volume.hpp"
#include "specs/volume_spec.hpp"

namespace dvrdiff::data {

struct ReadBox;  // data/volume_file.hpp

// How the samples of a NRRD file are encoded.
enum class NrrdEncoding { Raw, Gzip };
inline constexpr EnumEntry<NrrdEncoding> kNrrdEncodings[] = {
    {NrrdEncoding::Raw, "raw", "the samples' bytes as they are in memory"},
    {NrrdEncoding::Gzip, "gzip", "gzip-compressed raw samples", "gz"},
};

// What a NRRD header says, checked: every field we read, with per-axis fields resolved.
struct NrrdHeader {
  std::filesystem::path header_path;  // the file read
  int version = 0;  // the digit of NRRD000X
  ScalarType type = ScalarType::U8;
  Endian endian = Endian::Little;  // Little when the header has none (8-bit data)
  NrrdEncoding encoding = NrrdEncoding::Raw;
  Dims dims{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};         // from spacings or space directions
  std::array<double, 3> origin{0, 0, 0};          // from space origin or axis mins
  bool detached = false;                          // the samples are in data file(s)
  std::vector<std::filesystem::path> data_files;  // resolved; the header file if attached
  std::int64_t data_start = 0;                    // attached: bytes of header (the data follows)
  std::int64_t line_skip = 0;
  std::int64_t byte_skip = 0;  // -1: the data is at the end of the file (raw only)
};

// Reads and checks the header of a NRRD file (not the samples). Throws an Input error for a
// missing file, an unsupported field value, or a header that is not a 3-D scalar volume;
// errors look like `head.nrrd: line 4: unknown encoding "gz2" (expected raw, gzip)`.
NrrdHeader read_nrrd_header(const std::filesystem::path& path);

// Reads params.path, a NRRD file (header and samples), into a float32 Volume whose
// source_type is the file's type. params.spacing/origin (world units) override the
// header's; params.allow_nonfinite accepts NaN/Inf samples; params.type, dims, endian and
// header_bytes are ignored (the header says them). Throws an Input error naming the file
// (header or data file) when anything is missing, truncated or malformed.
// With a box, only its grid points (read_volume(params, box)).
Volume read_nrrd(const FileParams& params, ReadBox* box = nullptr);

// Writes `volume` as an attached-header NRRD0004 file (little endian), atomically. `type`
// defaults to the volume's source_type; integer types need integral, in-range values (an
// Output error names the first sample that is not). Rectilinear grids are written with
// their mean spacing and a comment saying so. Throws an Output error naming `path` when it
// cannot be written; nothing is left behind then.
void write_nrrd(const Volume& volume, const std::filesystem::path& path,
                NrrdEncoding encoding = NrrdEncoding::Raw,
                std::optional<ScalarType> type = std::nullopt);

// The bytes write_nrrd() would write (header and data); `what` names the output in error
// messages.
std::string nrrd_file_bytes(const Volume& volume, NrrdEncoding encoding,
                            std::optional<ScalarType> type = std::nullopt,
                            const std::string& what = "nrrd");

}  // namespace dvrdiff::data
