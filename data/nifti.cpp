// NIfTI-1 (348-byte header) and NIfTI-2 (540-byte header) reading. Field offsets are those
// of nifti1.h and nifti2.h; the byte order is the one in which sizeof_hdr reads 348 or 540.
#include "data/nifti.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {
namespace {

using detail::StoredType;

// Where each field sits in the two headers.
struct Layout {
  int version;
  std::size_t header_bytes, dim, datatype, bitpix, pixdim, vox_offset, scl_slope, scl_inter;
  std::size_t qform_code, sform_code, quatern_b, qoffset, srow;
  std::size_t int_size, real_size;  // bytes of dim[] entries / of real-valued fields
};
constexpr Layout kNifti1{1, 348, 40, 70, 72, 76, 108, 112, 116, 252, 254, 256, 268, 280, 2, 4};
constexpr Layout kNifti2{2, 540, 16, 12, 14, 104, 168, 176, 184, 344, 348, 352, 376, 400, 8, 8};

struct NiftiType {
  int code;
  const char* name;
  std::optional<StoredType> stored;  // empty: not read
};
// nifti1.h's DT_* codes.
constexpr NiftiType kTypes[] = {
    {1, "binary", {}},           {2, "uint8", StoredType::U8},      {4, "int16", StoredType::I16},
    {8, "int32", StoredType::I32}, {16, "float32", StoredType::F32}, {32, "complex64", {}},
    {64, "float64", StoredType::F64}, {128, "RGB24", {}},            {256, "int8", StoredType::I8},
    {512, "uint16", StoredType::U16}, {768, "uint32", StoredType::U32}, {1024, "int64", {}},
    {1280, "uint64", {}},        {1536, "float128", {}},            {1792, "complex128", {}},
    {2048, "complex256", {}},    {2304, "RGBA32", {}},
};
constexpr const char* kReadTypes = "uint8, int8, uint16, int16, uint32, int32, float32 or float64";

// The header's bytes, read in the file's byte order.
class Fields {
 public:
  Fields(const std::string& bytes, bool big) : bytes_(bytes), big_(big) {}
  std::uint64_t word(std::size_t offset, std::size_t size) const {
    std::uint64_t w = 0;
    const auto* b = reinterpret_cast<const unsigned char*>(bytes_.data()) + offset;
    for (std::size_t i = 0; i < size; ++i) w = w << 8 | b[big_ ? i : size - 1 - i];
    return w;
  }
  std::int64_t integer(std::size_t offset, std::size_t size) const {
    const std::uint64_t w = word(offset, size);
    if (size == 2) return static_cast<std::int16_t>(w);
    if (size == 4) return static_cast<std::int32_t>(w);
    return static_cast<std::int64_t>(w);
  }
  double real(std::size_t offset, std::size_t size) const {
    if (size == 4) return std::bit_cast<float>(static_cast<std::uint32_t>(word(offset, 4)));
    return std::bit_cast<double>(word(offset, 8));
  }

