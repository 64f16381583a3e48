// Our own writers of the volume formats dvrdiff reads but does not write (NIfTI, MetaImage,
// VTK image data), for the reader tests and the fuzz seeds: every field and branch can be set,
// including wrong values. They follow the formats' specifications, not our readers' code.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace dvrdiff::data::testing {

// Samples of a named type ("uint8", "int8", "uint16", "int16", "uint32", "int32", "int64",
// "float32", "float64") as bytes, little endian unless `big`. Values are converted with
// static_cast; the caller keeps them in range.
// The file sample types the readers take, and twelve values of each (3x2x2) with its
// extremes; uint32/int32/float64 ones that float32 rounds.
inline const char* const kSampleTypes[] = {"uint8",  "int8",  "uint16",  "int16",
                                           "uint32", "int32", "float32", "float64"};
std::vector<double> values_of(const std::string& type);

std::string encode_values(const std::vector<double>& values, const std::string& type, bool big);

// A gzip (RFC 1952) or zlib (RFC 1950) stream of `bytes`.
std::string gzip_bytes(const std::string& bytes);
std::string zlib_bytes(const std::string& bytes);

// RFC 4648 base64 with padding.
std::string base64(const std::string& bytes);

// A NIfTI-1 (348 + 4 bytes) or NIfTI-2 (540 + 4 bytes) header; for a pair only the header.
struct NiftiHeader {
  int version = 1;
  bool pair = false;  // magic ni1/ni2 instead of n+1/n+2
  bool big = false;
  int datatype = 2;
  int bitpix = 0;  // 0: the datatype's
  std::vector<std::int64_t> dim = {3, 3, 2, 2};  // dim[0], dim[1], ...
  std::array<double, 4> pixdim = {1, 1, 1, 1};   // pixdim[0] (qfac) .. pixdim[3]
  double vox_offset = -1;                        // -1: 352 / 544, or 0 for a pair
  double scl_slope = std::numeric_limits<double>::quiet_NaN();  // NaN: nibabel's "no scaling"
  double scl_inter = std::numeric_limits<double>::quiet_NaN();
  int qform_code = 0, sform_code = 0;
  std::array<double, 3> quatern{0, 0, 0}, qoffset{0, 0, 0};
  std::array<std::array<double, 4>, 3> srow{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
  int sizeof_hdr = 0;  // 0: 348 or 540
};
std::string nifti_header(const NiftiHeader& h);

// The NIfTI datatype code and bitpix of a type name ("int16": 4, 16).
int nifti_datatype(const std::string& type);

// A MetaImage header: the lines in order, "Key = Value" each, ending with
// ElementDataFile. `data_file` is "LOCAL" for an .mha.
std::string metaimage_header(const std::vector<std::pair<std::string, std::string>>& fields);

// The MetaIO element type of a type name ("uint16": "MET_USHORT").
std::string met_type(const std::string& type);

// A VTK XML image data file with one point-data array.
struct VtiFile {
  std::string type = "UInt8";          // VTK type name
  std::string format = "appended";     // ascii, binary, appended
  std::string encoding = "raw";        // appended: raw or base64
  std::string compressor;              // "" or "vtkZLibDataCompressor"
  std::string header_type = "UInt32";  // UInt32 or UInt64
  bool big = false;
  std::array<int, 6> extent{0, 2, 0, 1, 0, 1};
  std::array<double, 3> origin{0, 0, 0}, spacing{1, 1, 1};
  std::string direction;  // "" or nine numbers
  int components = 1;
  std::size_t block_size = 1 << 15;  // uncompressed bytes per compressed block
  std::string extra_arrays;          // further <DataArray .../> elements before ours
  std::string scalars = "density";   // the PointData Scalars attribute ("" for none)
};
// The file for samples given as bytes (already in the file's byte order) or, for ascii,
// as text.
std::string vti_file(const VtiFile& v, const std::string& sample_bytes,
                     const std::string& ascii_text = "");

}  // namespace dvrdiff::data::testing
