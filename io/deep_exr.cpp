#include "io/deep_exr.hpp"

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineInputFile.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfHeader.h>
#include <ImfPartType.h>
#include <ImfStdIO.h>
#include <ImfTestFile.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <limits>
#include <type_traits>
#include <vector>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "io/exr_impl.hpp"

namespace dvrdiff::io {
namespace {

struct DeepChannel {
  const char* name;
  Imf::PixelType type;
  std::size_t offset;  // of the field in SampleRecord
};

constexpr std::array<DeepChannel, 10> kChannels = {{
    {"Z", Imf::FLOAT, offsetof(SampleRecord, t0)},
    {"ZBack", Imf::FLOAT, offsetof(SampleRecord, t1)},
    {"R", Imf::FLOAT, offsetof(SampleRecord, r)},
    {"G", Imf::FLOAT, offsetof(SampleRecord, g)},
    {"B", Imf::FLOAT, offsetof(SampleRecord, b)},
    {"A", Imf::FLOAT, offsetof(SampleRecord, alpha)},
    {"scalar", Imf::FLOAT, offsetof(SampleRecord, scalar)},
    {"alpha_raw", Imf::FLOAT, offsetof(SampleRecord, alpha_raw)},
    {"accumulated_alpha", Imf::FLOAT, offsetof(SampleRecord, accumulated_alpha)},
    {"source", Imf::UINT, offsetof(SampleRecord, source)},
}};
enum Field { kZ, kZBack, kR, kG, kB, kA, kScalar, kAlphaRaw, kAccumulated, kSource };
using Present = std::array<bool, kChannels.size()>;
static_assert(std::is_standard_layout_v<SampleRecord>, "offsetof needs a standard-layout record");

// Pixels per band of scanlines: bounds the pointer tables (10 pointers per pixel).
constexpr std::size_t kPixelsPerBand = std::size_t{1} << 16;

// OpenEXR addresses pixel (x, y) as base + x * xStride + y * yStride; `first` holds pixel
// (x0, y0). Computed on integers: the base itself may lie outside any object.
char* slice_base(const void* first, int x0, int y0, std::size_t x_stride, std::size_t y_stride) {
  const auto shift = static_cast<std::uintptr_t>(static_cast<std::intptr_t>(x0)) * x_stride +
                     static_cast<std::uintptr_t>(static_cast<std::intptr_t>(y0)) * y_stride;
  return reinterpret_cast<char*>(reinterpret_cast<std::uintptr_t>(first) - shift);
}

// The frame buffer for scanlines [y0, y0 + rows) of a width-`w` window at (x0, wy0):
// counts for the whole window, one pointer table per present channel into `records`.
class Band {
 public:
  Band(int w, int x0, int wy0) : w_(w), x0_(x0), wy0_(wy0) {}

  Imf::DeepFrameBuffer frame_buffer(const std::uint32_t* counts, const std::uint64_t* offsets,
                                    SampleRecord* records, int y0, int rows,
                                    const Present& present) {
    const std::size_t w = static_cast<std::size_t>(w_);
    const std::size_t first = static_cast<std::size_t>(y0) * w;
    const std::size_t n = static_cast<std::size_t>(rows) * w;
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(
        Imf::UINT, slice_base(counts, x0_, wy0_, sizeof(std::uint32_t), sizeof(std::uint32_t) * w),
        sizeof(std::uint32_t), sizeof(std::uint32_t) * w));
    for (std::size_t c = 0; c < kChannels.size(); ++c) {
      if (!present[c]) continue;
      auto& table = tables_[c];
      table.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        table[i] = counts[first + i] == 0 ? nullptr
                                          : reinterpret_cast<char*>(records + offsets[first + i]) +
                                                kChannels[c].offset;
      fb.insert(
          kChannels[c].name,
          Imf::DeepSlice(kChannels[c].type,
                         slice_base(table.data(), x0_, wy0_ + y0, sizeof(char*), sizeof(char*) * w),
                         sizeof(char*), sizeof(char*) * w, sizeof(SampleRecord)));
    }
    return fb;
  }

  static int rows_per_band(int w) {
    return static_cast<int>(std::max<std::size_t>(1, kPixelsPerBand / static_cast<std::size_t>(w)));
  }

