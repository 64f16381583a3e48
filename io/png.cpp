#include "io/png.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "base/file_magic.hpp"
#include "io/exr_impl.hpp"

namespace dvrdiff::io {
namespace {

// libpng reports errors by longjmp. Everything between setjmp and a possible longjmp is
// C-style: the jobs below are plain structs, buffers are malloc'ed and owned by the job,
// and no object with a destructor lives in those frames.
constexpr std::size_t kErrorSize = 256;

extern "C" {
static void on_png_error(png_structp png, png_const_charp message) {
  char* error = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(error, kErrorSize, "%s", message);
  png_longjmp(png, 1);
}
static void on_png_warning(png_structp, png_const_charp) {}
}

struct PngWriteJob {
  std::FILE* file;
  png_uint_32 width, height;
  const std::uint8_t* rgb;
  const char* text;  // the spec, or null
  std::size_t text_length;
  char error[kErrorSize];
};

bool run_png_write(PngWriteJob* job) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, job->error, on_png_error, on_png_warning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    std::snprintf(job->error, kErrorSize, "out of memory");
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, job->file);
  png_set_IHDR(png, info, job->width, job->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (job->text != nullptr) {
    png_text text;
    std::memset(&text, 0, sizeof text);
    text.compression = job->text_length > kPngCompressAbove ? PNG_ITXT_COMPRESSION_zTXt
                                                            : PNG_ITXT_COMPRESSION_NONE;
    text.key = const_cast<char*>(kPngSpecKey);
    text.text = const_cast<char*>(job->text);
    text.itxt_length = job->text_length;
    png_set_text(png, info, &text, 1);
  }
  png_write_info(png, info);
  const std::size_t row_bytes = std::size_t{job->width} * 3;
  for (png_uint_32 y = 0; y < job->height; ++y) png_write_row(png, job->rgb + row_bytes * y);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct PngReadJob {
  std::FILE* file;
  std::uint64_t file_size;
  bool header_only;
  png_uint_32 width, height;
  int bit_depth, color_type, interlace;
  std::uint8_t* rgb;  // malloc'ed, width * height * 3
  png_bytep* rows;    // malloc'ed row pointers into rgb
  char* text;         // malloc'ed copy of the spec text, or null
  std::size_t text_length;
  char error[kErrorSize];
};

void take_spec_text(png_structp png, png_infop info, PngReadJob* job) {
  png_textp texts = nullptr;
  const int n = png_get_text(png, info, &texts, nullptr);
  for (int i = 0; i < n && job->text == nullptr; ++i) {
    if (std::strcmp(texts[i].key, kPngSpecKey) != 0) continue;
    const std::size_t length = texts[i].compression >= PNG_ITXT_COMPRESSION_NONE
                                   ? texts[i].itxt_length
                                   : texts[i].text_length;
    job->text = static_cast<char*>(std::malloc(length + 1));
    if (job->text == nullptr) png_error(png, "out of memory");
    std::memcpy(job->text, texts[i].text, length);
    job->text[length] = '\0';
    job->text_length = length;
  }
}

// Refuses, before anything is allocated, an image whose pixels and row pointers could not
// have come from a file of this size: libpng accepts IHDR sizes up to 10^6 x 10^6, and a
// file of under 100 bytes claiming that asked for 3 TB. The bound is the EXR readers'
// (detail::check_decoded_size): 16384 times the file, 64 MiB always allowed.
void check_pixel_bytes(png_structp png, const PngReadJob* job) {
  const long double bytes =
      static_cast<long double>(job->width) * job->height * 3.0L +
      static_cast<long double>(job->height) * sizeof(png_bytep);
  if (bytes <= static_cast<long double>(detail::kDecodedFloorBytes) ||
      bytes <= static_cast<long double>(detail::kMaxExpansion) * job->file_size)
    return;
  char message[kErrorSize];
  std::snprintf(message, sizeof message,
                "image %lux%lu: %.0Lf bytes to decode, more than %llu times the file's %llu bytes",
                static_cast<unsigned long>(job->width), static_cast<unsigned long>(job->height),
                bytes, static_cast<unsigned long long>(detail::kMaxExpansion),
                static_cast<unsigned long long>(job->file_size));
  png_error(png, message);
}

// Sets up the transformations to 8-bit RGB and allocates the pixels.
void prepare_rgb8(png_structp png, png_infop info, PngReadJob* job) {
  check_pixel_bytes(png, job);
  if (job->color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (job->color_type == PNG_COLOR_TYPE_GRAY && job->bit_depth < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (job->bit_depth == 16) png_set_strip_16(png);
  if ((job->color_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  if ((job->color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t row_bytes = std::size_t{job->width} * 3;
  if (png_get_rowbytes(png, info) != row_bytes) png_error(png, "unexpected row size");
  job->rgb = static_cast<std::uint8_t*>(std::malloc(row_bytes * job->height));
  job->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * job->height));
  if (job->rgb == nullptr || job->rows == nullptr) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < job->height; ++y) job->rows[y] = job->rgb + row_bytes * y;
}

bool run_png_read(PngReadJob* job) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, job->error, on_png_error, on_png_warning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    std::snprintf(job->error, kErrorSize, "out of memory");
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, job->file);
  png_read_info(png, info);
  job->width = png_get_image_width(png, info);
  job->height = png_get_image_height(png, info);
  job->bit_depth = png_get_bit_depth(png, info);
  job->color_type = png_get_color_type(png, info);
  job->interlace = png_get_interlace_type(png, info);
  take_spec_text(png, info, job);
  if (!job->header_only) {
    prepare_rgb8(png, info, job);
    png_read_image(png, job->rows);
    png_read_end(png, info);
    take_spec_text(png, info, job);  // a text chunk after the image data
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

struct FreeDeleter {
  void operator()(void* p) const noexcept { std::free(p); }
};

// Refuses, before libpng reads the file, a chunk whose stated length runs past the end of the
// file: libpng 1.6 allocates (and clears) an ancillary chunk's length before reading it, so
// a 94-byte file whose tEXt chunk claims 2 GB cost 2 GB and half a minute before "Read
// Error". Layout (PNG specification, section 5): the 8-byte signature, then chunks of a
// big-endian uint32 length, a 4-letter type, the data and a 4-byte CRC, IEND last. The scan
// stops at IEND and at anything malformed, which libpng then reports.
void check_chunk_lengths(const std::filesystem::path& path, std::uint64_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 8> head{};
  auto read_head = [&] {
    return static_cast<bool>(in.read(reinterpret_cast<char*>(head.data()), head.size()));
  };
  if (!read_head() || !begins_with(head.data(), head.size(), kPngSignature)) return;
  for (std::uint64_t at = 8, next = 0; read_head(); at = next) {
    const std::uint64_t length = std::uint64_t{head[0]} << 24 | std::uint64_t{head[1]} << 16 |
                                 std::uint64_t{head[2]} << 8 | std::uint64_t{head[3]};
    const std::string type(reinterpret_cast<const char*>(head.data()) + 4, 4);
    if (!std::all_of(type.begin(), type.end(),
                     [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }))
      return;
    next = at + 8 + length + 4;  // header, data, CRC
    if (next > file_size)
      throw Error(ErrorKind::Input, path.string() + ": PNG chunk \"" + type + "\" at byte " +
                                        std::to_string(at) + " claims " + std::to_string(length) +
                                        " bytes, but the file has " + std::to_string(file_size) +
                                        " bytes (truncated?)");
    if (type == "IEND") return;
    in.seekg(static_cast<std::streamoff>(next));
  }
}

// Runs a read job on `path`; on return the job's buffers are owned by `owned`.
void read_job(const std::filesystem::path& path, PngReadJob& job,
              std::unique_ptr<std::uint8_t, FreeDeleter>& rgb,
              std::unique_ptr<char, FreeDeleter>& text) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(ErrorKind::Input,
                path.string() + (std::filesystem::exists(path, ec) ? ": not a regular file"
                                                                   : ": no such file"));
  job.file_size = std::filesystem::file_size(path, ec);
  if (ec) job.file_size = 0;
  check_chunk_lengths(path, job.file_size);
  errno = 0;
  job.file = std::fopen(path.c_str(), "rb");
  if (job.file == nullptr)
    throw Error(ErrorKind::Input, path.string() + ": cannot open: " + std::strerror(errno));
  const bool ok = run_png_read(&job);
  std::fclose(job.file);
  rgb.reset(job.rgb);
  text.reset(job.text);
  std::free(job.rows);
  if (!ok) {
    const bool short_read = std::strcmp(job.error, "Read Error") == 0;  // libpng's fread check
    throw Error(ErrorKind::Input,
                path.string() + ": " +
                    (short_read ? "unexpected end of file (truncated?)" : std::string(job.error)));
  }
}

const char* color_type_name(int type) {
  switch (type) {
    case PNG_COLOR_TYPE_RGB:
      return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "RGBA";
    case PNG_COLOR_TYPE_GRAY:
      return "GRAY";
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "GRAY_ALPHA";
    case PNG_COLOR_TYPE_PALETTE:
      return "PALETTE";
    default:
      return "unknown";
  }
}

}  // namespace

namespace {

std::vector<std::uint8_t> rgb8_over(const Image& image, const std::array<float, 3>& background) {
  std::vector<std::uint8_t> rgb(image.pixel_count() * 3);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    const auto c = to_rgb8_over(image.pixels()[i], background);
    std::memcpy(&rgb[3 * i], c.data(), 3);
  }
  return rgb;
}

// Writes the PNG to `file`; returns the job's error text, empty on success.
std::string write_png_stream(std::FILE* file, const Image& image, const std::vector<std::uint8_t>& rgb,
                             const std::string& spec_json, int& write_errno) {
  PngWriteJob job{};
  job.file = file;
  job.width = static_cast<png_uint_32>(image.width());
  job.height = static_cast<png_uint_32>(image.height());
  job.rgb = rgb.data();
  job.text = spec_json.empty() ? nullptr : spec_json.c_str();
  job.text_length = spec_json.size();
  errno = 0;
  const bool ok = run_png_write(&job);
  write_errno = errno;
  return ok ? std::string() : std::string(job.error);
}

}  // namespace

void write_png(const Image& image, const std::array<float, 3>& background,
               const std::filesystem::path& path, const std::string& spec_json) {
  if (image.width() < 1 || image.height() < 1)
    throw Error(ErrorKind::Output, path.string() + ": cannot write an empty image");
  const std::vector<std::uint8_t> rgb = rgb8_over(image, background);
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    errno = 0;
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (file == nullptr)
      throw Error(ErrorKind::Output,
                  path.string() + ": cannot create file: " + std::strerror(errno));
    int write_errno = 0;
    const std::string error = write_png_stream(file, image, rgb, spec_json, write_errno);
    errno = 0;
    const bool closed = std::fclose(file) == 0;
    const int close_errno = errno;
    // The reason of a failed write (a full disk) is in errno: from the write, or from the
    // close that flushed the last buffer.
    auto reason = [](int e) { return e != 0 ? std::string(": ") + std::strerror(e) : std::string(); };
    if (!error.empty()) throw Error(ErrorKind::Output, path.string() + ": " + error + reason(write_errno));
    if (!closed) throw Error(ErrorKind::Output, path.string() + ": write failed" + reason(close_errno));
  });
}

