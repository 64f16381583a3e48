// MetaImage header parsing. Keys follow ITK's MetaIO (metaImage.cxx, metaObject.cxx): they
// are matched exactly, ElementDataFile ends the header, and keys dvrdiff has no use for
// (Comment, AnatomicalOrientation, CenterOfRotation, ElementMin, ...) are ignored.
#include "data/metaimage.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {
namespace {

using detail::StoredType;

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

struct Field {
  int line = 0;
  std::string value;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

struct MetaFile {
  VolumeFileInfo info;
  detail::SampleLayout layout;
};

class Parser {
 public:
  explicit Parser(const FileParams& params) : path_(params.path), where_(params.path) {}
  MetaFile parse();

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw_input_error(where_ + ": " + (line > 0 ? "line " + std::to_string(line) + ": " : "") +
                      message);
  }
  void read_lines(std::int64_t file_size);
  const Field* get(const std::string& key) const {
    const auto it = fields_.find(key);
    return it == fields_.end() ? nullptr : &it->second;
  }
  // The first of `keys` present; two present with different values is an error.
  const Field* alias(std::initializer_list<const char*> keys) const;
  std::vector<double> numbers(const char* key, const Field& f, std::size_t n) const;
  std::int64_t integer(const char* key, const Field& f) const;
  bool boolean(const char* key, const Field& f) const;
  StoredType element_type(const Field& f) const;

  std::filesystem::path path_;
  std::string where_;
  std::map<std::string, Field> fields_;
  std::vector<std::string> list_;  // ElementDataFile = LIST: the files after it
  std::int64_t header_end_ = 0;
};

void Parser::read_lines(std::int64_t file_size) {
  std::ifstream in = detail::open_input(path_);
  std::string text(static_cast<std::size_t>(std::min<std::int64_t>(file_size, kMaxHeaderBytes)), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t pos = 0;
  int number = 0;
  bool in_list = false;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos && text.size() == kMaxHeaderBytes) break;
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++number;
    if (in_list) {
      if (!trim(line).empty()) list_.push_back(trim(line));
      continue;
    }
    if (trim(line).empty()) continue;
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r')
        fail(number, "not a MetaImage header (binary data where a Key = Value line was expected)");
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos)
      fail(number, "\"" + trim(line).substr(0, 40) + "\" is not a field (expected Key = Value)");
    const std::string key = trim(line.substr(0, eq));
    if (fields_.count(key)) fail(number, "field \"" + key + "\" appears twice");
    fields_[key] = {number, trim(line.substr(eq + 1))};
    if (key == "ElementDataFile") {
      header_end_ = static_cast<std::int64_t>(pos);
      const std::vector<std::string> w = detail::split_words(fields_[key].value);
      if (w.empty() || w.front() != "LIST") return;
      in_list = true;
    }
  }
  if (in_list) return;
  if (text.size() == kMaxHeaderBytes)
    fail(0, "no ElementDataFile field in the first 1 MiB (expected a header ending with it)");
  if (number == 0) fail(0, "not a MetaImage file (empty file)");
  fail(0, "no ElementDataFile field in the header (expected it as the last field)");
}

const Field* Parser::alias(std::initializer_list<const char*> keys) const {
  const Field* found = nullptr;
  const char* first = nullptr;
  for (const char* key : keys) {
    const Field* f = get(key);
    if (!f) continue;
    if (found && f->value != found->value)
      fail(f->line, std::string(key) + " \"" + f->value + "\" disagrees with " + first + " \"" +
                        found->value + "\" (they are the same field)");
    if (!found) found = f, first = key;
  }
  return found;
}

std::vector<double> Parser::numbers(const char* key, const Field& f, std::size_t n) const {
  return detail::finite_numbers(f.value, n, [&](const std::string& what) { fail(f.line, key + what); });
}

std::int64_t Parser::integer(const char* key, const Field& f) const {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(f.value.c_str(), &end, 10);
  if (f.value.empty() || *end != '\0' || errno == ERANGE)
    fail(f.line, std::string(key) + ": \"" + f.value + "\" is not an integer");
  return v;
}

