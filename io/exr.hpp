// Flat OpenEXR images: an Image as a scanline EXR of 32-bit float channels R, G, B, A
// (linear, associated alpha) plus its extra channels, ZIP-compressed, with the resolved
// spec embedded. Layout and attribute names: docs/file-formats.md.
#pragma once

#include <filesystem>
#include <string>

#include "model/image.hpp"

namespace dvrdiff::io {

// Header attributes dvrdiff writes into every EXR file (flat and deep).
inline constexpr const char* kSpecAttribute = "dvrdiff/spec";              // resolved spec JSON
inline constexpr const char* kVersionAttribute = "dvrdiff/version";        // writer version
inline constexpr const char* kChannelOrderAttribute = "dvrdiff/channels";  // extra channel order

// The dvrdiff version written as "dvrdiff/version": kVersion of base/version.hpp, the CMake
// project version ("0.1.0").
const char* writer_version() noexcept;

// Writes `image` atomically (a temporary beside `path`, renamed into place when complete):
// channels R, G, B, A and every extra channel as 32-bit float, ZIP-compressed. `spec_json`
// (the resolved spec, normally dump_spec()) goes into the "dvrdiff/spec" attribute unless
// empty; `version` into "dvrdiff/version" unless null or empty. The image must not be empty.
// Throws an Output error naming `path`; nothing is left behind then.
void write_exr(const Image& image, const std::filesystem::path& path, const std::string& spec_json,
               const char* version = writer_version());

struct ExrImage {
  Image image;
  std::string spec_json;  // empty when the file has no "dvrdiff/spec" attribute
};

// Reads a flat EXR (scanline or tiled, first part). Channels R, G, B missing from the file
// read as 0 and A as 1 (opaque, OpenEXR's RGBA convention); every other channel becomes an
// extra channel, in the order recorded in "dvrdiff/channels" or else the file's (sorted)
// order. Values are converted to 32-bit float; files we wrote read back bit for bit.
// Throws an Input error naming `path` (missing, truncated, deep, subsampled, ...).
ExrImage read_exr(const std::filesystem::path& path);

}  // namespace dvrdiff::io
