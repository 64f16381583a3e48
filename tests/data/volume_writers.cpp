#include "tests/data/volume_writers.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dvrdiff::data::testing {
namespace {

void put(std::string& out, std::uint64_t w, int size, bool big) {
  for (int b = 0; b < size; ++b) {
    const int shift = big ? 8 * (size - 1 - b) : 8 * b;
    out += static_cast<char>((w >> shift) & 0xff);
  }
}

// Writes `value` at `offset` of `h` as an integer or float of `size` bytes.
void set_word(std::string& h, std::size_t offset, std::uint64_t w, int size, bool big) {
  for (int b = 0; b < size; ++b) {
    const int shift = big ? 8 * (size - 1 - b) : 8 * b;
    h.at(offset + static_cast<std::size_t>(b)) = static_cast<char>((w >> shift) & 0xff);
  }
}
void set_int(std::string& h, std::size_t offset, std::int64_t value, int size, bool big) {
  set_word(h, offset, static_cast<std::uint64_t>(value), size, big);
}
void set_real(std::string& h, std::size_t offset, double value, int size, bool big) {
  set_word(h, offset,
           size == 4 ? std::bit_cast<std::uint32_t>(static_cast<float>(value))
                     : std::bit_cast<std::uint64_t>(value),
           size, big);
}

std::string deflate_bytes(const std::string& bytes, int window_bits) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2");
  std::string out(deflateBound(&zs, static_cast<uLong>(bytes.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

std::string join(const double* v, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    if (i) out += ' ';
    out += buf;
  }
  return out;
}

}  // namespace

std::string encode_values(const std::vector<double>& values, const std::string& type, bool big) {
  std::string out;
  for (double v : values) {
    if (type == "uint8" || type == "int8")
      put(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)), 1, big);
    else if (type == "uint16" || type == "int16")
      put(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)), 2, big);
    else if (type == "uint32" || type == "int32")
      put(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)), 4, big);
    else if (type == "int64")
      put(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)), 8, big);
    else if (type == "float32")
      put(out, std::bit_cast<std::uint32_t>(static_cast<float>(v)), 4, big);
    else if (type == "float64")
      put(out, std::bit_cast<std::uint64_t>(v), 8, big);
    else
      throw std::invalid_argument("encode_values: " + type);
  }
  return out;
}

