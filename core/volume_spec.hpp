// scene.volume of a spec: either a generator of the paper's test data with its parameters,
// or a file with reader options. data/make_volume() turns it into a Volume.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "core/enum_table.hpp"
#include "core/volume.hpp"

namespace dvrdiff {

enum class VolumeSource { Generator, File };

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

enum class VolumeFormat { Auto, Nrrd, Den, Raw };
inline constexpr EnumEntry<VolumeFormat> kVolumeFormats[] = {
    {VolumeFormat::Auto, "auto", "by extension: .nrrd/.nhdr NRRD, .den VolPack, else raw"},
    {VolumeFormat::Nrrd, "nrrd", "NRRD, attached or detached header, raw or gzip encoding"},
    {VolumeFormat::Den, "den", "VolPack .den (UNC density file)"},
    {VolumeFormat::Raw, "raw", "headerless samples; type, dims and endianness given"},
};

enum class Endian { Little, Big };
inline constexpr EnumEntry<Endian> kEndians[] = {
    {Endian::Little, "little", "least significant byte first"},
    {Endian::Big, "big", "most significant byte first"},
};

// The fixed Fig. 19 table: per block (numbered 3*row + column, row 0 at the bottom) and per
// axis (x, y, z) the half period d and the step.
struct VfBlock {
  std::array<int, 3> d;
  std::array<int, 3> step;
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

struct GeneratorParams {
  Generator generator = Generator::Checkerboard;
  int n = 3;             // samples per axis (checkerboard, ramp, marschner-lobb)
  int d = 1;             // checkerboard check width
  double low = 0.0;      // L
  double high = 255.0;   // H
  CheckerRule rule = CheckerRule::BlockParity;
  RampAxis axis = RampAxis::X;
  double fm = 6.0;       // Marschner-Lobb f_M
  double alpha = 0.25;   // Marschner-Lobb alpha
  Lattice lattice = Lattice::Node;
  std::array<VfBlock, 9> blocks = kFig19Blocks;  // vfcheckerboard
  int block_size = 9;                            // vfcheckerboard block edge
  friend bool operator==(const GeneratorParams&, const GeneratorParams&) = default;
};

struct FileParams {
  std::string path;
  VolumeFormat format = VolumeFormat::Auto;
  // Raw only (a raw file has no header): sample type, dims, endianness, header bytes to skip.
  ScalarType type = ScalarType::U8;
  Dims dims{0, 0, 0};
  Endian endian = Endian::Little;
  std::int64_t header_bytes = 0;
  // Raw always; NRRD/den when given, overriding the file's own values.
  std::optional<std::array<double, 3>> spacing;
  std::optional<std::array<double, 3>> origin;
  bool allow_nonfinite = false;  // accept NaN/Inf samples instead of failing
  friend bool operator==(const FileParams&, const FileParams&) = default;
};

struct VolumeSpec {
  VolumeSource source = VolumeSource::Generator;
  GeneratorParams generator;
  FileParams file;
  friend bool operator==(const VolumeSpec&, const VolumeSpec&) = default;
};

}  // namespace dvrdiff

namespace dvrdiff {
// The format a file is read as: `format` unless Auto, else by extension (.nrrd and .nhdr:
// NRRD; .den: VolPack; anything else: raw).
VolumeFormat resolve_volume_format(const FileParams& file);
}  // namespace dvrdiff
