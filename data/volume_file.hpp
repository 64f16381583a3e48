// One entry point for volume files: read_volume() picks the reader by FileParams.format
// (Auto: by extension) and inspect_volume_file() says what kind of file it is without
// reading the samples, for `dvrdiff info`.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"

namespace dvrdiff::data {


// A block of a volume file's grid points to read, [lo, hi) per axis (a brick of a
// brick-parallel render, ghost layers included), and what reading it took.
struct ReadBox {
  Dims lo{0, 0, 0}, hi{0, 0, 0};
  std::uint64_t bytes_read = 0;  // set by the read: the sample bytes read from the file
  bool whole_file = false;       // set by the read: the whole file was read and cut
};

// Reads the volume file params describe: NRRD, NIfTI, MetaImage, VTK image data, VolPack
// .den or raw, by resolve_volume_format(params). Raw needs params.type and params.dims (a
// Spec error says so when dims are all 0). Throws Input errors naming the file (see
// read_nrrd, read_nifti, read_metaimage, read_vti, read_den, read_raw).
Volume read_volume(const FileParams& params);
// Reads only the grid points `box` names (an Input error naming the file when they are not
// inside its dims), as crop() of the whole would give them. Raw files and NRRD files whose
// samples are raw-encoded read just those bytes, row by row; compressed samples and the
// other formats are read whole and cut (box.whole_file says so).
Volume read_volume(const FileParams& params, ReadBox& box);

// What a volume file holds, from its header alone.
struct VolumeFileInfo {
  std::filesystem::path path;
  VolumeFormat format = VolumeFormat::Raw;  // resolved, never Auto
  std::string variant;  // the kind within the format: "NIfTI-1, single file", "MetaImage, .mha"
  ScalarType type = ScalarType::U8;  // the volume's source_type
  std::string file_type;  // the file's sample type when it is read as another ("int32"), else ""
  std::optional<std::array<double, 2>> scaling;  // slope and intercept applied to every sample
  Endian endian = Endian::Little;
  std::string encoding = "raw";  // "raw", "gzip", "zlib", "ascii", "base64", "base64 zlib"
  Dims dims{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};  // the file's, or params' override
  std::array<double, 3> origin{0, 0, 0};
  std::int64_t header_bytes = 0;  // bytes before the samples (raw encoding)
  bool detached = false;          // samples in separate data file(s)
  std::vector<std::filesystem::path> data_files;
  // What the file says that the volume does not use, one sentence each (a rotated grid
  // placed axis-aligned); `dvrdiff info` prints them.
  std::vector<std::string> notes;
};

// Reads only the header (every format but raw) or takes params as they are (raw: the file
// is not opened; a Spec error when its dims are all 0). Throws Input errors naming the file
// like read_volume(). params.spacing/origin override what the header says.
VolumeFileInfo inspect_volume_file(const FileParams& params);

// One line of text without a newline, e.g. "NRRD, detached header (data in brain.raw),
// uint16, big endian, gzip, 256x256x109, spacing 1 1 1.5, origin 0 0 0".
std::string describe_format(const VolumeFileInfo& info);

}  // namespace dvrdiff::data
