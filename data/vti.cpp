// VTK XML image data reading: the elements and attributes of vtkXMLImageDataReader's files,
// the array layouts of vtkXMLDataParser (a header of UInt32 or UInt64 words: the byte
// count, or for vtkZLibDataCompressor [blocks, block size, last block size, compressed
// sizes...] before the zlib streams) and base64 as vtkBase64OutputStream writes it.
#include "data/vti.hpp"

#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "base/error.hpp"
#include "data/samples_impl.hpp"
#include "data/xml_scan_impl.hpp"

namespace dvrdiff::data {
namespace {

using detail::StoredType;
using detail::XmlElement;

constexpr const char* kReadTypes = "Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32 or Float64";

// Base64 from `text` until its end or a '<'; whitespace is skipped, and a padded group may be
// followed by another stream (VTK encodes a compressed array's header and data separately).
std::string decode_base64(std::string_view text, const std::string& what) {
  std::string out;
  std::uint32_t group = 0;
  int symbols = 0, pads = 0;
  for (std::size_t i = 0; i < text.size() && text[i] != '<'; ++i) {
    const char c = text[i];
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') v = 64;
    else if (std::isspace(static_cast<unsigned char>(c))) continue;
    else throw_input_error(what + ": base64 data holds '" + std::string(1, c) + "' (expected A-Z, a-z, 0-9, +, / or =)");
    if (v == 64 ? symbols < 2 : pads > 0)
      throw_input_error(what + ": base64 data has a misplaced '=' (expected it only at a group's end)");
    if (v == 64) ++pads;
    group = group << 6 | static_cast<std::uint32_t>(v == 64 ? 0 : v);
    if (++symbols < 4) continue;
    for (int b = 0; b < 3 - pads; ++b) out += static_cast<char>((group >> (16 - 8 * b)) & 0xff);
    group = 0, symbols = 0, pads = 0;
  }
  if (symbols != 0) throw_input_error(what + ": base64 data ends inside a group of four characters");
  return out;
}

struct VtiFile {
  VolumeFileInfo info;
  detail::SampleLayout layout;
  std::string bytes;  // the samples as stored, when decoded
};

class Reader {
 public:
  explicit Reader(const FileParams& params) : where_(params.path) {}
  VtiFile parse(const FileParams& params, bool decode);

 private:
  [[noreturn]] void fail(const std::string& message) const { throw_input_error(where_ + ": " + message); }
  const XmlElement* child(int parent, const char* name, bool required, bool unique = true) const;
  std::vector<double> numbers(const XmlElement& e, const char* key, std::size_t n) const;
  std::string array_bytes(std::string_view payload, bool compressed, std::int64_t expected) const;
  std::string ascii_bytes(const XmlElement& e, StoredType type, std::int64_t count) const;