 private:
  const std::string& bytes_;
  bool big_;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The first bytes of a file, inflated when it starts with the gzip magic.
std::string header_bytes(const std::filesystem::path& path, bool& gzip) {
  detail::file_size_of(path);
  std::ifstream in = detail::open_input(path);
  std::string head(544, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  gzip = head.size() >= 2 && head[0] == '\x1f' && head[1] == '\x8b';
  return gzip ? detail::inflate_prefix(path, 544) : head;
}

struct NiftiFile {
  VolumeFileInfo info;
  detail::SampleLayout layout;
};

class Parser {
 public:
  explicit Parser(const FileParams& params) : params_(params), where_(params.path) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw_input_error(where_ + ": " + message);
  }

  NiftiFile parse();

 private:
  void find_files(std::filesystem::path& header, std::filesystem::path& data) const;
  void read_dims(const Fields& f, const Layout& l, NiftiFile& out) const;
  void read_type(const Fields& f, const Layout& l, NiftiFile& out) const;
  void read_placement(const Fields& f, const Layout& l, NiftiFile& out) const;

  const FileParams& params_;
  std::string where_;
};

// A pair is named by either file: x.hdr holds the header, x.img the samples.
void Parser::find_files(std::filesystem::path& header, std::filesystem::path& data) const {
  const std::filesystem::path path = params_.path;
  const std::string name = lower(path.filename().string());
  header = data = path;
  if (ends_with(name, ".img")) header.replace_extension(".hdr");
  if (ends_with(name, ".hdr")) data.replace_extension(".img");
}

void Parser::read_dims(const Fields& f, const Layout& l, NiftiFile& out) const {
  const std::int64_t rank = f.integer(l.dim, l.int_size);
  if (rank < 1 || rank > 7)
    fail("dim[0] is " + std::to_string(rank) + " (expected 1 to 7 dimensions)");
  if (rank < 3)
    fail("dim[0] is " + std::to_string(rank) + ": a " + std::to_string(rank) +
         "-D image (expected 3: dvrdiff reads 3-D scalar volumes)");
  for (int a = 4; a <= rank; ++a) {
    const std::int64_t n = f.integer(l.dim + l.int_size * a, l.int_size);
    if (n != 1)
      fail("dim[" + std::to_string(a) + "] is " + std::to_string(n) + " in a " +
           std::to_string(rank) + "-D image (expected a 3-D volume: dim[0] 3, or more with " +
           "every further dim 1)");
  }
  for (int a = 0; a < 3; ++a) {
    out.info.dims[a] = f.integer(l.dim + l.int_size * (a + 1), l.int_size);
    if (out.info.dims[a] < 1)
      fail("dim[" + std::to_string(a + 1) + "] is " + std::to_string(out.info.dims[a]) +
           " (expected >= 1)");
  }
  out.layout.dims = out.info.dims;
  out.layout.count = checked_sample_count(out.info.dims, where_);
}

void Parser::read_type(const Fields& f, const Layout& l, NiftiFile& out) const {
  const std::int64_t code = f.integer(l.datatype, 2);
  const NiftiType* type = nullptr;
  for (const NiftiType& t : kTypes)
    if (t.code == code) type = &t;
  if (!type) fail("unknown datatype " + std::to_string(code) + " (expected " + kReadTypes + ")");
  if (!type->stored)
    fail("datatype " + std::to_string(code) + " (" + type->name + ") is not read (expected " +
         kReadTypes + ")");
  const StoredType stored = *type->stored;
  const std::int64_t bitpix = f.integer(l.bitpix, 2);
  const auto bits = static_cast<std::int64_t>(8 * detail::stored_type_size(stored));
  if (bitpix != bits)
    fail("bitpix " + std::to_string(bitpix) + " does not match datatype " + std::to_string(code) +
         " (" + type->name + ": expected " + std::to_string(bits) + ")");
  out.layout.type = stored;
  // nibabel writes NaN for "no scaling"; a finite slope of 0 means none as well.
  const double slope = f.real(l.scl_slope, l.real_size);
  const double inter = f.real(l.scl_inter, l.real_size);
  if (std::isfinite(slope) && slope != 0) {
    out.layout.scaling = {slope, std::isfinite(inter) ? inter : 0.0};
    if (out.layout.scaling.applies())
      out.info.scaling = std::array<double, 2>{slope, out.layout.scaling.intercept};
  }
  out.info.type = out.layout.scaling.applies() ? ScalarType::F32 : detail::volume_type(stored);
  if (detail::stored_type(out.info.type) != stored) out.info.file_type = type->name;
}

// Spacing from pixdim; origin from the sform (when sform_code > 0), else the qform
// (qform_code > 0), else 0. A transform that is not axis-aligned is noted and its rotation
// ignored: the grid stays origin + spacing * index.
void Parser::read_placement(const Fields& f, const Layout& l, NiftiFile& out) const {
  const std::size_t r = l.real_size;
  for (int a = 0; a < 3; ++a) {
    const double s = std::fabs(f.real(l.pixdim + r * (a + 1), r));
    if (!(std::isfinite(s) && s > 0) && !params_.spacing)
      fail("pixdim[" + std::to_string(a + 1) + "] is " + detail::format_number(s) +
           " (expected a finite spacing != 0; scene.volume.spacing can give one)");
    out.info.spacing[a] = std::isfinite(s) && s > 0 ? s : 1.0;
  }
  const std::int64_t sform = f.integer(l.sform_code, l.int_size == 2 ? 2 : 4);
  const std::int64_t qform = f.integer(l.qform_code, l.int_size == 2 ? 2 : 4);
  bool aligned = true;
  const char* used = nullptr;
  if (sform > 0) {
    used = "sform";
    const char* rows[3] = {"srow_x", "srow_y", "srow_z"};
    for (int i = 0; i < 3; ++i) {
      double largest = 0;
      for (int j = 0; j < 3; ++j) largest = std::max(largest, std::fabs(f.real(l.srow + r * (4 * i + j), r)));
      for (int j = 0; j < 3; ++j) {
        const double m = f.real(l.srow + r * (4 * i + j), r);
        if (!std::isfinite(m)) fail(std::string(rows[i]) + "[" + std::to_string(j) + "] is " +
                                    detail::format_number(m) + " (expected a finite number)");
        if (i == j ? !(m > 0) : std::fabs(m) > 1e-6 * largest) aligned = false;
      }
      out.info.origin[i] = f.real(l.srow + r * (4 * i + 3), r);
      if (!std::isfinite(out.info.origin[i]))
        fail(std::string(rows[i]) + "[3] is " + detail::format_number(out.info.origin[i]) +
             " (expected a finite origin)");
    }
  } else if (qform > 0) {
    used = "qform";
    const char* names[3] = {"quatern_b", "quatern_c", "quatern_d"};
    for (int i = 0; i < 3; ++i) {
      const double q = f.real(l.quatern_b + r * i, r);
      if (!std::isfinite(q)) fail(std::string(names[i]) + " is " + detail::format_number(q) +
                                  " (expected a finite number)");
      if (std::fabs(q) > 1e-6) aligned = false;
    }
    if (f.real(l.pixdim, r) < 0) aligned = false;  // qfac -1: the z axis is flipped
    const char* offsets[3] = {"qoffset_x", "qoffset_y", "qoffset_z"};
    for (int i = 0; i < 3; ++i) {
      out.info.origin[i] = f.real(l.qoffset + r * i, r);
      if (!std::isfinite(out.info.origin[i]))
        fail(std::string(offsets[i]) + " is " + detail::format_number(out.info.origin[i]) +
             " (expected a finite origin)");
    }
  }
  if (!aligned)
    out.info.notes.push_back(std::string("the ") + used +
                             " is not axis-aligned (a rotation or a flip): the grid is placed "
                             "axis-aligned at its offset with spacing |pixdim|, the rotation "
                             "ignored");
  out.layout.spacing = out.info.spacing;
  out.layout.origin = out.info.origin;
}

NiftiFile Parser::parse() {
  std::filesystem::path header_path, data_path;
  find_files(header_path, data_path);
  where_ = header_path.string();
  bool gzip = false;
  const std::string h = header_bytes(header_path, gzip);
  if (h.size() < 4) fail("not a NIfTI file (shorter than its 4-byte sizeof_hdr)");
  const Layout* layout = nullptr;
  bool big = false;
  for (const bool b : {false, true}) {
    const auto size = Fields(h, b).integer(0, 4);
    if (size == 348) layout = &kNifti1, big = b;
    if (size == 540) layout = &kNifti2, big = b;
    if (layout) break;
  }
  if (!layout)
    fail("not a NIfTI file (sizeof_hdr is " + std::to_string(Fields(h, false).integer(0, 4)) +
         ", expected 348 for NIfTI-1 or 540 for NIfTI-2, in either byte order)");
  const Layout& l = *layout;
  if (h.size() < l.header_bytes)
    fail("truncated header: expected " + std::to_string(l.header_bytes) + " bytes, found " +
         std::to_string(h.size()));
  const std::size_t magic_at = l.version == 1 ? 344 : 4;
  const std::string magic = h.substr(magic_at, 4);
  const std::string v = std::to_string(l.version);
  const bool single = magic == std::string("n+") + v + '\0';
  if (!single && magic != std::string("ni") + v + '\0') {
    if (l.version == 1)
      fail("an Analyze 7.5 header, not NIfTI (no \"n+1\" or \"ni1\" magic at byte 344)");
    fail("not a NIfTI-2 file (no \"n+2\" or \"ni2\" magic at byte 4)");
  }
  const Fields f(h, big);
  NiftiFile out;
  read_dims(f, l, out);
  read_type(f, l, out);
  read_placement(f, l, out);

  const double offset = l.version == 1 ? f.real(l.vox_offset, 4)
                                       : static_cast<double>(f.integer(l.vox_offset, 8));
  const double least = single ? static_cast<double>(l.header_bytes + 4) : 0.0;
  if (!(std::isfinite(offset) && offset == std::floor(offset) && offset >= least &&
        offset < 9.0e15))
    fail("vox_offset " + detail::format_number(offset) + " (expected a whole number of bytes >= " +
         detail::format_number(least) + (single ? " in a single-file NIfTI)" : ")"));
  if (!single) {
    if (gzip) fail("a gzip-compressed header of a .hdr/.img pair (expected an uncompressed .hdr)");
    if (data_path == header_path) data_path.replace_extension(".img");
  }
  const auto vox_offset = static_cast<std::int64_t>(offset);
  out.layout.endian = out.info.endian = big ? Endian::Big : Endian::Little;
  out.layout.gzip = single && gzip;
  out.layout.sources.push_back({single ? header_path : data_path, 0, 0, vox_offset});

  out.info.path = params_.path;
  out.info.format = VolumeFormat::Nifti;
  out.info.variant = "NIfTI-" + v + (single ? ", single file" : ", header and image pair");
  out.info.encoding = out.layout.gzip ? "gzip" : "raw";
  out.info.header_bytes = vox_offset;
  out.info.detached = !single;
  out.info.data_files = {single ? header_path : data_path};
  return out;
}

}  // namespace

VolumeFileInfo inspect_nifti(const FileParams& params) { return Parser(params).parse().info; }

Volume read_nifti(const FileParams& params) {
  const NiftiFile file = Parser(params).parse();
  Samples values = detail::load_samples(file.layout, params.allow_nonfinite);
  return detail::finish_volume(file.layout, std::move(values), params);
}

}  // namespace dvrdiff::data
