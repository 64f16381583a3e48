#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data::detail {

std::string bytes_text(std::int64_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

void throw_truncated(const std::filesystem::path& path, std::int64_t expected,
                     std::int64_t found, const char* note) {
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

namespace {

// Opens a raw source of `expected` bytes and returns where its samples start, after checking
// that the file holds exactly that many there.
std::int64_t open_raw_source(const DataSource& source, std::int64_t expected, std::ifstream& in) {
  const std::int64_t size = file_size_of(source.path);
  in = open_input(source.path);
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
  return offset;
}

std::string read_raw_source(const DataSource& source, std::int64_t expected) {
  std::ifstream in;
  const std::int64_t offset = open_raw_source(source, expected, in);
  std::string bytes(static_cast<std::size_t>(expected), '\0');
  in.seekg(offset);
  in.read(bytes.data(), static_cast<std::streamsize>(expected));
  if (in.gcount() != expected) throw_truncated(source.path, expected, in.gcount());
  return bytes;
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

std::size_t stored_type_size(StoredType type) noexcept {
  switch (type) {
    case StoredType::U8:
    case StoredType::I8: return 1;
    case StoredType::U16:
    case StoredType::I16: return 2;
    case StoredType::U32:
    case StoredType::I32:
    case StoredType::F32: return 4;
    case StoredType::F64: return 8;
  }
  return 1;
}

const char* stored_type_name(StoredType type) noexcept {
  switch (type) {
    case StoredType::U8: return "uint8";
    case StoredType::I8: return "int8";
    case StoredType::U16: return "uint16";
    case StoredType::I16: return "int16";
    case StoredType::U32: return "uint32";
    case StoredType::I32: return "int32";
    case StoredType::F32: return "float32";
    case StoredType::F64: return "float64";
  }
  return "?";
}

StoredType stored_type(ScalarType type) noexcept {
  switch (type) {
    case ScalarType::U8: return StoredType::U8;
    case ScalarType::U16: return StoredType::U16;
    case ScalarType::I16: return StoredType::I16;
    case ScalarType::F32: return StoredType::F32;
  }
  return StoredType::U8;
}

ScalarType volume_type(StoredType type) noexcept {
  switch (type) {
    case StoredType::U8: return ScalarType::U8;
    case StoredType::I8:
    case StoredType::I16: return ScalarType::I16;
    case StoredType::U16: return ScalarType::U16;
    default: return ScalarType::F32;
  }
}

std::vector<float> decode_samples(const std::string& bytes, StoredType type, Endian endian,
                                  const Dims& dims, bool allow_nonfinite, const std::string& what,
                                  Scaling scaling) {
  const std::size_t size = stored_type_size(type);
  const std::size_t count = bytes.size() / size;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool big = endian == Endian::Big;
  auto word = [&](std::size_t n) {  // sample n's bytes as an unsigned integer
    const unsigned char* b = p + size * n;
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < size; ++i) w = w << 8 | b[big ? i : size - 1 - i];
    return w;
  };
  auto position = [&](std::size_t n) {
    const auto k = static_cast<std::int64_t>(n);
    return "sample " + std::to_string(k) + " at (" + std::to_string(k % dims[0]) + "," +
           std::to_string(k / dims[0] % dims[1]) + "," + std::to_string(k / dims[0] / dims[1]) +
           ")";
  };
  std::vector<float> values(count);
  std::size_t beyond = count;  // the first sample beyond the float32 range
  double beyond_value = 0;
  const bool direct = !scaling.applies() && (type == StoredType::U8 || type == StoredType::U16 ||
                                             type == StoredType::I16 || type == StoredType::F32);
  for (std::size_t n = 0; n < count; ++n) {
    const std::uint64_t w = word(n);
    if (direct) {  // exact, and float32 bit patterns (NaN payloads too) are kept
      switch (type) {
        case StoredType::U16: values[n] = static_cast<float>(w); break;
        case StoredType::I16: values[n] = static_cast<std::int16_t>(w); break;
        case StoredType::F32: values[n] = std::bit_cast<float>(static_cast<std::uint32_t>(w)); break;
        default: values[n] = static_cast<float>(w); break;
      }
      continue;
    }
    double x = 0;
    switch (type) {
      case StoredType::U8:
      case StoredType::U16:
      case StoredType::U32: x = static_cast<double>(w); break;
      case StoredType::I8: x = static_cast<std::int8_t>(w); break;
      case StoredType::I16: x = static_cast<std::int16_t>(w); break;
      case StoredType::I32: x = static_cast<std::int32_t>(static_cast<std::uint32_t>(w)); break;
      case StoredType::F32: x = std::bit_cast<float>(static_cast<std::uint32_t>(w)); break;
      case StoredType::F64: x = std::bit_cast<double>(w); break;
    }
    const bool finite = std::isfinite(x);
    if (scaling.applies()) x = x * scaling.slope + scaling.intercept;
    if (finite && !(std::fabs(x) <= std::numeric_limits<float>::max())) {
      if (beyond == count) beyond = n, beyond_value = x;
      x = 0;
    }
    values[n] = static_cast<float>(x);
  }
  if (beyond < count)
    throw_input_error(what + ": " + position(beyond) + " is " + format_number(beyond_value) +
                      (scaling.applies() ? " after scaling" : "") +
                      ", beyond the float32 range (expected a magnitude of at most " +
                      format_number(std::numeric_limits<float>::max()) + ")");
  if ((type == StoredType::F32 || type == StoredType::F64) && !allow_nonfinite) {
    for (std::size_t n = 0; n < count; ++n) {
      if (std::isfinite(values[n])) continue;
      throw_input_error(what + ": " + position(n) + " is " + nonfinite_name(values[n]) +
                        " (pass allow_nonfinite to accept non-finite samples)");
    }
  }
  return values;
}

std::string read_whole_file(const std::filesystem::path& path, std::int64_t limit) {
  const std::int64_t size = file_size_of(path);
  if (size > limit)
    throw_input_error(path.string() + ": " + bytes_text(size) + " (expected at most " +
                      bytes_text(limit) + ")");
  std::ifstream in = open_input(path);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

Samples decode_stored(const std::string& bytes, StoredType type, Endian endian, const Dims& dims,
                      bool allow_nonfinite, const std::string& what, Scaling scaling) {
  if (scaling.applies() || !(type == StoredType::U8 || type == StoredType::I8 || type == StoredType::U16 ||
                             type == StoredType::I16))
    return decode_samples(bytes, type, endian, dims, allow_nonfinite, what, scaling);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (type == StoredType::U8) return std::vector<std::uint8_t>(p, p + bytes.size());
  if (type == StoredType::I8) {
    std::vector<std::int16_t> v(bytes.size());
    for (std::size_t n = 0; n < v.size(); ++n) v[n] = static_cast<std::int8_t>(p[n]);
    return v;
  }
  const bool big = endian == Endian::Big;
  auto word = [&](std::size_t n) {
    const unsigned char* b = p + 2 * n;
    return static_cast<std::uint16_t>(big ? (b[0] << 8 | b[1]) : (b[1] << 8 | b[0]));
  };
  const std::size_t count = bytes.size() / 2;
  if (type == StoredType::U16) {
    std::vector<std::uint16_t> v(count);
    for (std::size_t n = 0; n < count; ++n) v[n] = word(n);
    return v;
  }
  std::vector<std::int16_t> v(count);
  for (std::size_t n = 0; n < count; ++n) v[n] = static_cast<std::int16_t>(word(n));
  return v;
}

namespace {

// The bytes of the grid points [lo, hi) of a volume of `dims` whose samples (`size` bytes
// each, `total` in all) are one raw-encoded source: the file's size is checked as a whole
// read checks it, then each row of the box is read where it lies.
std::string read_raw_box(const DataSource& source, std::int64_t total, const Dims& dims, const Dims& lo,
                         const Dims& hi, std::int64_t size) {
  std::ifstream in;
  const std::int64_t offset = open_raw_source(source, total, in);
  const std::int64_t row = (hi[0] - lo[0]) * size;
  std::string bytes(static_cast<std::size_t>(row * (hi[1] - lo[1]) * (hi[2] - lo[2])), '\0');
  // Rows that follow each other in the file (whole rows, or whole slices) are read at once.
  std::int64_t run_start = -1, run_bytes = 0;
  std::size_t at = 0;
  auto flush = [&] {
    if (run_bytes == 0) return;
    in.seekg(run_start);
    in.read(bytes.data() + at, static_cast<std::streamsize>(run_bytes));
    if (in.gcount() != run_bytes) throw_truncated(source.path, total, in.gcount());
    at += std::size_t(run_bytes);
    run_bytes = 0;
  };
  for (std::int64_t k = lo[2]; k < hi[2]; ++k)
    for (std::int64_t j = lo[1]; j < hi[1]; ++j) {
      const std::int64_t where = offset + ((k * dims[1] + j) * dims[0] + lo[0]) * size;
      if (run_bytes > 0 && where != run_start + run_bytes) flush();
      if (run_bytes == 0) run_start = where;
      run_bytes += row;
    }
  flush();
  return bytes;
}

// The grid points [lo, hi) of all the samples' bytes.
std::string cut_bytes(const std::string& all, const Dims& dims, const Dims& lo, const Dims& hi, std::int64_t size) {
  const std::int64_t row = (hi[0] - lo[0]) * size;
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(row * (hi[1] - lo[1]) * (hi[2] - lo[2])));
  for (std::int64_t k = lo[2]; k < hi[2]; ++k)
    for (std::int64_t j = lo[1]; j < hi[1]; ++j)
      bytes.append(all, static_cast<std::size_t>(((k * dims[1] + j) * dims[0] + lo[0]) * size),
                   static_cast<std::size_t>(row));
  return bytes;
}

}  // namespace

Samples load_samples(const SampleLayout& layout, bool allow_nonfinite) {
  const std::int64_t total =
      layout.count * static_cast<std::int64_t>(stored_type_size(layout.type));
  const auto n = static_cast<std::int64_t>(layout.sources.size());
  if (ReadBox* box = layout.box) {
    Dims d{};
    for (int a = 0; a < 3; ++a) {
      if (!(0 <= box->lo[a] && box->lo[a] < box->hi[a] && box->hi[a] <= layout.dims[a]))
        throw_input_error(layout.sources.front().path.string() + ": grid points " + std::to_string(box->lo[a]) +
                          " to " + std::to_string(box->hi[a]) + " on axis " + std::to_string(a) +
                          " asked for (expected a range inside its " + std::to_string(layout.dims[a]) + ")");
      d[a] = box->hi[a] - box->lo[a];
    }
    const auto size = static_cast<std::int64_t>(stored_type_size(layout.type));
    std::string bytes;
    if (n == 1 && !layout.gzip) {
      bytes = read_raw_box(layout.sources.front(), total, layout.dims, box->lo, box->hi, size);
      box->bytes_read = bytes.size();
    } else {
      SampleLayout whole = layout;
      whole.box = nullptr;
      std::string all;
      for (const DataSource& source : layout.sources)
        all += layout.gzip ? read_gzip_source(source, total / n, layout.codec) : read_raw_source(source, total / n);
      bytes = cut_bytes(all, layout.dims, box->lo, box->hi, size);
      box->bytes_read = all.size();
      box->whole_file = true;
    }
    return decode_stored(bytes, layout.type, layout.endian, d, allow_nonfinite, layout.sources.front().path.string(),
                         layout.scaling);
  }
  DVRDIFF_DCHECK(n > 0 && total % n == 0);
  const std::int64_t share = total / n;
  std::string bytes;
  for (const DataSource& source : layout.sources) {
    std::string part =
        layout.gzip ? read_gzip_source(source, share, layout.codec) : read_raw_source(source, share);
    if (n == 1)
      bytes = std::move(part);
    else
      bytes += part;
  }
  const std::string what = n == 1 ? layout.sources.front().path.string()
                                  : layout.sources.front().path.string() + " (and " +
                                        std::to_string(n - 1) + " more data files)";
  return decode_stored(bytes, layout.type, layout.endian, layout.dims, allow_nonfinite, what, layout.scaling);
}

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t b = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > b) out.emplace_back(text.substr(b, i - b));
  }
  return out;
}

std::vector<double> finite_numbers(std::string_view text, std::size_t n,
                                   const std::function<void(const std::string&)>& fail) {
  const std::vector<std::string> w = split_words(text);
  if (w.size() != n) fail(" has " + std::to_string(w.size()) + " values (expected " + std::to_string(n) + ")");
  std::vector<double> out;
  for (const std::string& s : w) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v)) fail(": \"" + s + "\" is not a finite number");
    out.push_back(v);
  }
  return out;
}

Volume finish_volume(const SampleLayout& layout, Samples values, const FileParams& params) {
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
  const ScalarType source_type =
      layout.scaling.applies() ? ScalarType::F32 : volume_type(layout.type);
  if (const ReadBox* box = layout.box) {  // the box's grid points, in the same world place
    Dims d{};
    for (int a = 0; a < 3; ++a) {
      d[a] = box->hi[a] - box->lo[a];
      origin[a] += spacing[a] * double(box->lo[a]);
    }
    return Volume(d, std::move(values), spacing, origin, source_type);
  }
  return Volume(layout.dims, std::move(values), spacing, origin, source_type);
}

}  // namespace dvrdiff::data::detail
