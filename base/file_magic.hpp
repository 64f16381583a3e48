// The leading bytes that identify the image files dvrdiff reads and writes: one spelling
// for every check (io's readers, `info`, `compare`'s input detection and the guess at what
// a file that is not a volume is).
#pragma once

#include <cstddef>
#include <string_view>

namespace dvrdiff {

// OpenEXR: the magic number 20000630 as four little-endian bytes.
inline constexpr std::string_view kExrMagic{"\x76\x2f\x31\x01", 4};
// PNG: the eight-byte signature (ISO/IEC 15948, 5.2).
inline constexpr std::string_view kPngSignature{"\x89PNG\r\n\x1a\n", 8};

// Whether the first `size` bytes of a file, `head`, begin with `magic`.
inline bool begins_with(const void* head, std::size_t size, std::string_view magic) noexcept {
  return size >= magic.size() && std::string_view(static_cast<const char*>(head), magic.size()) == magic;
}

}  // namespace dvrdiff
