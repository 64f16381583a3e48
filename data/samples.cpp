#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data::detail {
namespace {

constexpr std::size_t kChunk = std::size_t{1} << 16;

std::string bytes_text(std::int64_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

[[noreturn]] void throw_truncated(const std::filesystem::path& path, std::int64_t expected,
                                  std::int64_t found, const char* note = "") {
  throw_input_error(path.string() + ": truncated data: expected " + bytes_text(expected) +
                    ", found " + std::to_string(found) + note);
}

std::ifstream open_input(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path.string() + ": cannot open for reading");
  return in;
}

// Positions `in` after `source.start` and `source.line_skip` newlines; returns the offset.
std::int64_t skip_lines(std::ifstream& in, const DataSource& source, std::int64_t size) {
  if (source.start > size) throw_truncated(source.path, source.start, size);
  in.seekg(source.start);
  std::int64_t offset = source.start;
  for (std::int64_t lines = 0; lines < source.line_skip; ++offset) {
    const int c = in.get();
    if (c == EOF)
      throw_input_error(source.path.string() + ": line skip " + std::to_string(source.line_skip) +
                        " goes past the end of the file (" + std::to_string(lines) +
                        " lines found)");
    if (c == '\n') ++lines;
  }
  return offset;
}

std::string read_raw_source(const DataSource& source, std::int64_t expected) {
  const std::int64_t size = file_size_of(source.path);
  std::ifstream in = open_input(source.path);
  std::int64_t offset = skip_lines(in, source, size);
  if (source.byte_skip == -1) {
    if (size - offset < expected) throw_truncated(source.path, expected, size - offset);
    offset = size - expected;
  } else {
    // A skip past the end leaves nothing (and must not overflow the offset).
    offset = source.byte_skip > size - offset ? size : offset + source.byte_skip;
  }
  const std::int64_t found = size - offset < 0 ? 0 : size - offset;
  if (found < expected) throw_truncated(source.path, expected, found);
  if (found > expected)
    throw_input_error(source.path.string() + ": too much data: expected " + bytes_text(expected) +
                      ", found " + std::to_string(found));
  std::string bytes(static_cast<std::size_t>(expected), '\0');
  in.seekg(offset);
  in.read(bytes.data(), static_cast<std::streamsize>(expected));
  if (in.gcount() != expected) throw_truncated(source.path, expected, in.gcount());
  return bytes;
}

// Inflates at most byte_skip + expected + 1 bytes (the +1 detects excess data), growing the
// output as data arrives so a forged header cannot make us allocate what is not there.
std::string read_gzip_source(const DataSource& source, std::int64_t expected) {
  if (source.byte_skip < 0)
    throw_input_error(source.path.string() + ": byte skip -1 is allowed only with raw encoding");
  const std::int64_t size = file_size_of(source.path);
  std::ifstream in = open_input(source.path);
  skip_lines(in, source, size);
  // Deflate expands at most 1032:1, so a gzip file of `size` bytes inflates to no more than
  // 1032 * size: a skip beyond that leaves nothing, and bounding it keeps want + 1 in range.
  const std::int64_t int64_max = std::numeric_limits<std::int64_t>::max() - 1;
  const std::int64_t inflated_max = size > int64_max / 1032 ? int64_max : size * 1032;
  if (source.byte_skip > inflated_max - std::min(expected, inflated_max))
    throw_truncated(source.path, expected, 0);
  const std::int64_t want = source.byte_skip + expected;
  const std::string where = source.path.string();

  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw_input_error(where + ": cannot start zlib");
  std::string out;
  std::vector<unsigned char> input(kChunk);
  bool stream_end = false, more = false;
  int ret = Z_OK;
  while (true) {
    if (zs.avail_in == 0) {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(kChunk));
      zs.next_in = input.data();
      zs.avail_in = static_cast<uInt>(in.gcount());
      if (zs.avail_in == 0) break;
    }
    if (stream_end) {  // another gzip member follows (gzip allows concatenation)
      inflateReset(&zs);
      stream_end = false;
    }
    const std::int64_t room = want + 1 - static_cast<std::int64_t>(out.size());
    const std::size_t grow = static_cast<std::size_t>(std::min<std::int64_t>(room, kChunk));
    const std::size_t old = out.size();
    out.resize(old + grow);
    zs.next_out = reinterpret_cast<unsigned char*>(out.data() + old);
    zs.avail_out = static_cast<uInt>(grow);
    ret = inflate(&zs, Z_NO_FLUSH);
    out.resize(out.size() - zs.avail_out);
    if (ret == Z_STREAM_END)
      stream_end = true;
    else if (ret != Z_OK && ret != Z_BUF_ERROR)
      break;
    if (static_cast<std::int64_t>(out.size()) > want) {
      more = true;
      break;
    }
  }
  const std::string zmsg = zs.msg ? zs.msg : "";
  inflateEnd(&zs);
  if (more)
    throw_input_error(where + ": too much data: expected " + bytes_text(expected) +
                      " after decompression, found more");
  if (ret != Z_OK && ret != Z_STREAM_END && ret != Z_BUF_ERROR)
    throw_input_error(where + ": gzip data is corrupt (zlib: " +
                      (zmsg.empty() ? std::to_string(ret) : zmsg) + ")");
  const std::int64_t got = static_cast<std::int64_t>(out.size()) - source.byte_skip;
  if (got < expected) {
    const char* note =
        stream_end ? " after decompression" : " after decompression (the gzip stream is cut short)";
    throw_truncated(source.path, expected, got < 0 ? 0 : got, note);
  }
  return out.substr(static_cast<std::size_t>(source.byte_skip));
}

