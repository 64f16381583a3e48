// The EXR header read without OpenEXR, before OpenEXR sees the file: OpenEXR 3.1 allocates
// what the header claims (an attribute's value, the chunk offset table, the line and tile
// buffers) inside the Imf::InputFile and MultiPartInputFile constructors, so a 36 KB file
// whose string attribute claims 2 GiB costs 2 GiB and seconds before "early end of file".
// Layout (openexr.com, "OpenEXR File Layout"): magic 76 2f 31 01, a 4-byte version field
// (bit 9 tiled, bit 10 long names, bit 11 deep, bit 12 multipart), then each part's header:
// attributes "name\0type\0" int32 size, value bytes; a 0 byte ends a header, and in a
// multipart file another 0 byte ends the list of headers. Little-endian throughout.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "base/file_magic.hpp"
#include "io/exr_impl.hpp"

namespace dvrdiff::io::detail {
namespace {

constexpr std::uint32_t kTiledFlag = 0x200, kMultipartFlag = 0x1000;
// OpenEXR 3.1 reads every name (attribute, type, channel) up to Imf::Name::MAX_LENGTH
// whether or not the long-names flag is set; the scan must not stop where OpenEXR goes on.
constexpr std::size_t kMaxNameLength = 255;

// What the size checks need from one part's header; absent attributes keep these values.
struct PartHeader {
  std::array<std::int32_t, 4> data_window{0, 0, -1, -1};  // xmin, ymin, xmax, ymax
  bool has_window = false;
  int compression = 0;       // Imf::Compression
  std::int64_t channels = 0;  // entries of "channels"
  std::int64_t pixel_bytes = 0;  // sum of the channels' sample sizes (UINT, FLOAT 4; HALF 2)
  std::uint32_t tile_x = 0, tile_y = 0;  // "tiles", 0 if none
  std::int64_t chunk_count = -1;  // "chunkCount", -1 if absent
  std::string type;               // "type", empty if absent
};

class HeaderReader {
 public:
  HeaderReader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw Error(ErrorKind::Input, path.string() + ": cannot open");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t file_size() const { return size_; }
  std::uint64_t position() {
    const std::streamoff at = in_.tellg();
    return at < 0 ? size_ + 1 : static_cast<std::uint64_t>(at);
  }
  bool ok() const { return static_cast<bool>(in_); }

  // Reads n bytes; false at the end of the file (OpenEXR then reports the truncation).
  bool bytes(char* out, std::size_t n) {
    in_.read(out, static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount()) == n;
  }
  template <class T>
  bool value(T& v) {
    std::array<char, sizeof(T)> b;
    if (!bytes(b.data(), b.size())) return false;
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      u |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[i])) << (8 * i);
    v = static_cast<T>(u);
    return true;
  }
  // A 0-terminated string of at most `max` bytes; false when longer or cut short.
  bool text(std::string& s, std::size_t max) {
    s.clear();
    for (char c; bytes(&c, 1);) {
      if (c == '\0') return true;
      if (s.size() == max) return false;
      s += c;
    }
    return false;
  }
  void skip(std::uint64_t n) { in_.seekg(static_cast<std::streamoff>(n), std::ios::cur); }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(ErrorKind::Input, path_.string() + ": " + what);
  }

 private:
  const std::filesystem::path& path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

// The value size of each attribute type whose OpenEXR 3.1 reader reads a fixed number of
// bytes (TypedAttribute<T>::readValueFrom reads its own layout and ignores the size field);
// 0 for the others (chlist, preview, string, stringvector, floatvector, idmanifest and
// unknown types), whose readers are checked below or read exactly the size field.
std::int64_t fixed_value_size(const std::string& type) {
  static const std::pair<const char*, std::int64_t> kSizes[] = {
      {"box2i", 16},    {"box2f", 16},         {"compression", 1}, {"chromaticities", 32},
      {"deepImageState", 1}, {"double", 8},    {"envmap", 1},      {"float", 4},
      {"int", 4},       {"keycode", 28},       {"lineOrder", 1},   {"m33d", 72},
      {"m33f", 36},     {"m44d", 128},         {"m44f", 64},       {"rational", 8},
      {"tiledesc", 9},  {"timecode", 8},       {"v2d", 16},        {"v2f", 8},
      {"v2i", 8},       {"v3d", 24},           {"v3f", 12},        {"v3i", 12}};
  for (const auto& [name, size] : kSizes)
    if (type == name) return size;
  return 0;
}

