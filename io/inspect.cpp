#include "io/inspect.hpp"

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineInputPart.h>
#include <ImfHeader.h>
#include <ImfMultiPartInputFile.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "base/file_magic.hpp"
#include "io/exr.hpp"
#include "io/exr_impl.hpp"
#include "io/png.hpp"

namespace dvrdiff::io {
namespace {

Magic read_magic(const std::filesystem::path& path) {
  if (!std::ifstream(path, std::ios::binary)) throw Error(ErrorKind::Input, path.string() + ": cannot open");
  return image_magic(path);
}

SampleCountStats sample_count_stats(Imf::MultiPartInputFile& file) {
  // The window was checked by scan_exr_header (inspect_exr).
  Imf::DeepScanLineInputPart part(file, 0);
  const Imath::Box2i window = part.header().dataWindow();
  const std::size_t w = static_cast<std::size_t>(window.max.x - window.min.x + 1);
  const std::size_t h = static_cast<std::size_t>(window.max.y - window.min.y + 1);
  std::vector<std::uint32_t> counts(w * h);
  Imf::DeepFrameBuffer fb;
  fb.insertSampleCountSlice(Imf::Slice::Make(Imf::UINT, counts.data(), window));
  part.setFrameBuffer(fb);
  part.readPixelSampleCounts(window.min.y, window.max.y);
  SampleCountStats s;
  s.min = counts.empty() ? 0 : counts.front();
  for (const std::uint32_t n : counts) {
    s.total += n;
    s.min = std::min<std::uint64_t>(s.min, n);
    s.max = std::max<std::uint64_t>(s.max, n);
    if (n == 0) ++s.empty_pixels;
  }
  s.mean = counts.empty() ? 0.0 : static_cast<double>(s.total) / static_cast<double>(counts.size());
  return s;
}

FileInfo inspect_exr(const std::filesystem::path& path) {
  detail::scan_exr_header(path);  // before OpenEXR allocates what the header claims
  Imf::MultiPartInputFile file(path.c_str());
  const Imf::Header& header = file.header(0);
  FileInfo info;
  info.path = path;
  const std::string type = header.hasType()              ? header.type()
                           : header.hasTileDescription() ? Imf::TILEDIMAGE
                                                         : Imf::SCANLINEIMAGE;
  info.kind = Imf::isDeepData(type) ? FileKind::DeepExr : FileKind::FlatExr;
  info.layout = type;
  if (file.parts() > 1) info.layout += " (part 1 of " + std::to_string(file.parts()) + ")";
  const Imath::Box2i window = header.dataWindow();
  info.width = window.max.x - window.min.x + 1;
  info.height = window.max.y - window.min.y + 1;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    info.channels.push_back({it.name(), detail::pixel_type_name(it.channel().type)});
  info.compression = detail::compression_name(header.compression());
  info.spec_json = detail::spec_attribute(header);
  if (const auto* v = header.findTypedAttribute<Imf::StringAttribute>(kVersionAttribute))
    info.writer_version = v->value();
  if (type == Imf::DEEPSCANLINE) info.samples = sample_count_stats(file);
  return info;
}

FileInfo inspect_png(const std::filesystem::path& path) {
  const PngHeader png = read_png_header(path);
  FileInfo info;
  info.path = path;
  info.kind = FileKind::Png;
  info.width = png.width;
  info.height = png.height;
  const std::string type = "UINT" + std::to_string(png.bit_depth);
  std::vector<const char*> names;
  if (png.color_type == "RGB") names = {"R", "G", "B"};
  if (png.color_type == "RGBA") names = {"R", "G", "B", "A"};
  if (png.color_type == "GRAY") names = {"Y"};
  if (png.color_type == "GRAY_ALPHA") names = {"Y", "A"};
  if (png.color_type == "PALETTE") names = {"index"};
  for (const char* n : names) info.channels.push_back({n, type});
  info.compression = "deflate";
  info.layout = png.color_type + (png.interlaced ? ", interlaced" : "");
  info.spec_json = png.spec_json;
  return info;
}

}  // namespace

const char* file_kind_name(FileKind kind) noexcept {
  switch (kind) {
    case FileKind::FlatExr:
      return "flat EXR";
    case FileKind::DeepExr:
      return "deep EXR";
    case FileKind::Png:
      return "PNG";
  }
  return "unknown";
}

Magic image_magic(const std::filesystem::path& path) noexcept {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Magic::Unknown;
  std::array<unsigned char, 8> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  if (begins_with(head.data(), got, kExrMagic)) return Magic::Exr;
  if (begins_with(head.data(), got, kPngSignature)) return Magic::Png;
  return Magic::Unknown;
}

FileInfo inspect_image_file(const std::filesystem::path& path) {
  detail::check_input_file(path);
  return detail::guarded(ErrorKind::Input, path, [&] {
    switch (read_magic(path)) {
      case Magic::Exr:
        return inspect_exr(path);
      case Magic::Png:
        return inspect_png(path);
      case Magic::Unknown:
        break;
    }
    throw Error(ErrorKind::Input, path.string() + ": not an EXR or PNG file (unknown magic bytes)");
  });
}

std::string format_file_info(const FileInfo& info) {
  std::ostringstream out;
  out << "file: " << info.path.string() << '\n'
      << "kind: " << file_kind_name(info.kind) << " (" << info.layout << ")\n"
      << "size: " << info.width << " x " << info.height << '\n'
      << "compression: " << info.compression << '\n'
      << "channels:";
  for (std::size_t i = 0; i < info.channels.size(); ++i)
    out << (i == 0 ? " " : ", ") << info.channels[i].name << ' ' << info.channels[i].type;
  out << '\n';
  if (info.samples) {
    const SampleCountStats& s = *info.samples;
    char mean[32];
    std::snprintf(mean, sizeof mean, "%.3f", s.mean);
    out << "samples: " << s.total << " total; per pixel min " << s.min << ", max " << s.max
        << ", mean " << mean << "; " << s.empty_pixels << " pixels without samples\n";
  }
  if (!info.writer_version.empty()) out << "written by: dvrdiff " << info.writer_version << '\n';
  if (info.spec_json.empty()) {
    out << "spec: none\n";
  } else {
    out << "spec (" << info.spec_json.size() << " bytes):\n" << info.spec_json;
    if (info.spec_json.back() != '\n') out << '\n';
  }
  return out.str();
}

}  // namespace dvrdiff::io
