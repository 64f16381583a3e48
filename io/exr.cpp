#include "io/exr.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringVectorAttribute.h>
#include <ImfTestFile.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <vector>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "io/exr_impl.hpp"

namespace dvrdiff::io {
namespace {

constexpr const char* kRgba[4] = {"R", "G", "B", "A"};
constexpr std::size_t kMaxChannelName = 255;  // Imf::Name::MAX_LENGTH

bool is_rgba_name(const std::string& name) {
  return name == "R" || name == "G" || name == "B" || name == "A";
}

Imf::Header flat_header(const Image& image, const std::string& spec_json, const char* version) {
  Imf::Header header(image.width(), image.height());  // data = display window, INCREASING_Y
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const char* name : kRgba) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
  Imf::StringVector order;
  for (const auto& c : image.channels()) {
    if (c.name.size() > kMaxChannelName)  // OpenEXR would silently truncate it
      throw Error(ErrorKind::Output, "channel name \"" + c.name.substr(0, 40) +
                                         "...\" is longer than " + std::to_string(kMaxChannelName) +
                                         " bytes");
    header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    order.push_back(c.name);
  }
  if (!order.empty()) header.insert(kChannelOrderAttribute, Imf::StringVectorAttribute(order));
  detail::add_dvrdiff_attributes(header, spec_json, version);
  return header;
}

void write_pixels(const Image& image, const Imf::Header& header, Imf::OStream& stream) {
  const Imath::Box2i window = header.dataWindow();
  constexpr std::size_t kPixel = sizeof(Rgba);
  const Rgba* rgba = image.pixels().data();
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice::Make(Imf::FLOAT, &rgba->r, window, kPixel));
  fb.insert("G", Imf::Slice::Make(Imf::FLOAT, &rgba->g, window, kPixel));
  fb.insert("B", Imf::Slice::Make(Imf::FLOAT, &rgba->b, window, kPixel));
  fb.insert("A", Imf::Slice::Make(Imf::FLOAT, &rgba->a, window, kPixel));
  for (const auto& c : image.channels())
    fb.insert(c.name, Imf::Slice::Make(Imf::FLOAT, c.values.data(), window, sizeof(float)));
  Imf::OutputFile file(stream, header);
  file.setFrameBuffer(fb);
  file.writePixels(image.height());
}

// Puts the extra channels in the order the writer recorded, when that list matches.
void restore_channel_order(const Imf::Header& header, std::vector<ExtraChannel>& extras) {
  const auto* attr = header.findTypedAttribute<Imf::StringVectorAttribute>(kChannelOrderAttribute);
  if (attr == nullptr || attr->value().size() != extras.size()) return;
  std::vector<ExtraChannel> ordered;
  for (const std::string& name : attr->value()) {
    auto it = std::find_if(extras.begin(), extras.end(), [&](const ExtraChannel& c) {
      return c.name == name && !c.values.empty();
    });
    if (it == extras.end()) return;  // not ours or edited since: keep the file's order
    ordered.push_back(std::move(*it));
  }
  extras = std::move(ordered);
}

void check_flat_exr(const std::filesystem::path& path) {
  bool tiled = false, deep = false, multipart = false;
  if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multipart))
    throw Error(ErrorKind::Input, path.string() + ": not an OpenEXR file");
  if (deep)
    throw Error(ErrorKind::Input,
                path.string() + ": a deep EXR (sample records), not a flat image");
}

ExrImage read_flat(const std::filesystem::path& path) {
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const long long w = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long h = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (w < 1 || h < 1 || w * h > (1LL << 31))
    throw Error(ErrorKind::Input, path.string() + ": unsupported data window " + std::to_string(w) +
                                      "x" + std::to_string(h));
  ExrImage out{Image(static_cast<int>(w), static_cast<int>(h)), detail::spec_attribute(header)};

  std::vector<ExtraChannel> extras;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
      throw Error(ErrorKind::Input,
                  path.string() + ": channel \"" + it.name() + "\" is subsampled (not supported)");
    if (!is_rgba_name(it.name()))
      extras.push_back({it.name(), std::vector<float>(out.image.pixel_count())});
  }

  constexpr std::size_t kPixel = sizeof(Rgba);
  Rgba* rgba = out.image.pixels().data();
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice::Make(Imf::FLOAT, &rgba->r, window, kPixel, 0, 1, 1, 0.0));
  fb.insert("G", Imf::Slice::Make(Imf::FLOAT, &rgba->g, window, kPixel, 0, 1, 1, 0.0));
  fb.insert("B", Imf::Slice::Make(Imf::FLOAT, &rgba->b, window, kPixel, 0, 1, 1, 0.0));
  fb.insert("A", Imf::Slice::Make(Imf::FLOAT, &rgba->a, window, kPixel, 0, 1, 1, 1.0));
  for (auto& c : extras)
    fb.insert(c.name, Imf::Slice::Make(Imf::FLOAT, c.values.data(), window, sizeof(float)));
  file.setFrameBuffer(fb);
  if (!file.isComplete())
    throw Error(ErrorKind::Input, path.string() + ": incomplete file (truncated?)");
  file.readPixels(window.min.y, window.max.y);

  restore_channel_order(header, extras);
  for (auto& c : extras) out.image.set_channel(c.name, std::move(c.values));
  return out;
}

}  // namespace

void write_exr(const Image& image, const std::filesystem::path& path, const std::string& spec_json,
               const char* version) {
  if (image.width() < 1 || image.height() < 1)
    throw Error(ErrorKind::Output, path.string() + ": cannot write an empty image");
  detail::write_exr_file(path, [&](Imf::StdOFStream& stream) {
    write_pixels(image, flat_header(image, spec_json, version), stream);
  });
}

ExrImage read_exr(const std::filesystem::path& path) {
  detail::check_input_file(path);
  return detail::guarded(ErrorKind::Input, path, [&] {
    detail::scan_exr_header(path);  // before OpenEXR allocates what the header claims
    check_flat_exr(path);
    return read_flat(path);
  });
}

}  // namespace dvrdiff::io
