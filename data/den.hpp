// VolPack's .den density files (UNC's format, read by VolPack's examples/denfile.c): a
// header of 29 shorts and one int in the writer's byte order, then x*y*z unsigned bytes.
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/volume.hpp"
#include "core/volume_spec.hpp"

namespace dvrdiff::data {

inline constexpr std::int64_t kDenHeaderBytes = 62;  // 29 shorts + one 32-bit int

struct DenHeader {
  Dims dims{0, 0, 0};              // map_len
  Endian endian = Endian::Little;  // the writer's byte order, from map_version
  std::int16_t map_warps = 0;
};

// Parses and checks the header of a .den file (magic, map_len, map_length consistent).
DenHeader read_den_header(const std::filesystem::path& path);

// Reads a .den file as a uint8 volume, spacing 1 and origin 0 unless params override them.
// The file must be exactly the header plus map_length bytes.
Volume read_den(const FileParams& params);

}  // namespace dvrdiff::data
