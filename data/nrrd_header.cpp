// Parsing of NRRD headers (read_nrrd_header). The field names and type spellings follow
// Teem's nrrd/enumsNrrd.c; fields dvrdiff has no use for are accepted and ignored.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string_view>

#include "base/error.hpp"
#include "data/nrrd.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {
namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 24;

struct Field {
  int line = 0;
  std::string value;
  std::string spelled;  // the field name as written
};

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::string squeeze(std::string_view s) {  // "byte skip" -> "byteskip": Teem accepts both
  std::string out;
  for (char c : s)
    if (c != ' ' && c != '\t') out += c;
  return out;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) break;
    const std::size_t b = i;
    if (s[i] == '(') {
      while (i < s.size() && s[i] != ')') ++i;
      if (i < s.size()) ++i;
    } else {
      while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    }
    out.push_back(s.substr(b, i - b));
  }
  return out;
}

class HeaderParser {
 public:
  explicit HeaderParser(const std::filesystem::path& path) : path_(path) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    if (line > 0)
      throw_input_error(path_.string() + ": line " + std::to_string(line) + ": " + message);
    throw_input_error(path_.string() + ": " + message);
  }

  double number(const Field& f, const std::string& text) const {
    if (text == "nan" || text == "NaN" || text == "NAN") return NAN;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') fail(f.line, "\"" + text + "\" is not a number");
    return v;
  }

  std::int64_t integer(const Field& f, const std::string& text) const {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
      fail(f.line, "\"" + text + "\" is not an integer");
    return v;
  }

  std::vector<std::string> per_axis(const std::string& name) const {
    const Field& f = fields_.at(name);
    std::vector<std::string> w = words(f.value);
    if (w.size() != 3)
      fail(f.line, name + " has " + std::to_string(w.size()) + " values but dimension is 3");
    return w;
  }

  std::array<double, 3> vector3(const Field& f, const std::string& text) const {
    if (text.size() < 2 || text.front() != '(' || text.back() != ')')
      fail(f.line, "\"" + text + "\" is not a vector like (1,0,0)");
    std::array<double, 3> v{};
    std::string inner = text.substr(1, text.size() - 2);
    std::size_t pos = 0;
    for (int c = 0; c < 3; ++c) {
      const std::size_t comma = inner.find(',', pos);
      if ((c < 2) != (comma != std::string::npos))
        fail(f.line, "\"" + text + "\" is not a 3-vector");
      v[c] = number(f, trim(inner.substr(pos, comma - pos)));
      pos = comma + 1;
    }
    return v;
  }

  void read_lines(NrrdHeader& h);
  void resolve(NrrdHeader& h) const;

 private:
  std::filesystem::path path_;
  std::map<std::string, Field> fields_;
  std::vector<std::string> list_files_;
  int list_line_ = 0;
};

void HeaderParser::read_lines(NrrdHeader& h) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) fail(0, "cannot open for reading");
  std::string line;
  std::int64_t offset = 0;
  int number = 0;
  bool blank = false, in_list = false;
  while (std::getline(in, line)) {
    ++number;
    offset += static_cast<std::int64_t>(line.size()) + (in.eof() ? 0 : 1);
    if (static_cast<std::size_t>(offset) > kMaxHeaderBytes)
      fail(number, "header longer than 16 MiB without a blank line ending it");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '9')
        fail(1, "not a NRRD file (the first line is not NRRD0001..NRRD0005)");
      h.version = line[7] - '0';
      if (h.version > 5)
        fail(1, "unsupported NRRD version " + line + " (expected NRRD0001..NRRD0005)");
      continue;
    }
    if (line.empty()) {
      blank = true;
      break;
    }
    if (in_list) {
      list_files_.push_back(trim(line));
      continue;
    }
    if (line[0] == '#') continue;
    const auto kv = line.find(":=");
    const auto sep = line.find(": ");
    if (kv != std::string::npos && (sep == std::string::npos || kv < sep)) continue;
    if (sep == std::string::npos) fail(number, "\"" + line + "\" is not a field (\"name: value\")");
    const std::string name = squeeze(line.substr(0, sep));
    const std::string value = trim(line.substr(sep + 2));
    if (fields_.count(name)) fail(number, "field \"" + line.substr(0, sep) + "\" appears twice");
    fields_[name] = {number, value, line.substr(0, sep)};
    if (name == "datafile" && (value == "LIST" || value.rfind("LIST ", 0) == 0)) {
      in_list = true;
      list_line_ = number;
    }
  }
  if (number == 0) fail(0, "not a NRRD file (empty file)");
  h.data_start = offset;
  if (!blank && !fields_.count("datafile"))
    fail(0, "no data: the header has no blank line before the data and no data file field");
}