std::string gzip_bytes(const std::string& bytes) { return deflate_bytes(bytes, 15 + 16); }
std::string zlib_bytes(const std::string& bytes) { return deflate_bytes(bytes, 15); }

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t w = 0;
    for (std::size_t k = 0; k < 3; ++k)
      w = w << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k)
      out += k <= n ? digits[(w >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

int nifti_datatype(const std::string& type) {
  if (type == "uint8") return 2;
  if (type == "int16") return 4;
  if (type == "int32") return 8;
  if (type == "float32") return 16;
  if (type == "float64") return 64;
  if (type == "int8") return 256;
  if (type == "uint16") return 512;
  if (type == "uint32") return 768;
  if (type == "int64") return 1024;
  throw std::invalid_argument("nifti_datatype: " + type);
}

std::string nifti_header(const NiftiHeader& n) {
  const bool one = n.version == 1;
  const int hdr = one ? 348 : 540, isz = one ? 2 : 8, rsz = one ? 4 : 8;
  std::string h(static_cast<std::size_t>(hdr), '\0');
  set_int(h, 0, n.sizeof_hdr ? n.sizeof_hdr : hdr, 4, n.big);
  const std::string v = std::to_string(n.version);
  std::string magic = n.pair ? "ni" : "n+";
  magic += v;
  magic += '\0';
  if (one) {
    h.replace(344, 4, magic);
  } else {
    h.replace(4, 8, magic + "\r\n\032\n");
  }
  const std::size_t dim = one ? 40 : 16, pixdim = one ? 76 : 104;
  for (std::size_t a = 0; a < n.dim.size() && a < 8; ++a)
    set_int(h, dim + isz * a, n.dim[a], isz, n.big);
  set_int(h, one ? 70 : 12, n.datatype, 2, n.big);
  int bitpix = n.bitpix;
  if (!bitpix) {
    for (const char* t : {"uint8", "int8"}) if (nifti_datatype(t) == n.datatype) bitpix = 8;
    for (const char* t : {"uint16", "int16"}) if (nifti_datatype(t) == n.datatype) bitpix = 16;
    for (const char* t : {"uint32", "int32", "float32"}) if (nifti_datatype(t) == n.datatype) bitpix = 32;
    for (const char* t : {"float64", "int64"}) if (nifti_datatype(t) == n.datatype) bitpix = 64;
  }
  set_int(h, one ? 72 : 14, bitpix, 2, n.big);
  for (int a = 0; a < 4; ++a) set_real(h, pixdim + rsz * a, n.pixdim[a], rsz, n.big);
  for (int a = 4; a < 8; ++a) set_real(h, pixdim + rsz * a, 1.0, rsz, n.big);
  const double offset = n.vox_offset != -1 ? n.vox_offset : (n.pair ? 0.0 : hdr + 4.0);
  if (one)
    set_real(h, 108, offset, 4, n.big);
  else
    set_int(h, 168, static_cast<std::int64_t>(offset), 8, n.big);
  set_real(h, one ? 112 : 176, n.scl_slope, rsz, n.big);
  set_real(h, one ? 116 : 184, n.scl_inter, rsz, n.big);
  set_int(h, one ? 252 : 344, n.qform_code, one ? 2 : 4, n.big);
  set_int(h, one ? 254 : 348, n.sform_code, one ? 2 : 4, n.big);
  for (int i = 0; i < 3; ++i) {
    set_real(h, (one ? 256 : 352) + rsz * i, n.quatern[i], rsz, n.big);
    set_real(h, (one ? 268 : 376) + rsz * i, n.qoffset[i], rsz, n.big);
    for (int j = 0; j < 4; ++j)
      set_real(h, (one ? 280 : 400) + rsz * (4 * i + j), n.srow[i][j], rsz, n.big);
  }
  return n.pair ? h : h + std::string(4, '\0');  // the extension flag of a single file
}

std::string metaimage_header(const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out;
  for (const auto& [key, value] : fields) out += key + " = " + value + "\n";
  return out;
}

std::string met_type(const std::string& type) {
  if (type == "uint8") return "MET_UCHAR";
  if (type == "int8") return "MET_CHAR";
  if (type == "uint16") return "MET_USHORT";
  if (type == "int16") return "MET_SHORT";
  if (type == "uint32") return "MET_UINT";
  if (type == "int32") return "MET_INT";
  if (type == "float32") return "MET_FLOAT";
  if (type == "float64") return "MET_DOUBLE";
  if (type == "int64") return "MET_LONG_LONG";
  throw std::invalid_argument("met_type: " + type);
}

std::string vti_file(const VtiFile& v, const std::string& data, const std::string& ascii_text) {
  const int word = v.header_type == "UInt64" ? 8 : 4;
  // The array's bytes as VTK lays them out: a header, then the data or compressed blocks.
  std::string header, body;
  if (v.compressor.empty()) {
    put(header, data.size(), word, v.big);
    body = data;
  } else {
    const std::size_t blocks = (data.size() + v.block_size - 1) / v.block_size;
    std::vector<std::string> compressed;
    for (std::size_t b = 0; b < blocks; ++b)
      compressed.push_back(zlib_bytes(data.substr(b * v.block_size, v.block_size)));
    put(header, blocks, word, v.big);
    put(header, v.block_size, word, v.big);
    put(header, data.size() % v.block_size, word, v.big);
    for (const std::string& c : compressed) put(header, c.size(), word, v.big), body += c;
  }
  // Base64 as VTK writes it: header and data in one stream, or, compressed, one each.
  const std::string encoded = v.compressor.empty() ? base64(header + body)
                                                   : base64(header) + base64(body);
  const auto ext = [&](const std::array<int, 6>& e) {
    std::string s;
    for (int i = 0; i < 6; ++i) {
      if (i) s += ' ';
      s += std::to_string(e[i]);
    }
    return s;
  };
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"" +
                  std::string(v.big ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                  v.header_type + "\"";
  if (!v.compressor.empty()) x += " compressor=\"" + v.compressor + "\"";
  x += ">\n  <ImageData WholeExtent=\"" + ext(v.extent) + "\" Origin=\"" +
       join(v.origin.data(), 3) + "\" Spacing=\"" + join(v.spacing.data(), 3) + "\"";
  if (!v.direction.empty()) x += " Direction=\"" + v.direction + "\"";
  x += ">\n    <Piece Extent=\"" + ext(v.extent) + "\">\n      <PointData";
  if (!v.scalars.empty()) x += " Scalars=\"" + v.scalars + "\"";
  x += ">\n" + v.extra_arrays + "        <DataArray type=\"" + v.type + "\" Name=\"density\"";
  if (v.components != 1) x += " NumberOfComponents=\"" + std::to_string(v.components) + "\"";
  x += " format=\"" + v.format + "\"";
  if (v.format == "appended") x += " offset=\"0\"/>\n";
  else if (v.format == "ascii") x += ">\n" + ascii_text + "\n        </DataArray>\n";
  else x += ">\n          " + encoded + "\n        </DataArray>\n";
  x += "      </PointData>\n      <CellData>\n      </CellData>\n    </Piece>\n  </ImageData>\n";
  if (v.format == "appended")
    x += "  <AppendedData encoding=\"" + v.encoding + "\">\n   _" +
         (v.encoding == "raw" ? header + body : encoded) + "\n  </AppendedData>\n";
  return x + "</VTKFile>\n";
}

std::vector<double> values_of(const std::string& type) {
  if (type == "uint8") return {0, 255, 1, 2, 100, 7, 8, 9, 10, 11, 128, 254};
  if (type == "int8") return {-128, 127, 0, -1, 5, 6, 7, 8, 9, 10, 11, -12};
  if (type == "uint16") return {0, 65535, 1, 2, 300, 7, 8, 9, 10, 11, 32768, 4099};
  if (type == "int16") return {-32768, 32767, 0, -1, 300, 7, 8, 9, 10, 11, -300, 4099};
  if (type == "uint32") return {0, 4294967295.0, 16777217, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  if (type == "int32") return {-2147483648.0, 2147483647, -16777217, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  if (type == "float32") return {-0.0, 1e-42, 3.4e38, 1.5, -2.25, 6, 7, 8, 9, 10, 11, 12};
  return {0.1, 1e-300, -3e38, 1.5, 1e-40, 6, 7, 8, 9, 10, 11, 1.0 / 3};
}

}  // namespace dvrdiff::data::testing
