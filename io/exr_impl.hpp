// Helpers shared by the flat and deep EXR readers and writers (and inspect): error
// conversion, output streams checked on close, header attributes. Internal to io/.
#pragma once

#include <ImfCompression.h>
#include <ImfHeader.h>
#include <ImfPixelType.h>
#include <ImfStdIO.h>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>

#include "base/atomic_file.hpp"
#include "base/error.hpp"

namespace dvrdiff::io::detail {

// "path: what", with any mention of the temporary file replaced by the target's name.
Error file_error(ErrorKind kind, const std::filesystem::path& path, const std::string& what,
                 const std::filesystem::path& temporary = {});

// Runs f(); turns OpenEXR and other exceptions into an Error of `kind` naming `path`.
template <class F>
decltype(auto) guarded(ErrorKind kind, const std::filesystem::path& path, F&& f,
                       const std::filesystem::path& temporary = {}) {
  try {
    return std::forward<F>(f)();
  } catch (const Error& e) {
    const std::string name = path.string();
    if (std::string_view(e.what()).starts_with(name)) throw;
    throw e.with_context(name);
  } catch (const std::exception& e) {
    throw file_error(kind, path, e.what(), temporary);
  }
}

// Throws an Input error unless `path` names a readable regular file.
void check_input_file(const std::filesystem::path& path);

// Opens the temporary of an atomic write; throws an Output error naming `target`.
void open_output(std::ofstream& out, const std::filesystem::path& temporary,
                 const std::filesystem::path& target);
// Flushes and closes; throws an Output error naming `target` if any write failed.
void close_output(std::ofstream& out, const std::filesystem::path& target);

// Writes an OpenEXR file atomically: write(stream) fills an Imf::StdOFStream on the
// temporary file; any failure is an Output error naming `target`, and nothing is left.
template <class F>
void write_exr_file(const std::filesystem::path& target, F&& write) {
  write_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out;
    open_output(out, temporary, target);
    guarded(
        ErrorKind::Output, target,
        [&] {
          Imf::StdOFStream stream(out, temporary.c_str());
          write(stream);
        },
        temporary);
    close_output(out, target);
  });
}

// Adds "dvrdiff/spec" (unless empty) and "dvrdiff/version" (unless null or empty).
// The threads OpenEXR compresses and decompresses lines with: the hardware's, set once as
// its global thread count. The bytes of a file do not depend on it (each line block is
// compressed on its own and written in order).
int exr_threads();

void add_dvrdiff_attributes(Imf::Header& header, const std::string& spec_json, const char* version);
std::string spec_attribute(const Imf::Header& header);  // empty if absent

// The most a reader allocates per byte of the file: deflate's largest ratio is about 1032,
// and a reader expands a 2-byte HALF sample to a 4-byte float among 16-byte RGBA pixels or
// 40-byte sample records, so 16384 leaves room for any file that compresses normally.
// Below kDecodedFloorBytes the ratio is not checked.
inline constexpr std::uint64_t kMaxExpansion = 16384;
inline constexpr std::uint64_t kDecodedFloorBytes = std::uint64_t{64} << 20;

// What scan_exr_header found.
struct ExrHeaderScan {
  std::uint64_t file_size = 0;
  int parts = 0;  // headers read; 0 when the file is not EXR or the scan stopped early
};

// Reads every header of an EXR file without OpenEXR and throws an Input error naming the
// file before OpenEXR allocates what it claims: an attribute whose size is negative or
// beyond the file (naming the attribute, the size claimed and the file size), a chunk
// offset table larger than the file, or a data window (or tile) that would decode to more
// than check_decoded_size allows. Malformed headers are left to OpenEXR to report. Call it
// before any Imf file object is constructed.
ExrHeaderScan scan_exr_header(const std::filesystem::path& path);

// Throws an Input error "path: what: N bytes to decode, more than 16384 times the file's M
// bytes" when `bytes` exceeds both kDecodedFloorBytes and kMaxExpansion * file_size.
void check_decoded_size(const std::filesystem::path& path, std::uint64_t file_size,
                        long double bytes, const std::string& what);

std::string compression_name(Imf::Compression c);  // "ZIP", "ZIPS", "PIZ", ...
std::string pixel_type_name(Imf::PixelType t);     // "UINT", "HALF", "FLOAT"

}  // namespace dvrdiff::io::detail