ScalarType parse_type(const HeaderParser& p, const Field& f) {
  // clang-format off
  static const std::map<std::string, ScalarType> kTypes = {
      {"uchar", ScalarType::U8}, {"unsigned char", ScalarType::U8}, {"uint8", ScalarType::U8},
      {"uint8_t", ScalarType::U8},
      {"ushort", ScalarType::U16}, {"unsigned short", ScalarType::U16},
      {"unsigned short int", ScalarType::U16}, {"uint16", ScalarType::U16},
      {"uint16_t", ScalarType::U16},
      {"short", ScalarType::I16}, {"short int", ScalarType::I16},
      {"signed short", ScalarType::I16}, {"signed short int", ScalarType::I16},
      {"int16", ScalarType::I16}, {"int16_t", ScalarType::I16},
      {"float", ScalarType::F32}};
  // clang-format on
  const auto it = kTypes.find(f.value);
  if (it == kTypes.end())
    p.fail(f.line, "unknown type \"" + f.value +
                       "\" (expected uchar, ushort, short or float, or a Teem alias of them)");
  return it->second;
}

// Field names with spaces removed ("byte skip" and "byteskip" are the same field).
// clang-format off
const std::set<std::string_view> kKnownFields = {
    // read
    "type", "dimension", "sizes", "spacings", "spacedirections", "spaceorigin", "axismins",
    "encoding", "endian", "datafile", "lineskip", "byteskip", "space", "spacedimension",
    // accepted and ignored
    "content", "kinds", "labels", "units", "centers", "centerings", "thicknesses", "axismaxs",
    "min", "max", "oldmin", "oldmax", "measurementframe", "spaceunits", "sampleunits",
    "blocksize", "number"};
// clang-format on

