// What `dvrdiff info` shows about an image file: its kind (found from the magic bytes),
// size, channels, compression, embedded spec and, for deep EXR sample records, how many
// samples the pixels hold.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dvrdiff::io {

// The image files `dvrdiff info` knows.
enum class FileKind { FlatExr, DeepExr, Png };
const char* file_kind_name(FileKind kind) noexcept;  // "flat EXR", "deep EXR", "PNG"

// One channel of an image file.

struct ChannelInfo {
  std::string name;
  std::string type;  // EXR: "FLOAT", "HALF", "UINT"; PNG: "UINT8" or "UINT16" ("UINT1".."UINT4")
  friend bool operator==(const ChannelInfo&, const ChannelInfo&) = default;
};

// Per-pixel sample counts of a deep EXR.
struct SampleCountStats {
  std::uint64_t total = 0;
  std::uint64_t min = 0;
  std::uint64_t max = 0;
  double mean = 0;                 // total / pixels
  std::uint64_t empty_pixels = 0;  // pixels without samples
};

// What an image file's header says. width and height are pixels (of the data window).
struct FileInfo {
  std::filesystem::path path;
  FileKind kind = FileKind::FlatExr;
  int width = 0;
  int height = 0;
  std::vector<ChannelInfo> channels;        // in file order (EXR sorts them by name)
  std::string compression;                  // EXR: "ZIP", "ZIPS", ...; PNG: "deflate"
  std::string layout;                       // "scanline", "tiled", "multipart"; PNG: colour type
  std::string writer_version;               // "dvrdiff/version", empty if absent (or PNG)
  std::string spec_json;                    // embedded spec, empty if none
  std::optional<SampleCountStats> samples;  // deep scanline EXR only
};

// What a file's first bytes say it is: OpenEXR ("v/1" and 0x01) or PNG (its signature);
// Unknown for anything else, and for a file that cannot be read. Never throws.
enum class Magic { Exr, Png, Unknown };
Magic image_magic(const std::filesystem::path& path) noexcept;

// Reads the header (and, for deep EXR, the sample counts) of `path`. Throws an Input
// error naming the file when it is missing, unreadable or neither EXR nor PNG.
FileInfo inspect_image_file(const std::filesystem::path& path);

// A few lines of "key: value" text, ending with the spec (when present) verbatim.
std::string format_file_info(const FileInfo& info);

}  // namespace dvrdiff::io