// Reads the value of an attribute the checks use (the reader is just past its size field),
// and checks that OpenEXR will read exactly `size` bytes of it: its readers of fixed-size
// types and of channel lists read their own layout whatever the size field says, so a
// value shorter or longer than its size would leave OpenEXR reading the following bytes as
// attributes this scan never saw (a 657-byte file whose chlist claims 18 bytes too many
// hid an attribute claiming 1.9 GB). Returns false when the value cannot be read (the file
// ends; OpenEXR will say so).
bool read_value(HeaderReader& in, const std::string& name, const std::string& type,
                std::int32_t size, PartHeader& part, std::size_t max_name) {
  const std::uint64_t end = in.position() + static_cast<std::uint64_t>(size);
  auto wrong_size = [&](const std::string& expected) {
    in.fail("header attribute \"" + name + "\" (" + type + ") has size " + std::to_string(size) +
            ", but its value " + expected);
  };
  if (const std::int64_t fixed = fixed_value_size(type); fixed > 0 && size != fixed)
    wrong_size("is " + std::to_string(fixed) + " bytes");
  if (name == "dataWindow" && type == "box2i") {
    for (auto& v : part.data_window)
      if (!in.value(v)) return false;
    part.has_window = true;
  } else if (name == "compression" && type == "compression") {
    std::uint8_t c = 0;
    if (!in.value(c)) return false;
    part.compression = c;
  } else if (name == "tiles" && type == "tiledesc") {
    std::uint8_t mode = 0;
    if (!in.value(part.tile_x) || !in.value(part.tile_y) || !in.value(mode)) return false;
  } else if (name == "chunkCount" && type == "int") {
    std::int32_t n = 0;
    if (!in.value(n)) return false;
    part.chunk_count = n;
  } else if (name == "type" && type == "string") {
    part.type.resize(static_cast<std::size_t>(size));
    if (!in.bytes(part.type.data(), part.type.size())) return false;
  } else if (type == "chlist") {
    // name\0, int32 pixel type, uint8 pLinear, 3 reserved, int32 x and y sampling; then \0.
    std::string channel;
    std::int64_t channels = 0, pixel_bytes = 0;
    for (;;) {
      if (in.position() >= end) wrong_size("has no end (an empty channel name) within it");
      if (!in.text(channel, max_name)) return false;
      if (channel.empty()) break;
      std::int32_t pixel_type = 0;
      if (!in.value(pixel_type)) return false;
      in.skip(12);
      ++channels;
      pixel_bytes += pixel_type == 1 ? 2 : 4;  // HALF; UINT and FLOAT are 4
    }
    if (!in.ok()) return false;
    if (in.position() != end)
      wrong_size("ends after " + std::to_string(in.position() - (end - size)) + " bytes");
    if (name == "channels") {
      part.channels = channels;
      part.pixel_bytes = pixel_bytes;
    }
  } else if (type == "stringvector") {
    // int32 length, then the bytes, until the size is used up; OpenEXR allocates each
    // length before it reads it.
    for (std::uint64_t at = in.position(); at < end; at = in.position()) {
      std::int32_t length = 0;
      if (!in.value(length)) return false;
      if (length < 0 || static_cast<std::uint64_t>(length) > end - in.position())
        wrong_size("holds a string of " + std::to_string(length) + " bytes at byte " +
                   std::to_string(at - (end - size)) + " of it");
      in.skip(static_cast<std::uint64_t>(length));
    }
    if (!in.ok() || in.position() > end) return false;
  } else if (type == "preview") {
    // uint32 width and height, then width * height RGBA bytes, allocated before reading.
    std::uint32_t w = 0, h = 0;
    if (!in.value(w) || !in.value(h)) return false;
    const long double bytes = 8.0L + 4.0L * w * h;  // up to 2^66: beyond uint64
    if (bytes != static_cast<long double>(size)) {
      char amount[64];
      std::snprintf(amount, sizeof amount, "%.0Lf", bytes);
      wrong_size("is a " + std::to_string(w) + "x" + std::to_string(h) + " preview of " +
                 amount + " bytes");
    }
  } else if (type == "floatvector" && size % 4 != 0) {
    wrong_size("is a whole number of floats");
  }
  return in.ok() && in.position() <= end;
}

// Scan lines per chunk of each compression (OpenEXR's numLinesInBuffer).
std::int64_t lines_per_chunk(int compression) {
  switch (compression) {
    case 3: case 5: return 16;        // ZIP, PXR24
    case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
    case 9: return 256;               // DWAB
    default: return 1;                // NONE, RLE, ZIPS
  }
}

