#include "data/nrrd.hpp"

#include <zlib.h>

#include <bit>
#include <cmath>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {
namespace {

const char* nrrd_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return "uint8";
    case ScalarType::U16: return "uint16";
    case ScalarType::I16: return "int16";
    case ScalarType::F32: return "float";
  }
  return "?";
}

// The samples as little-endian bytes of `type`; integer types need exact values.
std::string encode_samples(const Volume& volume, ScalarType type, const std::string& what) {
  const auto count = static_cast<std::size_t>(volume.sample_count());
  const std::size_t size = scalar_type_size(type);
  std::string bytes(count * size, '\0');
  auto* out = reinterpret_cast<unsigned char*>(bytes.data());
  double lo = 0, hi = 0;
  if (type == ScalarType::U8) hi = 255;
  if (type == ScalarType::U16) hi = 65535;
  if (type == ScalarType::I16) lo = -32768, hi = 32767;
  const Dims& dims = volume.dims();
  for (std::size_t n = 0; n < count; ++n) {
    const float v = volume.value(n);
    if (type == ScalarType::F32) {
      const auto w = std::bit_cast<std::uint32_t>(v);
      for (int b = 0; b < 4; ++b) out[4 * n + b] = static_cast<unsigned char>(w >> (8 * b));
      continue;
    }
    if (!(std::isfinite(v) && v == std::nearbyint(v) && v >= lo && v <= hi)) {
      const auto k = static_cast<std::int64_t>(n);
      throw Error(ErrorKind::Output,
                  what + ": sample " + std::to_string(k) + " at (" + std::to_string(k % dims[0]) +
                      "," + std::to_string(k / dims[0] % dims[1]) + "," +
                      std::to_string(k / dims[0] / dims[1]) + ") is " + detail::format_number(v) +
                      ", which " + nrrd_type_name(type) +
                      " cannot hold exactly (expected integers " + detail::format_number(lo) +
                      ".." + detail::format_number(hi) + "; write float instead)");
    }
    const auto w = static_cast<std::uint16_t>(static_cast<std::int32_t>(v));
    out[size * n] = static_cast<unsigned char>(w & 0xff);
    if (size == 2) out[size * n + 1] = static_cast<unsigned char>(w >> 8);
  }
  return bytes;
}

std::string gzip(const std::string& bytes, const std::string& what) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error(ErrorKind::Internal, what + ": cannot start zlib");
  std::string out(deflateBound(&zs, static_cast<uLong>(bytes.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  std::size_t in_left = bytes.size();
  std::size_t written = 0;
  int ret = Z_OK;
  do {  // zlib counts in uInt: feed at most 1 GiB at a time
    const std::size_t chunk = std::min<std::size_t>(in_left, std::size_t{1} << 30);
    zs.avail_in = static_cast<uInt>(chunk);
    in_left -= chunk;
    const int flush = in_left == 0 ? Z_FINISH : Z_NO_FLUSH;
    do {
      if (written == out.size()) out.resize(out.size() * 2);
      const std::size_t room = std::min<std::size_t>(out.size() - written, std::size_t{1} << 30);
      zs.next_out = reinterpret_cast<Bytef*>(out.data() + written);
      zs.avail_out = static_cast<uInt>(room);
      ret = deflate(&zs, flush);
      written += room - zs.avail_out;
    } while (zs.avail_out == 0 || (flush == Z_FINISH && ret != Z_STREAM_END));
  } while (in_left > 0);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) throw Error(ErrorKind::Internal, what + ": gzip compression failed");
  out.resize(written);
  return out;
}

}  // namespace

Volume read_nrrd(const FileParams& params, ReadBox* box) {
  const NrrdHeader header = read_nrrd_header(params.path);
  detail::SampleLayout layout;
  layout.type = detail::stored_type(header.type);
  layout.endian = header.endian;
  layout.gzip = header.encoding == NrrdEncoding::Gzip;
  layout.dims = header.dims;
  layout.count = checked_sample_count(header.dims, params.path);
  layout.spacing = header.spacing;
  layout.origin = header.origin;
  for (const auto& file : header.data_files)
    layout.sources.push_back({file, header.data_start, header.line_skip, header.byte_skip});
  layout.box = box;
  Samples values = detail::load_samples(layout, params.allow_nonfinite);
  return detail::finish_volume(layout, std::move(values), params);
}

std::string nrrd_file_bytes(const Volume& volume, NrrdEncoding encoding,
                            std::optional<ScalarType> type, const std::string& what) {
  if (volume.sample_count() == 0)
    throw Error(ErrorKind::Output, what + ": cannot write an empty volume");
  const ScalarType t = type.value_or(volume.source_type());
  const std::string data = encode_samples(volume, t, what);
  const Dims& d = volume.dims();
  const auto& s = volume.spacing();
  const auto& o = volume.origin();
  using detail::format_number;
  std::string h = "NRRD0004\n";
  h += "# Complete NRRD file format specification at:\n";
  h += "# http://teem.sourceforge.net/nrrd/format.html\n";
  h += std::string("type: ") + nrrd_type_name(t) + "\n";
  h += "dimension: 3\n";
  h += "sizes: " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]) +
       "\n";
  if (volume.grid() == GridKind::Rectilinear)
    h += "# rectilinear grid written as regular: spacings are the mean spacing per axis\n";
  h += "spacings: " + format_number(s[0]) + " " + format_number(s[1]) + " " + format_number(s[2]) +
       "\n";
  h += "axis mins: " + format_number(o[0]) + " " + format_number(o[1]) + " " + format_number(o[2]) +
       "\n";
  if (scalar_type_size(t) > 1) h += "endian: little\n";
  h += std::string("encoding: ") + (encoding == NrrdEncoding::Gzip ? "gzip" : "raw") + "\n\n";
  return h + (encoding == NrrdEncoding::Gzip ? gzip(data, what) : data);
}

void write_nrrd(const Volume& volume, const std::filesystem::path& path, NrrdEncoding encoding,
                std::optional<ScalarType> type) {
  write_file_atomically(path, nrrd_file_bytes(volume, encoding, type, path.string()));
}

}  // namespace dvrdiff::data
