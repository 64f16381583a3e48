// Which reader a volume file goes to: its first bytes (magic numbers, header keys), then its
// name; and, for a file no reader takes, a best guess at what it is, for the message.
#include "specs/volume_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "base/file_magic.hpp"

namespace dvrdiff {
namespace {

constexpr std::size_t kSniffBytes = 1024;

std::string lower_name(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

bool ends_with(const std::string& name, std::string_view tail) {
  return name.size() > tail.size() &&
         name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

// The first bytes of a regular file; false when it is not one or cannot be read.
bool first_bytes(const std::filesystem::path& path, std::string& head) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  head.assign(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return true;
}

bool starts(const std::string& h, std::string_view s, std::size_t at = 0) {
  return h.size() >= at + s.size() && h.compare(at, s.size(), s) == 0;
}

std::uint32_t word32(const std::string& h, bool big) {
  std::uint32_t w = 0;
  for (int i = 0; i < 4; ++i)
    w = w << 8 | static_cast<unsigned char>(h[static_cast<std::size_t>(big ? i : 3 - i)]);
  return w;
}

// sizeof_hdr 348 or 540 in either byte order.
int nifti_header_size(const std::string& h) {
  if (h.size() < 4) return 0;
  for (bool big : {false, true})
    if (const std::uint32_t n = word32(h, big); n == 348 || n == 540) return static_cast<int>(n);
  return 0;
}

bool nifti_magic(const std::string& h) {
  using namespace std::string_view_literals;
  switch (nifti_header_size(h)) {
    case 348: return starts(h, "n+1\0"sv, 344) || starts(h, "ni1\0"sv, 344);
    case 540: return starts(h, "n+2\0"sv, 4) || starts(h, "ni2\0"sv, 4);
    default: return false;
  }
}

// MetaIO: among the first lines, one whose key is ObjectType or NDims.
bool metaimage_header(const std::string& h) {
  std::size_t pos = 0;
  for (int line = 0; line < 4 && pos < h.size(); ++line) {
    const std::size_t end = std::min(h.find('\n', pos), h.size());
    const std::string_view text = std::string_view(h).substr(pos, end - pos);
    pos = end + 1;
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) return false;
    std::string_view key = text.substr(0, eq);
    while (!key.empty() && (key.front() == ' ' || key.front() == '\t')) key.remove_prefix(1);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.remove_suffix(1);
    if (key == "ObjectType" || key == "NDims") return true;
  }
  return false;
}

// After a UTF-8 byte order mark and white space.
std::size_t text_start(const std::string& h) {
  std::size_t at = starts(h, "\xEF\xBB\xBF") ? 3 : 0;
  while (at < h.size() && std::isspace(static_cast<unsigned char>(h[at]))) ++at;
  return at;
}

bool vtk_xml(const std::string& h) {
  const std::size_t at = text_start(h);
  return starts(h, "<VTKFile", at) ||
         (starts(h, "<?xml", at) && h.find("<VTKFile", at) != std::string::npos);
}

bool text_like(const std::string& h) {
  for (const char ch : h) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f') return false;
    if (c == 0x7f) return false;
  }
  return true;
}

bool raw_like_name(const std::string& name) {
  for (const char* ext : {".raw", ".vol", ".bin", ".dat", ".img"})
    if (ends_with(name, ext)) return true;
  return false;
}

}  // namespace

std::optional<VolumeFormat> volume_format_by_content(const std::string& path) {
  std::string h;
  if (!first_bytes(path, h)) return std::nullopt;
  const std::string name = lower_name(path);
  if (starts(h, "NRRD000")) return VolumeFormat::Nrrd;
  if (nifti_magic(h)) return VolumeFormat::Nifti;
  if (starts(h, "\x1f\x8b") && ends_with(name, ".nii.gz")) return VolumeFormat::Nifti;
  if (metaimage_header(h)) return VolumeFormat::MetaImage;
  if (vtk_xml(h)) return VolumeFormat::Vti;
  if (ends_with(name, ".img")) {  // the image of a NIfTI pair, beside its header
    std::string header;
    if (first_bytes(std::filesystem::path(path).replace_extension(".hdr"), header) &&
        nifti_magic(header))
      return VolumeFormat::Nifti;
  }
  return std::nullopt;
}

std::optional<VolumeFormat> volume_format_by_name(const std::string& path) {
  const std::string name = lower_name(path);
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return VolumeFormat::Nrrd;
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz") || ends_with(name, ".hdr"))
    return VolumeFormat::Nifti;
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return VolumeFormat::MetaImage;
  if (ends_with(name, ".vti")) return VolumeFormat::Vti;
  if (ends_with(name, ".den")) return VolumeFormat::Den;
  return std::nullopt;
}

VolumeFormat resolve_volume_format(const FileParams& file) {
  if (file.format != VolumeFormat::Auto) return file.format;
  if (const auto format = volume_format_by_content(file.path)) return *format;
  return volume_format_by_name(file.path).value_or(VolumeFormat::Raw);
}

std::string guess_file_kind(const std::string& path) {
  std::string h;
  if (!first_bytes(path, h)) return "no regular file";
  if (h.empty()) return "an empty file";
  struct Magic {
    std::string_view bytes;
    std::size_t at;
    const char* kind;
  };
  using namespace std::string_view_literals;
  static constexpr Magic kMagics[] = {
      {kPngSignature, 0, "a PNG image"},             {kExrMagic, 0, "an OpenEXR image"},
      {"\x1f\x8b"sv, 0, "a gzip stream"},            {"BZh"sv, 0, "a bzip2 stream"},
      {"\xfd" "7zXZ\0"sv, 0, "an xz stream"},        {"\x28\xb5\x2f\xfd"sv, 0, "a zstd stream"},
      {"PK\x03\x04"sv, 0, "a zip archive"},          {"\x89HDF\r\n\x1a\n"sv, 0, "HDF5"},
      {"DICM"sv, 128, "DICOM"},                      {"II*\0"sv, 0, "a TIFF image"},
      {"MM\0*"sv, 0, "a TIFF image"},                {"\xff\xd8\xff"sv, 0, "a JPEG image"},
      {"%PDF"sv, 0, "a PDF document"},               {"# vtk DataFile"sv, 0, "legacy VTK"},
      {"MAP "sv, 208, "MRC"},                        {"\x7f" "ELF"sv, 0, "an executable"},
  };
  for (const Magic& m : kMagics)
    if (starts(h, m.bytes, m.at)) return m.kind;
  if (nifti_header_size(h) == 348 && h.size() >= 348) return "an Analyze 7.5 header";
  const std::size_t at = text_start(h);
  if (starts(h, "<?xml", at) || starts(h, "<", at)) return "XML";
  if (starts(h, "{", at) || starts(h, "[", at)) return "JSON text";
  if (starts(h, "P", at) && h.size() > at + 2 && h[at + 1] >= '1' && h[at + 1] <= '6' &&
      std::isspace(static_cast<unsigned char>(h[at + 2])))
    return "a PNM image";
  const std::string name = lower_name(path);
  const char* by_name = nullptr;
  if (ends_with(name, ".vtk")) by_name = "legacy VTK";
  if (ends_with(name, ".dcm")) by_name = "DICOM";
  if (ends_with(name, ".tif") || ends_with(name, ".tiff")) by_name = "a TIFF image";
  if (ends_with(name, ".h5") || ends_with(name, ".hdf5")) by_name = "HDF5";
  if (ends_with(name, ".mrc")) by_name = "MRC";
  const std::string kind = text_like(h) ? "text" : "unknown binary data";
  return by_name ? kind + ", " + by_name + " by its name" : kind;
}

std::string unknown_volume_format_message(const FileParams& file, std::string_view raw_how) {
  if (file.format != VolumeFormat::Auto || file.dims != Dims{0, 0, 0}) return {};
  if (resolve_volume_format(file) != VolumeFormat::Raw || raw_like_name(lower_name(file.path)))
    return {};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file.path, ec)) return {};
  return file.path + ": not a volume format dvrdiff reads (it looks like " +
         guess_file_kind(file.path) +
         "); it reads NRRD, NIfTI, MetaImage, VTK image data, VolPack .den and raw with " +
         std::string(raw_how);
}

}  // namespace dvrdiff