  std::string where_, array_;  // array_: `DataArray "name"` for messages
  std::string text_;
  detail::XmlDocument doc_;
  int word_ = 4;
  bool big_ = false;
};

const XmlElement* Reader::child(int parent, const char* name, bool required, bool unique) const {
  const XmlElement* found = nullptr;
  for (const XmlElement& e : doc_.elements) {
    if (e.parent != parent || e.name != name) continue;
    if (found && unique) fail(std::string("more than one <") + name + "> (expected one)");
    if (!found) found = &e;
  }
  if (!found && required) fail(std::string("no <") + name + "> element (expected one)");
  return found;
}

std::vector<double> Reader::numbers(const XmlElement& e, const char* key, std::size_t n) const {
  const std::string* value = e.attribute(key);
  if (!value) fail("<" + e.name + "> has no " + key + " attribute");
  return detail::finite_numbers(*value, n, [&](const std::string& what) { fail("<" + e.name + "> " + key + what); });
}

// The samples' bytes from an array's binary payload (its header, then data or blocks).
std::string Reader::array_bytes(std::string_view payload, bool compressed, std::int64_t expected) const {
  const auto words_in = static_cast<std::uint64_t>(payload.size()) / static_cast<std::uint64_t>(word_);
  auto word = [&](std::uint64_t i) {
    std::uint64_t w = 0;
    for (int b = 0; b < word_; ++b)
      w = w << 8 | static_cast<unsigned char>(payload[i * word_ + static_cast<std::uint64_t>(big_ ? b : word_ - 1 - b)]);
    return w;
  };
  const auto available = [&](std::uint64_t header_words) {
    return static_cast<std::int64_t>(payload.size() - header_words * static_cast<std::uint64_t>(word_));
  };
  if (!compressed) {
    if (words_in < 1) fail(array_ + ": truncated data: no header word before the data");
    if (word(0) != static_cast<std::uint64_t>(expected))
      fail(array_ + ": the data block has " + std::to_string(word(0)) + " bytes (expected " +
           std::to_string(expected) + " for the extent)");
    if (available(1) < expected) detail::throw_truncated(where_, expected, available(1));
    return std::string(payload.substr(static_cast<std::size_t>(word_), static_cast<std::size_t>(expected)));
  }
  if (words_in < 3) fail(array_ + ": truncated data: the compression header is cut short");
  const std::uint64_t blocks = word(0), block_size = word(1), last = word(2);
  if (blocks == 0 || block_size == 0 || last > block_size)
    fail(array_ + ": compression header of " + std::to_string(blocks) + " blocks of " +
         std::to_string(block_size) + " bytes, the last " + std::to_string(last) +
         " (expected at least one block, none larger than the block size)");
  if (blocks > words_in - 3)
    fail(array_ + ": truncated data: the compression header names " + std::to_string(blocks) +
         " blocks, but the array has " + std::to_string(payload.size()) + " bytes");
  const auto want = static_cast<std::uint64_t>(expected);
  const std::uint64_t last_size = last ? last : block_size;
  if (blocks - 1 > want / block_size || (blocks - 1) * block_size + last_size != want)
    fail(array_ + ": compressed blocks of " + std::to_string(blocks) + " x " +
         std::to_string(block_size) + " bytes (last " + std::to_string(last_size) +
         ") do not hold " + std::to_string(expected) + " bytes (expected for the extent)");
  std::uint64_t at = (3 + blocks) * static_cast<std::uint64_t>(word_);
  std::string out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t size = word(3 + b);
    if (size > payload.size() - at)
      detail::throw_truncated(where_, expected, static_cast<std::int64_t>(out.size()),
                              " (a compressed block goes past the end of the data)");
    const std::string block = detail::inflate_exactly(
        reinterpret_cast<const unsigned char*>(payload.data() + at), static_cast<std::size_t>(size),
        static_cast<std::int64_t>(b + 1 == blocks ? last_size : block_size),
        where_ + ": " + array_ + ": block " + std::to_string(b));
    out += block;
    at += size;
  }
  return out;
}

// ASCII samples as little-endian bytes of `type`: exactly `count` numbers in range.
std::string Reader::ascii_bytes(const XmlElement& e, StoredType type, std::int64_t count) const {
  std::string out;
  const std::size_t size = detail::stored_type_size(type);
  std::int64_t n = 0;
  auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  for (const auto& [b, end] : e.text)
    for (std::size_t i = b; i < end;) {
      while (i < end && is_space(text_[i])) ++i;
      const std::size_t t = i;
      while (i < end && !is_space(text_[i])) ++i;
      if (i == t) break;
      const std::string token = text_.substr(t, std::min<std::size_t>(i - t, 64));
      if (n == count) fail(array_ + ": more than " + std::to_string(count) + " values (expected " +
                           std::to_string(count) + " for the extent)");
      char* stop = nullptr;
      errno = 0;
      std::uint64_t w = 0;
      bool beyond = false;
      if (type == StoredType::F32) {
        const float v = std::strtof(token.c_str(), &stop);
        beyond = errno == ERANGE && std::isinf(v);
        w = std::bit_cast<std::uint32_t>(v);
      } else if (type == StoredType::F64) {
        const double v = std::strtod(token.c_str(), &stop);
        beyond = errno == ERANGE && std::isinf(v);
        w = std::bit_cast<std::uint64_t>(v);
      } else {
        const long long v = std::strtoll(token.c_str(), &stop, 10);
        const double lo = type == StoredType::I8 ? -128.0 : type == StoredType::I16 ? -32768.0
                          : type == StoredType::I32 ? -2147483648.0 : 0.0;
        const double hi = std::ldexp(1.0, static_cast<int>(8 * size) - (lo < 0 ? 1 : 0)) - 1;
        beyond = errno == ERANGE || static_cast<double>(v) < lo || static_cast<double>(v) > hi;
        w = static_cast<std::uint64_t>(v);
      }
      if (*stop != '\0' || i - t > 64) fail(array_ + ": \"" + token.substr(0, 40) + "\" is not a number");
      if (beyond)
        fail(array_ + ": " + token + " is beyond the range of " + detail::stored_type_name(type));
      for (std::size_t k = 0; k < size; ++k) out += static_cast<char>((w >> (8 * k)) & 0xff);
      ++n;
    }
  if (n < count)
    fail(array_ + ": " + std::to_string(n) + " values (expected " + std::to_string(count) + " for the extent)");
  return out;
}

VtiFile Reader::parse(const FileParams& params, bool decode) {
  text_ = detail::read_whole_file(params.path, std::int64_t{1} << 40);
  const std::size_t first = text_.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text_[first] != '<')
    fail("not a VTK XML file (it does not begin with an XML tag)");
  doc_ = detail::scan_xml(text_, "AppendedData", where_);
  const XmlElement& root = doc_.elements.front();
  if (root.name != "VTKFile") fail("not a VTK XML file (the first element is <" + root.name + ">, expected <VTKFile>)");
  const std::string* type = root.attribute("type");
  if (!type || *type != "ImageData")
    fail("VTKFile type \"" + (type ? *type : std::string()) + "\" (expected ImageData: dvrdiff reads VTK image data)");
  const std::string* order = root.attribute("byte_order");
  if (order && *order != "LittleEndian" && *order != "BigEndian")
    fail("byte_order \"" + *order + "\" (expected LittleEndian or BigEndian)");
  big_ = order && *order == "BigEndian";
  const std::string* header_type = root.attribute("header_type");
  if (header_type && *header_type != "UInt32" && *header_type != "UInt64")
    fail("header_type \"" + *header_type + "\" (expected UInt32 or UInt64)");
  word_ = header_type && *header_type == "UInt64" ? 8 : 4;
  const std::string* compressor = root.attribute("compressor");
  if (compressor && !compressor->empty() && *compressor != "vtkZLibDataCompressor")
    fail("compressor \"" + *compressor + "\" is not read (expected vtkZLibDataCompressor or none)");
  const bool compressed = compressor && !compressor->empty();

