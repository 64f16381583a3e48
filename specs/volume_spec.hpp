// scene.volume of a spec: either a generator of the paper's test data with its parameters,
// or a file with reader options. data/make_volume() turns it into a Volume.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "base/enum_table.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

// Where the volume comes from: a built-in generator or a file.
enum class VolumeSource { Generator, File };

// The built-in test volumes (docs/data.md; data/generators.hpp makes them).
enum class Generator { Checkerboard, Ramp, MarschnerLobb, VfCheckerboard };
inline constexpr EnumEntry<Generator> kGenerators[] = {
    {Generator::Checkerboard, "checkerboard", "3DCheckerBoard(n, d, L, H) of the paper's Eq. 5",
     "3DCheckerBoard"},
    {Generator::Ramp, "ramp", "Ramp(n, axis, L, H) of the paper's Eq. 6-7", "Ramp"},
    {Generator::MarschnerLobb, "marschner-lobb",
     "Marschner-Lobb test function sampled on n^3 over [-1,1]^3", "marschner_lobb"},
    {Generator::VfCheckerboard, "vfcheckerboard",
     "varying-frequency checkerboard of the paper's Fig. 19 (27x27x9)", "vf_checkerboard"},
};

// Eq. 5 read two ways: "checks d wide in each dimension" (the paper's stated intent, the
// default) and the literal integer division floor((i+j+k)/d). Equal when d = 1.
enum class CheckerRule { BlockParity, ParitySumDiv };
inline constexpr EnumEntry<CheckerRule> kCheckerRules[] = {
    {CheckerRule::BlockParity, "block_parity",
     "L where floor(i/d)+floor(j/d)+floor(k/d) is odd (checks d wide in each dimension)"},
    {CheckerRule::ParitySumDiv, "parity_sum_div",
     "L where floor((i+j+k)/d) is odd (Eq. 5 literally; diagonal slabs for d > 1)"},
};

// The direction a Ramp rises in: beta of the paper's Eq. 6-7 per sample (i, j, k).
enum class RampAxis { X, Y, Z, XYZ };
inline constexpr EnumEntry<RampAxis> kRampAxes[] = {
    {RampAxis::X, "x", "beta = i/(n-1)"},
    {RampAxis::Y, "y", "beta = j/(n-1)"},
    {RampAxis::Z, "z", "beta = k/(n-1)"},
    {RampAxis::XYZ, "xyz", "beta = (i+j+k)/(3(n-1))"},
};

// Lattice of a sampled analytic function over [-1,1]^3.
enum class Lattice { Node, Cell };
inline constexpr EnumEntry<Lattice> kLattices[] = {
    {Lattice::Node, "node", "x_i = -1 + 2i/(n-1): samples on both ends (Teem genvol)"},
    {Lattice::Cell, "cell", "x_i = -1 + (2i+1)/n: samples at cell centres"},
};

// The file format of scene.volume.file.
enum class VolumeFormat { Auto, Nrrd, Nifti, MetaImage, Vti, Den, Raw };
inline constexpr EnumEntry<VolumeFormat> kVolumeFormats[] = {
    {VolumeFormat::Auto, "auto",
     "by content (NRRD, NIfTI, MetaImage and VTK XML headers), else by extension: .nrrd/.nhdr "
     "NRRD, .nii/.nii.gz/.hdr NIfTI, .mha/.mhd MetaImage, .vti VTK image data, .den VolPack, "
     "else raw"},
    {VolumeFormat::Nrrd, "nrrd", "NRRD, attached or detached header, raw or gzip encoding"},
    {VolumeFormat::Nifti, "nifti", "NIfTI-1 or NIfTI-2: .nii, .nii.gz, or a .hdr/.img pair"},
    {VolumeFormat::MetaImage, "metaimage",
     "MetaImage (ITK's MetaIO): .mha, or .mhd with separate data, raw or zlib"},
    {VolumeFormat::Vti, "vti", "VTK XML image data (.vti): ascii, base64 or appended, zlib or none"},
    {VolumeFormat::Den, "den", "VolPack .den (UNC density file)"},
    {VolumeFormat::Raw, "raw", "headerless samples; type, dims and endianness given"},
};

// Byte order of multi-byte samples in a raw file.
enum class Endian { Little, Big };
inline constexpr EnumEntry<Endian> kEndians[] = {
    {Endian::Little, "little", "least significant byte first"},
    {Endian::Big, "big", "most significant byte first"},
};

// The fixed Fig. 19 table: per block (numbered 3*row + column, row 0 at the bottom) and per
// axis (x, y, z) the half period d and the step.
struct VfBlock {
  std::array<int, 3> d;     // half period of the triangle wave per axis, samples, in [1, 1024]
  std::array<int, 3> step;  // quantisation step per axis, in [1, d]
  friend bool operator==(const VfBlock&, const VfBlock&) = default;
};
inline constexpr std::array<VfBlock, 9> kFig19Blocks = {{
    {{1, 1, 1}, {1, 1, 1}},
    {{2, 1, 2}, {1, 1, 1}},
    {{3, 1, 3}, {1, 1, 1}},
    {{1, 2, 2}, {1, 2, 2}},
    {{2, 2, 2}, {1, 2, 2}},
    {{3, 2, 3}, {2, 2, 2}},
    {{1, 3, 3}, {1, 3, 1}},
    {{2, 3, 3}, {2, 1, 2}},
    {{3, 3, 3}, {3, 2, 3}},
}};