std::string encode_png(const Image& image, const std::array<float, 3>& background,
                       const std::string& spec_json) {
  if (image.width() < 1 || image.height() < 1)
    throw Error(ErrorKind::Output, "PNG in memory: cannot encode an empty image");
  const std::vector<std::uint8_t> rgb = rgb8_over(image, background);
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* file = open_memstream(&buffer, &size);
  if (file == nullptr) throw Error(ErrorKind::Internal, "PNG in memory: open_memstream failed");
  int write_errno = 0;
  const std::string error = write_png_stream(file, image, rgb, spec_json, write_errno);
  const bool closed = std::fclose(file) == 0;  // sets buffer and size
  std::unique_ptr<char, FreeDeleter> owned(buffer);
  if (!error.empty() || !closed)
    throw Error(ErrorKind::Internal, "PNG in memory: " + (error.empty() ? std::string("write failed") : error));
  return std::string(buffer, size);
}

PngImage read_png(const std::filesystem::path& path) {
  PngReadJob job{};
  std::unique_ptr<std::uint8_t, FreeDeleter> rgb;
  std::unique_ptr<char, FreeDeleter> text;
  read_job(path, job, rgb, text);
  PngImage out;
  out.width = static_cast<int>(job.width);
  out.height = static_cast<int>(job.height);
  out.rgb.assign(rgb.get(), rgb.get() + std::size_t{job.width} * job.height * 3);
  if (text) out.spec_json.assign(text.get(), job.text_length);
  return out;
}

PngHeader read_png_header(const std::filesystem::path& path) {
  PngReadJob job{};
  job.header_only = true;
  std::unique_ptr<std::uint8_t, FreeDeleter> rgb;
  std::unique_ptr<char, FreeDeleter> text;
  read_job(path, job, rgb, text);
  PngHeader out;
  out.width = static_cast<int>(job.width);
  out.height = static_cast<int>(job.height);
  out.bit_depth = job.bit_depth;
  out.color_type = color_type_name(job.color_type);
  out.interlaced = job.interlace != PNG_INTERLACE_NONE;
  if (text) out.spec_json.assign(text.get(), job.text_length);
  return out;
}

}  // namespace dvrdiff::io