 private:
  int w_, x0_, wy0_;
  std::array<std::vector<char*>, kChannels.size()> tables_;
};

Imf::Header deep_header(const SampleRecords& records, const std::string& spec_json,
                        const char* version) {
  Imf::Header header(records.width(), records.height());
  header.setType(Imf::DEEPSCANLINE);
  header.compression() = Imf::ZIPS_COMPRESSION;
  for (const auto& c : kChannels) header.channels().insert(c.name, Imf::Channel(c.type));
  detail::add_dvrdiff_attributes(header, spec_json, version);
  return header;
}

void write_records(const SampleRecords& records, Imf::DeepScanLineOutputFile& file) {
  const int w = records.width();
  const int h = records.height();
  std::vector<std::uint32_t> counts(records.pixel_count());
  for (std::size_t p = 0; p < counts.size(); ++p)
    counts[p] = static_cast<std::uint32_t>(records.count(p));
  // OpenEXR's API takes non-const pointers but only reads from them when writing.
  auto* data = const_cast<SampleRecord*>(records.records().data());
  Present all;
  all.fill(true);
  Band band(w, 0, 0);
  const int step = Band::rows_per_band(w);
  for (int y0 = 0; y0 < h; y0 += step) {
    const int rows = std::min(step, h - y0);
    file.setFrameBuffer(
        band.frame_buffer(counts.data(), records.offsets().data(), data, y0, rows, all));
    file.writePixels(rows);
  }
}

// Fills what a foreign file did not provide (see read_deep_exr).
void fill_missing(const Present& present, std::span<const std::uint32_t> counts,
                  std::vector<SampleRecord>& records) {
  std::size_t i = 0;
  for (const std::uint32_t n : counts) {
    float accumulated = 0;
    for (std::uint32_t k = 0; k < n; ++k, ++i) {
      SampleRecord& s = records[i];
      if (!present[kZBack]) s.t1 = s.t0;
      if (!present[kAlphaRaw]) s.alpha_raw = s.alpha;
      accumulated += (1.0f - accumulated) * s.alpha;
      if (!present[kAccumulated]) s.accumulated_alpha = accumulated;
    }
  }
}

void check_deep_scanline(const std::filesystem::path& path) {
  bool tiled = false, deep = false, multipart = false;
  if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multipart))
    throw Error(ErrorKind::Input, path.string() + ": not an OpenEXR file");
  if (!deep)
    throw Error(ErrorKind::Input,
                path.string() + ": a flat EXR, not a deep image (sample records)");
  if (tiled)
    throw Error(ErrorKind::Input, path.string() + ": deep tiled EXR files are not supported");
}

DeepExr read_records(const std::filesystem::path& path, std::uint64_t file_size) {
  Imf::DeepScanLineInputFile file(path.c_str(), detail::exr_threads());
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const long long lw = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long lh = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (lw < 1 || lh < 1 || lw * lh > (1LL << 31))
    throw Error(ErrorKind::Input, path.string() + ": unsupported data window " +
                                      std::to_string(lw) + "x" + std::to_string(lh));
  const int w = static_cast<int>(lw), h = static_cast<int>(lh);
  Present present{};
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    const Imf::Channel* ch = header.channels().findChannel(kChannels[c].name);
    present[c] = ch != nullptr;
    if (ch != nullptr && (ch->xSampling != 1 || ch->ySampling != 1))
      throw Error(ErrorKind::Input, path.string() + ": channel \"" + kChannels[c].name +
                                        "\" is subsampled (not supported)");
  }
  if (!file.isComplete())
    throw Error(ErrorKind::Input, path.string() + ": incomplete file (truncated?)");

  const std::size_t pixels = static_cast<std::size_t>(lw * lh);
  std::vector<std::uint32_t> counts(pixels);
  std::vector<std::uint64_t> offsets(pixels + 1, 0);
  Band band(w, window.min.x, window.min.y);
  file.setFrameBuffer(band.frame_buffer(counts.data(), offsets.data(), nullptr, 0, 0, Present{}));
  file.readPixelSampleCounts(window.min.y, window.max.y);
  for (std::size_t p = 0; p < pixels; ++p) offsets[p + 1] = offsets[p] + counts[p];
  detail::check_decoded_size(
      path, file_size, static_cast<long double>(offsets.back()) * sizeof(SampleRecord),
      std::to_string(offsets.back()) + " samples");

  std::vector<SampleRecord> records(offsets.back());
  for (SampleRecord& s : records) s.alpha = 1;  // A missing: opaque samples
  const int step = Band::rows_per_band(w);
  for (int y0 = 0; y0 < h; y0 += step) {
    const int rows = std::min(step, h - y0);
    const int first = window.min.y + y0, last = first + rows - 1;
    file.setFrameBuffer(
        band.frame_buffer(counts.data(), offsets.data(), records.data(), y0, rows, present));
    file.readPixelSampleCounts(first, last);  // a new frame buffer forgets them; same values
    file.readPixels(first, last);
  }
  if (!std::all_of(present.begin(), present.end(), [](bool b) { return b; }))
    fill_missing(present, counts, records);
  return {SampleRecords::from_counts(w, h, counts, std::move(records)),
          detail::spec_attribute(header)};
}

}  // namespace

void write_deep_exr(const SampleRecords& records, const std::filesystem::path& path,
                    const std::string& spec_json, const char* version) {
  if (records.width() < 1 || records.height() < 1)
    throw Error(ErrorKind::Output, path.string() + ": cannot write empty sample records");
  for (std::size_t p = 0; p < records.pixel_count(); ++p)
    if (records.count(p) > std::numeric_limits<std::uint32_t>::max())
      throw Error(ErrorKind::Output, path.string() + ": too many records at one pixel");
  detail::write_exr_file(path, [&](Imf::StdOFStream& stream) {
    Imf::DeepScanLineOutputFile file(stream, deep_header(records, spec_json, version), detail::exr_threads());
    write_records(records, file);
  });
}

DeepExr read_deep_exr(const std::filesystem::path& path) {
  detail::check_input_file(path);
  return detail::guarded(ErrorKind::Input, path, [&] {
    const detail::ExrHeaderScan scan = detail::scan_exr_header(path);  // before OpenEXR
    check_deep_scanline(path);
    return read_records(path, scan.file_size);
  });
}

}  // namespace dvrdiff::io