// A generator and its parameters (only the chosen generator's fields are read). The
// ranges are those validate() enforces; the spec parser's defaults per generator are in
// docs/spec-reference.md (n: 3 checkerboard, 4 ramp, 41 marschner-lobb).
struct GeneratorParams {
  Generator generator = Generator::Checkerboard;
  int n = 3;             // samples per axis: checkerboard [1, 4096], ramp and ML [2, 4096]
  int d = 1;             // checkerboard check width, samples, [1, 4096]
  double low = 0.0;      // L, the low data value (finite; not Marschner-Lobb)
  double high = 255.0;   // H, the high data value (finite; not Marschner-Lobb)
  CheckerRule rule = CheckerRule::BlockParity;  // checkerboard
  RampAxis axis = RampAxis::X;                  // ramp
  double fm = 6.0;       // Marschner-Lobb f_M, > 0
  double alpha = 0.25;   // Marschner-Lobb alpha, >= 0
  Lattice lattice = Lattice::Node;              // Marschner-Lobb
  std::array<VfBlock, 9> blocks = kFig19Blocks;  // vfcheckerboard: the 3x3 blocks
  int block_size = 9;                            // vfcheckerboard block edge, [1, 1024]
  friend bool operator==(const GeneratorParams&, const GeneratorParams&) = default;
};

// A volume file and how to read it.
struct FileParams {
  std::string path;  // the file, relative to the working directory; never empty when valid
  VolumeFormat format = VolumeFormat::Auto;
  // Raw only (a raw file has no header): sample type, dims, endianness, header bytes to skip.
  ScalarType type = ScalarType::U8;
  Dims dims{0, 0, 0};
  Endian endian = Endian::Little;
  std::int64_t header_bytes = 0;  // >= 0
  // Raw always; NRRD/den when given, overriding the file's own values. World units;
  // spacing entries > 0. Empty: the file's values (raw: spacing 1, origin 0).
  std::optional<std::array<double, 3>> spacing;
  std::optional<std::array<double, 3>> origin;
  bool allow_nonfinite = false;  // accept NaN/Inf samples instead of failing
  friend bool operator==(const FileParams&, const FileParams&) = default;
};

// scene.volume: `source` says which of `generator` and `file` is meant; the other is ignored.
struct VolumeSpec {
  VolumeSource source = VolumeSource::Generator;
  GeneratorParams generator;  // used when source == Generator
  FileParams file;            // used when source == File
  friend bool operator==(const VolumeSpec&, const VolumeSpec&) = default;
};

}  // namespace dvrdiff

namespace dvrdiff {
// What the first bytes of `path` say it is, when they are a volume format dvrdiff reads:
// NRRD (`NRRD000`), NIfTI (sizeof_hdr 348 with `n+1`/`ni1` at byte 344, or 540 with
// `n+2`/`ni2` at byte 4, either byte order; a gzip stream named .nii.gz; an .img beside a
// NIfTI .hdr), MetaImage (an `ObjectType` or `NDims` key among the first four lines), VTK
// XML (`<VTKFile`, or `<?xml` with `<VTKFile` in the first 1024 bytes). Empty for anything
// else, or when the path is not a readable regular file. Reads at most 1024 bytes.
std::optional<VolumeFormat> volume_format_by_content(const std::string& path);

// What the name of `path` says (case-insensitive): .nrrd and .nhdr NRRD; .nii, .nii.gz and
// .hdr NIfTI; .mha and .mhd MetaImage; .vti VTK image data; .den VolPack; else empty.
std::optional<VolumeFormat> volume_format_by_name(const std::string& path);

// The format a file is read as: `format` unless Auto, else by content, else by name, else
// raw. Never returns Auto. Opens the file (to read its first bytes) only for Auto.
VolumeFormat resolve_volume_format(const FileParams& file);

// A best guess at what a file is, from its first bytes, for messages: "a PNG image", "an
// OpenEXR image", "a gzip stream", "HDF5", "DICOM", "a TIFF image", "legacy VTK", "MRC",
// "an Analyze 7.5 header", "XML", "JSON text", "text", "an empty file", "unknown binary
// data" (with ", DICOM by its name" and the like when only the name says more).
std::string guess_file_kind(const std::string& path);

// The message for a file no reader takes, or empty: when `file.format` is Auto, its dims
// are not given, neither content nor name says a format, the name is not one of raw data
// (.raw, .vol, .bin, .dat, .img) and the file exists: "F: not a volume format dvrdiff reads
// (it looks like X); it reads NRRD, NIfTI, MetaImage, VTK image data, VolPack .den and raw
// with RAW_HOW" (RAW_HOW: "--type and --dims" for the command line, the spec keys in specs).
std::string unknown_volume_format_message(const FileParams& file, std::string_view raw_how);
}  // namespace dvrdiff