  const XmlElement* image = child(0, "ImageData", true);
  const int image_index = static_cast<int>(image - doc_.elements.data());
  VtiFile out;
  VolumeFileInfo& info = out.info;
  const std::vector<double> extent = numbers(*image, "WholeExtent", 6);
  for (int a = 0; a < 3; ++a) {
    const double lo = extent[2 * a], hi = extent[2 * a + 1];
    if (lo != std::floor(lo) || hi != std::floor(hi) || std::fabs(lo) > 2147483647.0 || std::fabs(hi) > 2147483647.0)
      fail("WholeExtent: axis " + std::to_string(a) + " from " + detail::format_number(lo) + " to " +
           detail::format_number(hi) + " (expected integers of the int range)");
    info.dims[a] = static_cast<std::int64_t>(hi - lo) + 1;
    if (info.dims[a] < 1)
      fail("WholeExtent: axis " + std::to_string(a) + " from " + detail::format_number(lo) + " to " +
           detail::format_number(hi) + " (expected first <= last)");
  }
  const std::vector<double> spacing = image->attribute("Spacing") ? numbers(*image, "Spacing", 3) : std::vector<double>{1, 1, 1};
  const std::vector<double> origin = image->attribute("Origin") ? numbers(*image, "Origin", 3) : std::vector<double>{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0))
      fail("Spacing " + detail::format_number(spacing[a]) + " on axis " + std::to_string(a) + " (expected a finite value > 0)");
    info.spacing[a] = spacing[a];
    info.origin[a] = origin[a] + spacing[a] * extent[2 * a];
    if (!std::isfinite(info.origin[a]))
      fail("Origin + Spacing * the WholeExtent's first index is " + detail::format_number(info.origin[a]) +
           " on axis " + std::to_string(a) + " (expected a finite position)");
  }
  if (image->attribute("Direction")) {
    const std::vector<double> d = numbers(*image, "Direction", 9);
    for (int i = 0; i < 9; ++i)
      if (d[i] != (i % 4 == 0 ? 1.0 : 0.0)) {
        info.notes.push_back("the Direction is not the identity (a rotation or a flip): the grid is "
                             "placed axis-aligned at its Origin, the rotation ignored");
        break;
      }
  }
  const XmlElement* piece = child(image_index, "Piece", true);
  const int piece_index = static_cast<int>(piece - doc_.elements.data());
  if (numbers(*piece, "Extent", 6) != extent)
    fail("the Piece's Extent is not the WholeExtent (expected one piece covering the image)");
  const XmlElement* point_data = child(piece_index, "PointData", false);
  if (!point_data) fail("no <PointData> (expected one scalar DataArray in it; cell data is not read)");
  const int point_index = static_cast<int>(point_data - doc_.elements.data());
  const XmlElement* array = child(point_index, "DataArray", false, false);
  if (!array) fail("no DataArray in <PointData> (expected one scalar array; cell data is not read)");
  if (const std::string* scalars = point_data->attribute("Scalars"); scalars && !scalars->empty()) {
    array = nullptr;
    for (const XmlElement& e : doc_.elements)
      if (e.parent == point_index && e.name == "DataArray" && e.attribute("Name") && *e.attribute("Name") == *scalars)
        array = &e;
    if (!array) fail("PointData Scalars \"" + *scalars + "\" names no DataArray in it");
  }
  const std::string* name = array->attribute("Name");
  array_ = "DataArray \"" + (name ? *name : std::string()) + "\"";
  static const std::map<std::string, StoredType> kTypes = {
      {"Int8", StoredType::I8},   {"UInt8", StoredType::U8},   {"Int16", StoredType::I16},
      {"UInt16", StoredType::U16}, {"Int32", StoredType::I32}, {"UInt32", StoredType::U32},
      {"Float32", StoredType::F32}, {"Float64", StoredType::F64}};
  const std::string* array_type = array->attribute("type");
  const auto it = array_type ? kTypes.find(*array_type) : kTypes.end();
  if (it == kTypes.end())
    fail(array_ + ": type \"" + (array_type ? *array_type : std::string()) + "\" is not read (expected " + kReadTypes + ")");
  if (const std::string* c = array->attribute("NumberOfComponents"); c && *c != "1")
    fail(array_ + ": NumberOfComponents " + *c + " (expected 1: dvrdiff reads scalar volumes)");
  const std::string* format = array->attribute("format");
  const std::string fmt = format ? *format : "";
  if (fmt != "ascii" && fmt != "binary" && fmt != "appended")
    fail(array_ + ": format \"" + fmt + "\" (expected ascii, binary or appended)");

  detail::SampleLayout& layout = out.layout;
  layout.type = it->second;
  layout.endian = fmt == "ascii" ? Endian::Little : (big_ ? Endian::Big : Endian::Little);
  layout.dims = info.dims;
  layout.count = checked_sample_count(info.dims, where_);
  layout.spacing = info.spacing;
  layout.origin = info.origin;
  const std::int64_t expected = layout.count * static_cast<std::int64_t>(detail::stored_type_size(layout.type));
  std::string appended_encoding;
  std::size_t data_start = 0;
  if (fmt == "appended") {
    if (doc_.stop_end == std::string::npos) fail(array_ + ": format appended, but the file has no <AppendedData>");
    const XmlElement& appended = doc_.elements.back();
    const std::string* enc = appended.attribute("encoding");
    appended_encoding = enc ? *enc : "";
    if (appended_encoding != "raw" && appended_encoding != "base64")
      fail("AppendedData encoding \"" + appended_encoding + "\" (expected raw or base64)");
    data_start = text_.find('_', doc_.stop_end);
    if (data_start == std::string::npos || text_.find_first_not_of(" \t\r\n", doc_.stop_end) != data_start)
      fail("AppendedData does not begin with '_' (expected _ before the data)");
    const std::string* offset = array->attribute("offset");
    char* end = nullptr;
    errno = 0;
    const long long off = offset ? std::strtoll(offset->c_str(), &end, 10) : -1;
    if (!offset || *end != '\0' || errno == ERANGE || off < 0 ||
        static_cast<unsigned long long>(off) > text_.size() - data_start - 1)
      fail(array_ + ": offset \"" + (offset ? *offset : std::string()) + "\" (expected a position within the appended data)");
    data_start += 1 + static_cast<std::size_t>(off);
  }
  info.path = params.path;
  info.format = VolumeFormat::Vti;
  info.variant = fmt == "appended" ? "VTK image data, appended data" : "VTK image data, inline data";
  info.type = detail::volume_type(layout.type);
  if (detail::stored_type(info.type) != layout.type) info.file_type = detail::stored_type_name(layout.type);
  info.endian = layout.endian;
  info.encoding = fmt == "ascii" ? "ascii" : (fmt == "binary" || appended_encoding == "base64") ? "base64" : "raw";
  if (compressed && fmt != "ascii") info.encoding = info.encoding == "raw" ? "zlib" : "base64 zlib";
  info.header_bytes = info.encoding == "raw" ? static_cast<std::int64_t>(data_start) + word_ : 0;
  info.data_files = {params.path};
  if (!decode) return out;

  if (fmt == "ascii") {
    out.bytes = ascii_bytes(*array, layout.type, layout.count);
  } else if (fmt == "binary") {
    std::string content;
    for (const auto& [b, e] : array->text) content.append(text_, b, e - b);
    out.bytes = array_bytes(decode_base64(content, where_ + ": " + array_), compressed, expected);
  } else {
    const std::string_view rest = std::string_view(text_).substr(data_start);
    out.bytes = appended_encoding == "raw" ? array_bytes(rest, compressed, expected)
                                           : array_bytes(decode_base64(rest, where_ + ": " + array_), compressed, expected);
  }
  return out;
}

}  // namespace

VolumeFileInfo inspect_vti(const FileParams& params) { return Reader(params).parse(params, false).info; }

Volume read_vti(const FileParams& params) {
  const VtiFile file = Reader(params).parse(params, true);
  Samples values = detail::decode_stored(file.bytes, file.layout.type, file.layout.endian,
                                                     file.layout.dims, params.allow_nonfinite, params.path);
  return detail::finish_volume(file.layout, std::move(values), params);
}

}  // namespace dvrdiff::data