// Refuses a part whose offset table or pixels cannot come from a file of this size.
void check_part(const HeaderReader& in, const PartHeader& part, int index, int parts,
                bool tiled) {
  const std::string which = parts > 1 ? "part " + std::to_string(index) + ": " : "";
  const std::uint64_t file = in.file_size();
  if (part.chunk_count >= 0 && static_cast<std::uint64_t>(part.chunk_count) * 8 > file)
    in.fail(which + "chunkCount " + std::to_string(part.chunk_count) + " needs " +
            std::to_string(part.chunk_count * 8) + " bytes of chunk offsets, but the file has " +
            std::to_string(file) + " bytes");
  if (!part.has_window) return;
  const auto& dw = part.data_window;
  const std::int64_t w = std::int64_t{dw[2]} - dw[0] + 1, h = std::int64_t{dw[3]} - dw[1] + 1;
  if (w < 1 || h < 1) return;  // OpenEXR refuses it
  const std::string window =
      "data window " + std::to_string(w) + "x" + std::to_string(h);
  const bool tiles = (tiled || part.type.find("tile") != std::string::npos) && part.tile_x > 0 &&
                     part.tile_y > 0;
  const std::int64_t chunks =
      tiles ? ((w + part.tile_x - 1) / part.tile_x) * ((h + part.tile_y - 1) / part.tile_y)
            : (h + lines_per_chunk(part.compression) - 1) / lines_per_chunk(part.compression);
  if (part.chunk_count < 0 && static_cast<std::uint64_t>(chunks) > file / 8)
    in.fail(which + window + " needs " + std::to_string(chunks) + " chunk offsets (" +
            std::to_string(chunks * 8) + " bytes), but the file has " + std::to_string(file) +
            " bytes");
  // What decoding costs: OpenEXR's line or tile buffers and the reader's own arrays are at
  // most the window (or a tile, if larger) at 16 bytes a pixel plus 4 per channel.
  const long double area = std::max<long double>(
      static_cast<long double>(w) * static_cast<long double>(h),
      tiles ? static_cast<long double>(part.tile_x) * part.tile_y : 0.0L);
  const long double per_pixel = 16.0L + 4.0L * static_cast<long double>(part.channels);
  check_decoded_size(in.path(), file, area * per_pixel,
                     which + window + " with " + std::to_string(part.channels) + " channels");
}

}  // namespace

ExrHeaderScan scan_exr_header(const std::filesystem::path& path) {
  HeaderReader in(path);
  ExrHeaderScan scan;
  scan.file_size = in.file_size();
  std::array<unsigned char, 4> magic{};
  std::uint32_t version = 0;
  if (!in.bytes(reinterpret_cast<char*>(magic.data()), magic.size()) ||
      !begins_with(magic.data(), magic.size(), kExrMagic) || !in.value(version))
    return scan;  // not EXR: the readers say so
  const std::size_t max_name = kMaxNameLength;
  const bool multipart = version & kMultipartFlag;
  std::vector<PartHeader> parts(1);
  for (std::string name, type;;) {
    if (!in.text(name, max_name)) return scan;  // malformed or cut short: OpenEXR says so
    if (name.empty()) {  // the end of a header
      if (!multipart) break;
      char next = 0;
      if (!in.bytes(&next, 1) || next == '\0') break;  // the end of the headers
      parts.emplace_back();
      name.assign(1, next);
      std::string rest;
      if (!in.text(rest, max_name)) return scan;
      name += rest;
    }
    std::int32_t size = 0;
    if (!in.text(type, max_name) || !in.value(size)) return scan;
    const std::uint64_t left = in.file_size() - in.position();
    if (size < 0)
      in.fail("header attribute \"" + name + "\" (" + type + ") has a negative size " +
              std::to_string(size));
    if (static_cast<std::uint64_t>(size) > left)
      in.fail("header attribute \"" + name + "\" (" + type + ") claims " + std::to_string(size) +
              " bytes, but the file has " + std::to_string(in.file_size()) + " bytes");
    const std::uint64_t end = in.position() + static_cast<std::uint64_t>(size);
    if (!read_value(in, name, type, size, parts.back(), max_name)) return scan;
    in.skip(end - in.position());
  }
  scan.parts = static_cast<int>(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    check_part(in, parts[i], static_cast<int>(i), scan.parts, version & kTiledFlag);
  return scan;
}

void check_decoded_size(const std::filesystem::path& path, std::uint64_t file_size,
                        long double bytes, const std::string& what) {
  if (bytes <= static_cast<long double>(kDecodedFloorBytes) ||
      bytes <= static_cast<long double>(kMaxExpansion) * static_cast<long double>(file_size))
    return;
  char amount[64];
  std::snprintf(amount, sizeof amount, "%.0Lf", bytes);
  throw Error(ErrorKind::Input, path.string() + ": " + what + ": " + amount +
                                    " bytes to decode, more than " + std::to_string(kMaxExpansion) +
                                    " times the file's " + std::to_string(file_size) + " bytes");
}

}  // namespace dvrdiff::io::detail
