// VolPack's .den density files (UNC's format, read by VolPack's examples/denfile.c): a
// header of 29 shorts and one int in the writer's byte order, then x*y*z unsigned bytes.
#pragma once

#include <cstdint>
#include <filesystem>

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"

namespace dvrdiff::data {

inline constexpr std::int64_t kDenHeaderBytes = 62;  // 29 shorts + one 32-bit int

// What a .den header says.
struct DenHeader {
  Dims dims{0, 0, 0};              // map_len
  Endian endian = Endian::Little;  // the writer's byte order, from map_version
  std::int16_t map_warps = 0;      // as stored; VolPack ignores it
};

// Parses and checks the header of a .den file (magic, map_len, map_length consistent).
// Throws an Input error starting with the path when the file is missing, too short or the
// header is inconsistent.
DenHeader read_den_header(const std::filesystem::path& path);

// Reads params.path as a uint8 volume (values 0..255 as float), spacing 1 and origin 0
// unless params.spacing/origin override them; params.type, dims, endian and header_bytes
// are ignored. The file must be exactly the header plus map_length bytes (an Input error
// naming the path otherwise).
Volume read_den(const FileParams& params);

}  // namespace dvrdiff::data
