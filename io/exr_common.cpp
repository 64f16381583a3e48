#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include <algorithm>
#include <cerrno>
#include <mutex>
#include <thread>
#include <cstring>

#include "io/exr.hpp"
#include "base/version.hpp"
#include "io/exr_impl.hpp"

namespace dvrdiff::io {

const char* writer_version() noexcept { return kVersion; }

namespace detail {

int exr_threads() {
  static std::once_flag once;
  static int threads = 1;
  std::call_once(once, [] {
    threads = int(std::max(1u, std::thread::hardware_concurrency()));
    Imf::setGlobalThreadCount(threads);
  });
  return threads;
}

Error file_error(ErrorKind kind, const std::filesystem::path& path, const std::string& what,
                 const std::filesystem::path& temporary) {
  std::string message = what;
  const std::string tmp = temporary.string();
  if (!tmp.empty())
    for (std::size_t at = message.find(tmp); at != std::string::npos;
         at = message.find(tmp, at + 1))
      message.replace(at, tmp.size(), path.string());
  return Error(kind, path.string() + ": " + message);
}

void check_input_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw Error(ErrorKind::Input, path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status))
    throw Error(ErrorKind::Input, path.string() + ": not a regular file");
}

void open_output(std::ofstream& out, const std::filesystem::path& temporary,
                 const std::filesystem::path& target) {
  errno = 0;
  out.open(temporary, std::ios::binary | std::ios::trunc);
  if (!out.is_open()) {
    const int err = errno;
    throw Error(ErrorKind::Output, target.string() + ": cannot create file" +
                                       (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
}

void close_output(std::ofstream& out, const std::filesystem::path& target) {
  out.flush();
  const bool ok = static_cast<bool>(out);
  out.close();
  if (!ok || out.fail()) throw Error(ErrorKind::Output, target.string() + ": write failed");
}

void add_dvrdiff_attributes(Imf::Header& header, const std::string& spec_json,
                            const char* version) {
  if (!spec_json.empty()) header.insert(kSpecAttribute, Imf::StringAttribute(spec_json));
  if (version != nullptr && *version != '\0')
    header.insert(kVersionAttribute, Imf::StringAttribute(version));
}

std::string spec_attribute(const Imf::Header& header) {
  const auto* a = header.findTypedAttribute<Imf::StringAttribute>(kSpecAttribute);
  return a != nullptr ? a->value() : std::string();
}

std::string compression_name(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION:
      return "NONE";
    case Imf::RLE_COMPRESSION:
      return "RLE";
    case Imf::ZIPS_COMPRESSION:
      return "ZIPS";
    case Imf::ZIP_COMPRESSION:
      return "ZIP";
    case Imf::PIZ_COMPRESSION:
      return "PIZ";
    case Imf::PXR24_COMPRESSION:
      return "PXR24";
    case Imf::B44_COMPRESSION:
      return "B44";
    case Imf::B44A_COMPRESSION:
      return "B44A";
    case Imf::DWAA_COMPRESSION:
      return "DWAA";
    case Imf::DWAB_COMPRESSION:
      return "DWAB";
    default:
      return "unknown (" + std::to_string(static_cast<int>(c)) + ")";
  }
}

std::string pixel_type_name(Imf::PixelType t) {
  switch (t) {
    case Imf::UINT:
      return "UINT";
    case Imf::HALF:
      return "HALF";
    case Imf::FLOAT:
      return "FLOAT";
    default:
      return "unknown (" + std::to_string(static_cast<int>(t)) + ")";
  }
}

}  // namespace detail
}  // namespace dvrdiff::io