void HeaderParser::resolve(NrrdHeader& h) const {
  for (const auto& [name, f] : fields_)
    if (!kKnownFields.count(name)) fail(f.line, "unknown field \"" + f.spelled + "\"");
  for (const char* required : {"type", "dimension", "sizes", "encoding"})
    if (!fields_.count(required)) fail(0, std::string("missing field \"") + required + "\"");
  const auto get = [&](const char* name) -> const Field* {
    const auto it = fields_.find(name);
    return it == fields_.end() ? nullptr : &it->second;
  };

  h.type = parse_type(*this, *get("type"));
  const Field& dim = *get("dimension");
  if (integer(dim, dim.value) != 3)
    fail(dim.line, "dimension " + dim.value + " (expected 3: dvrdiff reads 3-D scalar volumes)");
  const std::vector<std::string> sizes = per_axis("sizes");
  for (int a = 0; a < 3; ++a) {
    h.dims[a] = integer(*get("sizes"), sizes[a]);
    if (h.dims[a] < 1)
      fail(get("sizes")->line,
           "size " + sizes[a] + " on axis " + std::to_string(a) + " (expected >= 1)");
  }

  const Field& enc = *get("encoding");
  if (enc.value == "raw")
    h.encoding = NrrdEncoding::Raw;
  else if (enc.value == "gzip" || enc.value == "gz")
    h.encoding = NrrdEncoding::Gzip;
  else
    fail(enc.line, "unknown encoding \"" + enc.value + "\" (expected raw, gzip)");

  if (const Field* f = get("endian")) {
    if (f->value == "little")
      h.endian = Endian::Little;
    else if (f->value == "big")
      h.endian = Endian::Big;
    else
      fail(f->line, "unknown endian \"" + f->value + "\" (expected little, big)");
  } else if (scalar_type_size(h.type) > 1) {
    fail(0, "missing field \"endian\" (required for " +
                std::string(enum_name<ScalarType>(kScalarTypes, h.type)) + " data)");
  }

  if (const Field* f = get("spacedimension"); f && integer(*f, f->value) != 3)
    fail(f->line, "space dimension " + f->value + " (expected 3)");
  const Field* spacings = get("spacings");
  const Field* directions = get("spacedirections");
  if (spacings && directions)
    fail(directions->line, "both spacings and space directions are given (expected one)");
  if (spacings) {
    const std::vector<std::string> w = per_axis("spacings");
    for (int a = 0; a < 3; ++a) {
      const double s = number(*spacings, w[a]);
      if (std::isnan(s)) continue;  // unknown spacing: keep 1
      if (!(std::isfinite(s) && s > 0))
        fail(spacings->line, "spacing " + w[a] + " on axis " + std::to_string(a) +
                                 " (expected a finite value > 0)");
      h.spacing[a] = s;
    }
  }
  if (directions) {
    const std::vector<std::string> w = per_axis("spacedirections");
    for (int a = 0; a < 3; ++a) {
      if (w[a] == "none")
        fail(directions->line, "axis " + std::to_string(a) + " has no space direction");
      const std::array<double, 3> v = vector3(*directions, w[a]);
      for (int c = 0; c < 3; ++c)
        if (c != a && v[c] != 0)
          fail(directions->line,
               "space direction " + w[a] + " of axis " + std::to_string(a) +
                   " is not along the axis (dvrdiff reads axis-aligned grids only)");
      if (!(std::isfinite(v[a]) && v[a] > 0))
        fail(directions->line, "space direction " + w[a] + " of axis " + std::to_string(a) +
                                   " has spacing " + detail::format_number(v[a]) +
                                   " (expected a finite value > 0)");
      h.spacing[a] = v[a];
    }
  }
  if (const Field* f = get("spaceorigin")) {
    h.origin = vector3(*f, f->value);
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(h.origin[a])) fail(f->line, "space origin is not finite");
  } else if (const Field* m = get("axismins")) {
    const std::vector<std::string> w = per_axis("axismins");
    for (int a = 0; a < 3; ++a) {
      const double v = number(*m, w[a]);
      if (std::isinf(v)) fail(m->line, "axis min " + w[a] + " is not finite");
      h.origin[a] = std::isnan(v) ? 0.0 : v;
    }
  }

  if (const Field* f = get("lineskip")) {
    h.line_skip = integer(*f, f->value);
    if (h.line_skip < 0) fail(f->line, "line skip " + f->value + " (expected >= 0)");
  }
  if (const Field* f = get("byteskip")) {
    h.byte_skip = integer(*f, f->value);
    if (h.byte_skip < -1) fail(f->line, "byte skip " + f->value + " (expected >= -1)");
    if (h.byte_skip == -1 && h.encoding != NrrdEncoding::Raw)
      fail(f->line, "byte skip -1 is allowed only with raw encoding");
  }

  const std::int64_t count = checked_sample_count(h.dims, path_.string());
  const std::filesystem::path folder = path_.parent_path();
  const Field* file = get("datafile");
  if (!file) {
    h.data_files = {path_};
    return;
  }
  h.detached = true;
  h.data_start = 0;
  const std::vector<std::string> w = words(file->value);
  if (w.empty()) fail(file->line, "data file: names no file (expected a file name or LIST)");
  if (w.front() == "LIST") {
    std::int64_t subdim = 2;
    if (w.size() > 2) fail(file->line, "data file: LIST takes at most one subdimension");
    if (w.size() == 2) subdim = integer(*file, w[1]);
    if (subdim < 1 || subdim > 3)
      fail(file->line, "data file: LIST subdimension " + w[1] + " (expected 1..3)");
    std::int64_t per_file = 1;
    for (int a = 0; a < subdim; ++a) per_file *= h.dims[a];
    if (list_files_.empty()) fail(list_line_, "data file: LIST names no files");
    if (per_file * static_cast<std::int64_t>(list_files_.size()) != count)
      fail(list_line_, "data file: LIST names " + std::to_string(list_files_.size()) +
                           " files, expected " + std::to_string(count / per_file));
    for (const std::string& name : list_files_) h.data_files.push_back(folder / name);
    return;
  }
  if (file->value.find('%') != std::string::npos)
    fail(file->line,
         "data file \"" + file->value + "\": printf-style file lists are not supported (use LIST)");
  std::filesystem::path data = file->value;
  h.data_files = {data.is_absolute() ? data : folder / data};
}

}  // namespace

NrrdHeader read_nrrd_header(const std::filesystem::path& path) {
  detail::file_size_of(path);  // a clear error for a missing file
  NrrdHeader header;
  header.header_path = path;
  HeaderParser parser(path);
  parser.read_lines(header);
  parser.resolve(header);
  return header;
}

}  // namespace dvrdiff::data