const char* nonfinite_name(float v) {
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "+Inf" : "-Inf";
}

}  // namespace

std::int64_t file_size_of(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw_input_error(path.string() + ": cannot open: no such file");
  if (std::filesystem::is_directory(status))
    throw_input_error(path.string() + ": cannot open: is a directory");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw_input_error(path.string() + ": cannot open: " + ec.message());
  return static_cast<std::int64_t>(size);
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

std::vector<float> decode_samples(const std::string& bytes, ScalarType type, Endian endian,
                                  const Dims& dims, bool allow_nonfinite, const std::string& what) {
  const std::size_t size = scalar_type_size(type);
  const std::size_t count = bytes.size() / size;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool big = endian == Endian::Big;
  auto u16 = [&](std::size_t n) -> std::uint16_t {
    const unsigned char* b = p + 2 * n;
    return big ? std::uint16_t(b[0] << 8 | b[1]) : std::uint16_t(b[1] << 8 | b[0]);
  };
  std::vector<float> values(count);
  for (std::size_t n = 0; n < count; ++n) {
    switch (type) {
      case ScalarType::U8: values[n] = p[n]; break;
      case ScalarType::U16: values[n] = u16(n); break;
      case ScalarType::I16: values[n] = static_cast<std::int16_t>(u16(n)); break;
      case ScalarType::F32: {
        const unsigned char* b = p + 4 * n;
        const std::uint32_t w = big ? std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 |
                                          std::uint32_t(b[2]) << 8 | b[3]
                                    : std::uint32_t(b[3]) << 24 | std::uint32_t(b[2]) << 16 |
                                          std::uint32_t(b[1]) << 8 | b[0];
        values[n] = std::bit_cast<float>(w);
        break;
      }
    }
  }
  if (type == ScalarType::F32 && !allow_nonfinite) {
    for (std::size_t n = 0; n < count; ++n) {
      if (std::isfinite(values[n])) continue;
      const auto k = static_cast<std::int64_t>(n);
      const std::int64_t i = k % dims[0], j = k / dims[0] % dims[1], kk = k / dims[0] / dims[1];
      throw_input_error(what + ": sample " + std::to_string(k) + " at (" + std::to_string(i) + "," +
                        std::to_string(j) + "," + std::to_string(kk) + ") is " +
                        nonfinite_name(values[n]) +
                        " (pass allow_nonfinite to accept non-finite samples)");
    }
  }
  return values;
}

std::vector<float> load_samples(const SampleLayout& layout, bool allow_nonfinite) {
  const std::int64_t total =
      layout.count * static_cast<std::int64_t>(scalar_type_size(layout.type));
  const auto n = static_cast<std::int64_t>(layout.sources.size());
  DVRDIFF_DCHECK(n > 0 && total % n == 0);
  const std::int64_t share = total / n;
  std::string bytes;
  for (const DataSource& source : layout.sources) {
    std::string part =
        layout.gzip ? read_gzip_source(source, share) : read_raw_source(source, share);
    if (n == 1)
      bytes = std::move(part);
    else
      bytes += part;
  }
  const std::string what = n == 1 ? layout.sources.front().path.string()
                                  : layout.sources.front().path.string() + " (and " +
                                        std::to_string(n - 1) + " more data files)";
  return decode_samples(bytes, layout.type, layout.endian, layout.dims, allow_nonfinite, what);
}

Volume finish_volume(const SampleLayout& layout, std::vector<float> values,
                     const FileParams& params) {
  std::array<double, 3> spacing = params.spacing.value_or(layout.spacing);
  std::array<double, 3> origin = params.origin.value_or(layout.origin);
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(spacing[a]) && spacing[a] > 0))
      throw_spec_error("scene.volume.spacing: " + format_number(spacing[a]) + " on axis " +
                       std::to_string(a) + " (expected a finite value > 0)");
    if (!std::isfinite(origin[a]))
      throw_spec_error("scene.volume.origin: " + format_number(origin[a]) + " on axis " +
                       std::to_string(a) + " (expected a finite value)");
  }
  return Volume(layout.dims, std::move(values), spacing, origin, layout.type);
}

}  // namespace dvrdiff::data::detail