bool Parser::boolean(const char* key, const Field& f) const {
  for (const char* t : {"True", "true", "TRUE", "T", "1"})
    if (f.value == t) return true;
  for (const char* t : {"False", "false", "FALSE", "F", "0"})
    if (f.value == t) return false;
  fail(f.line, std::string(key) + ": \"" + f.value + "\" (expected True or False)");
}

StoredType Parser::element_type(const Field& f) const {
  static const std::map<std::string, StoredType> kTypes = {
      {"MET_UCHAR", StoredType::U8},  {"MET_CHAR", StoredType::I8},
      {"MET_USHORT", StoredType::U16}, {"MET_SHORT", StoredType::I16},
      {"MET_UINT", StoredType::U32},  {"MET_INT", StoredType::I32},
      {"MET_FLOAT", StoredType::F32}, {"MET_DOUBLE", StoredType::F64}};
  const auto it = kTypes.find(f.value);
  if (it == kTypes.end())
    fail(f.line, "ElementType \"" + f.value + "\" is not read (expected MET_UCHAR, MET_CHAR, " +
                     "MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or MET_DOUBLE)");
  return it->second;
}

MetaFile Parser::parse() {
  const std::int64_t size = detail::file_size_of(path_);
  read_lines(size);
  MetaFile out;
  VolumeFileInfo& info = out.info;
  detail::SampleLayout& layout = out.layout;
  for (const char* required : {"NDims", "DimSize", "ElementType"})
    if (!get(required)) fail(0, std::string("missing field \"") + required + "\"");
  if (const Field* f = get("ObjectType"); f && f->value != "Image")
    fail(f->line, "ObjectType \"" + f->value + "\" (expected Image)");
  const Field& ndims = *get("NDims");
  if (integer("NDims", ndims) != 3)
    fail(ndims.line, "NDims " + ndims.value + " (expected 3: dvrdiff reads 3-D scalar volumes)");
  const Field& dim_size = *get("DimSize");
  const std::vector<std::string> sizes = detail::split_words(dim_size.value);
  if (sizes.size() != 3)
    fail(dim_size.line, "DimSize has " + std::to_string(sizes.size()) + " values (expected 3)");
  for (int a = 0; a < 3; ++a) {
    info.dims[a] = integer("DimSize", {dim_size.line, sizes[a]});
    if (info.dims[a] < 1)
      fail(dim_size.line, "DimSize " + sizes[a] + " on axis " + std::to_string(a) + " (expected >= 1)");
  }
  layout.dims = info.dims;
  layout.count = checked_sample_count(info.dims, where_);
  layout.type = element_type(*get("ElementType"));
  if (const Field* f = get("ElementNumberOfChannels"); f && integer("ElementNumberOfChannels", *f) != 1)
    fail(f->line, "ElementNumberOfChannels " + f->value + " (expected 1: dvrdiff reads scalar volumes)");
  if (const Field* f = get("BinaryData"); f && !boolean("BinaryData", *f))
    fail(f->line, "BinaryData False: ASCII samples are not read (expected True)");
  if (const Field* f = alias({"BinaryDataByteOrderMSB", "ElementByteOrderMSB"}))
    layout.endian = boolean("BinaryDataByteOrderMSB", *f) ? Endian::Big : Endian::Little;
  const Field* compressed = get("CompressedData");
  layout.gzip = compressed && boolean("CompressedData", *compressed);
  layout.codec = "zlib";

  if (const Field* f = alias({"ElementSpacing", "ElementSize"})) {
    const std::vector<double> s = numbers("ElementSpacing", *f, 3);
    for (int a = 0; a < 3; ++a) {
      if (!(s[a] > 0))
        fail(f->line, "spacing " + detail::format_number(s[a]) + " on axis " + std::to_string(a) +
                          " (expected a finite value > 0)");
      info.spacing[a] = s[a];
    }
  }
  if (const Field* f = alias({"Offset", "Origin", "Position"})) {
    const std::vector<double> o = numbers("Offset", *f, 3);
    for (int a = 0; a < 3; ++a) info.origin[a] = o[a];
  }
  if (const Field* f = alias({"TransformMatrix", "Rotation", "Orientation"})) {
    const std::vector<double> m = numbers("TransformMatrix", *f, 9);
    for (int i = 0; i < 9; ++i)
      if (m[i] != (i % 4 == 0 ? 1.0 : 0.0)) {
        info.notes.push_back("the TransformMatrix is not the identity (a rotation or a flip): "
                             "the grid is placed axis-aligned at its Offset, the rotation ignored");
        break;
      }
  }
  std::int64_t header_size = 0;
  if (const Field* f = get("HeaderSize")) {
    header_size = integer("HeaderSize", *f);
    if (header_size < -1) fail(f->line, "HeaderSize " + f->value + " (expected >= -1)");
    if (header_size != 0 && layout.gzip)
      fail(f->line, "HeaderSize " + f->value + " with CompressedData (expected 0)");
  }

  const Field& file = *get("ElementDataFile");
  const std::vector<std::string> w = detail::split_words(file.value);
  const std::filesystem::path folder = path_.parent_path();
  if (w.empty()) fail(file.line, "ElementDataFile names no file (expected LOCAL, a file or LIST)");
  const bool local = file.value == "LOCAL" || file.value == "Local" || file.value == "local";
  if (local) {
    layout.sources.push_back({path_, header_end_, 0, header_size});
  } else if (w.front() == "LIST") {
    std::int64_t subdim = 2;
    if (w.size() == 2 && w[1].size() == 2 && w[1][1] == 'D' && w[1][0] >= '1' && w[1][0] <= '3')
      subdim = w[1][0] - '0';
    else if (w.size() != 1)
      fail(file.line, "ElementDataFile \"" + file.value + "\" (expected LIST, LIST 2D or LIST 3D)");
    if (layout.gzip) fail(file.line, "ElementDataFile LIST with CompressedData (expected one file)");
    std::int64_t per_file = 1;
    for (int a = 0; a < subdim; ++a) per_file *= info.dims[a];
    if (static_cast<std::int64_t>(list_.size()) * per_file != layout.count)
      fail(file.line, "ElementDataFile LIST names " + std::to_string(list_.size()) +
                          " files, expected " + std::to_string(layout.count / per_file));
    for (const std::string& name : list_) layout.sources.push_back({folder / name, 0, 0, header_size});
  } else {
    if (file.value.find('%') != std::string::npos)
      fail(file.line, "ElementDataFile \"" + file.value +
                          "\": numbered file patterns are not read (expected LOCAL, a file or LIST)");
    const std::filesystem::path data = file.value;
    layout.sources.push_back({data.is_absolute() ? data : folder / data, 0, 0, header_size});
  }
  if (const Field* f = get("CompressedDataSize"); f && layout.gzip) {
    const std::int64_t stated = integer("CompressedDataSize", *f);
    const auto& source = layout.sources.front();
    const std::int64_t available = detail::file_size_of(source.path) - source.start;
    if (stated != available)
      fail(f->line, "CompressedDataSize " + f->value + " but " + source.path.filename().string() +
                        " holds " + std::to_string(available) + " bytes of data");
  }
  layout.spacing = info.spacing;
  layout.origin = info.origin;
  info.path = path_;
  info.format = VolumeFormat::MetaImage;
  info.detached = !local;
  info.variant = info.detached ? "MetaImage, detached header" : "MetaImage, attached header";
  info.type = detail::volume_type(layout.type);
  if (detail::stored_type(info.type) != layout.type) info.file_type = detail::stored_type_name(layout.type);
  info.endian = layout.endian;
  info.encoding = layout.gzip ? "zlib" : "raw";
  // Bytes before the samples; a HeaderSize near 2^63 must not overflow the sum.
  const std::int64_t skip = std::max<std::int64_t>(header_size, 0);
  info.header_bytes = info.detached ? header_size
                      : skip > std::numeric_limits<std::int64_t>::max() - header_end_
                          ? std::numeric_limits<std::int64_t>::max()
                          : header_end_ + skip;
  for (const auto& s : layout.sources) info.data_files.push_back(s.path);
  return out;
}

}  // namespace

VolumeFileInfo inspect_metaimage(const FileParams& params) { return Parser(params).parse().info; }

Volume read_metaimage(const FileParams& params) {
  const MetaFile file = Parser(params).parse();
  Samples values = detail::load_samples(file.layout, params.allow_nonfinite);
  return detail::finish_volume(file.layout, std::move(values), params);
}

}  // namespace dvrdiff::data
