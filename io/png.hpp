// 8-bit PNG previews: an Image composited over a background colour, with the resolved spec
// embedded as text, and a reader for them (tests and `dvrdiff info`).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "model/image.hpp"

namespace dvrdiff::io {

// Keyword of the text chunk holding the spec JSON: iTXt (UTF-8), zlib-compressed when the
// text is longer than kPngCompressAbove bytes. The reader also accepts tEXt and zTXt.
inline constexpr const char* kPngSpecKey = "dvrdiff-spec";
inline constexpr std::size_t kPngCompressAbove = 1024;

// Writes 8-bit RGB, each pixel dvrdiff::to_rgb8_over(pixel, background) (background linear,
// each channel in [0, 1], normally the spec's scene.background); extra channels are not
// written. `spec_json` goes into the "dvrdiff-spec" text chunk unless empty. Atomic like
// every output; throws an Output error naming `path`.
void write_png(const Image& image, const std::array<float, 3>& background,
               const std::filesystem::path& path, const std::string& spec_json);

// The same PNG as write_png() writes, as bytes in memory (a notebook's picture of a frame).
// Throws an Output error for an empty image.
std::string encode_png(const Image& image, const std::array<float, 3>& background,
                       const std::string& spec_json);

// A PNG as read back.
struct PngImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, y = 0 at the top
  std::string spec_json;          // empty when the file has no "dvrdiff-spec" text
};

// Reads any PNG as 8-bit RGB (palette and grey expanded, 16-bit reduced, alpha dropped).
// Throws an Input error naming `path`.
PngImage read_png(const std::filesystem::path& path);

// The PNG header as stored (for `dvrdiff info`), without decoding the pixels.
struct PngHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;       // bits per channel: 1, 2, 4, 8 or 16
  std::string color_type;  // "RGB", "RGBA", "GRAY", "GRAY_ALPHA" or "PALETTE"
  bool interlaced = false;
  std::string spec_json;  // from a text chunk before the image data
};
// Throws an Input error naming `path` when it is missing or not a PNG.
PngHeader read_png_header(const std::filesystem::path& path);

}  // namespace dvrdiff::io
