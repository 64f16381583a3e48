// zlib for every reader: gzip or zlib streams in files (NRRD's gzip encoding, NIfTI's
// .nii.gz, MetaImage's CompressedData) and in memory (VTK's compressed blocks). Output grows
// only as data arrives, so a forged header cannot make us allocate what is not there.
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <vector>

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data::detail {
namespace {

constexpr std::size_t kChunk = std::size_t{1} << 16;

// One inflate() call into `out`, grown by at most kChunk bytes and never past limit + 1 bytes
// (one more than wanted, to see a stream that is too long); returns inflate()'s code.
int inflate_into(z_stream& zs, std::string& out, std::int64_t limit) {
  const std::int64_t room = limit + 1 - static_cast<std::int64_t>(out.size());
  const std::size_t grow = static_cast<std::size_t>(std::min<std::int64_t>(room, kChunk));
  const std::size_t old = out.size();
  out.resize(old + grow);
  zs.next_out = reinterpret_cast<unsigned char*>(out.data() + old);
  zs.avail_out = static_cast<uInt>(grow);
  const int ret = inflate(&zs, Z_NO_FLUSH);
  out.resize(out.size() - zs.avail_out);
  return ret;
}

}  // namespace

std::string read_gzip_source(const DataSource& source, std::int64_t expected, const char* codec) {
  if (source.byte_skip < 0)
    throw_input_error(source.path.string() + ": byte skip -1 is allowed only with raw encoding");
  const std::int64_t size = file_size_of(source.path);
  std::ifstream in = open_input(source.path);
  skip_lines(in, source, size);
  // Deflate expands at most 1032:1, so a gzip file of `size` bytes inflates to no more than
  // 1032 * size: a skip beyond that leaves nothing, and bounding it keeps want + 1 in range.
  const std::int64_t int64_max = std::numeric_limits<std::int64_t>::max() - 1;
  const std::int64_t inflated_max = size > int64_max / 1032 ? int64_max : size * 1032;
  if (source.byte_skip > inflated_max - std::min(expected, inflated_max))
    throw_truncated(source.path, expected, 0);
  const std::int64_t want = source.byte_skip + expected;
  const std::string where = source.path.string();

  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw_input_error(where + ": cannot start zlib");
  std::string out;
  std::vector<unsigned char> input(kChunk);
  bool stream_end = false, more = false;
  int ret = Z_OK;
  while (true) {
    if (zs.avail_in == 0) {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(kChunk));
      zs.next_in = input.data();
      zs.avail_in = static_cast<uInt>(in.gcount());
      if (zs.avail_in == 0) break;
    }
    if (stream_end) {  // another gzip member follows (gzip allows concatenation)
      inflateReset(&zs);
      stream_end = false;
    }
    ret = inflate_into(zs, out, want);
    if (ret == Z_STREAM_END)
      stream_end = true;
    else if (ret != Z_OK && ret != Z_BUF_ERROR)
      break;
    if (static_cast<std::int64_t>(out.size()) > want) {
      more = true;
      break;
    }
  }
  const std::string zmsg = zs.msg ? zs.msg : "";
  inflateEnd(&zs);
  if (more)
    throw_input_error(where + ": too much data: expected " + bytes_text(expected) +
                      " after decompression, found more");
  if (ret != Z_OK && ret != Z_STREAM_END && ret != Z_BUF_ERROR)
    throw_input_error(where + ": " + codec + " data is corrupt (zlib: " +
                      (zmsg.empty() ? std::to_string(ret) : zmsg) + ")");
  const std::int64_t got = static_cast<std::int64_t>(out.size()) - source.byte_skip;
  if (got < expected) {
    const std::string note = stream_end ? std::string(" after decompression")
                                        : std::string(" after decompression (the ") + codec +
                                              " stream is cut short)";
    throw_truncated(source.path, expected, got < 0 ? 0 : got, note.c_str());
  }
  return out.substr(static_cast<std::size_t>(source.byte_skip));
}

std::string inflate_exactly(const unsigned char* data, std::size_t size, std::int64_t expected,
                            const std::string& what) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw_input_error(what + ": cannot start zlib");
  std::string out;
  std::size_t in_left = size;
  zs.next_in = const_cast<unsigned char*>(data);
  int ret = Z_OK;
  while (ret == Z_OK && static_cast<std::int64_t>(out.size()) <= expected) {
    if (zs.avail_in == 0 && in_left > 0) {  // zlib counts in uInt: at most 1 GiB at a time
      const std::size_t chunk = std::min<std::size_t>(in_left, std::size_t{1} << 30);
      zs.avail_in = static_cast<uInt>(chunk);
      in_left -= chunk;
    }
    ret = inflate_into(zs, out, expected);
    if (ret == Z_BUF_ERROR && zs.avail_in == 0 && in_left == 0) break;  // input used up
    if (ret == Z_BUF_ERROR) ret = Z_OK;
  }
  const std::string zmsg = zs.msg ? zs.msg : "";
  inflateEnd(&zs);
  const auto got = static_cast<std::int64_t>(out.size());
  if (got > expected)
    throw_input_error(what + ": too much data: expected " + bytes_text(expected) +
                      " after decompression, found more");
  if (ret != Z_OK && ret != Z_STREAM_END && ret != Z_BUF_ERROR)
    throw_input_error(what + ": zlib data is corrupt (zlib: " +
                      (zmsg.empty() ? std::to_string(ret) : zmsg) + ")");
  if (got < expected)
    throw_input_error(what + ": truncated data: expected " + bytes_text(expected) + ", found " +
                      std::to_string(got) + " after decompression" +
                      (ret == Z_STREAM_END ? "" : " (the zlib stream is cut short)"));
  return out;
}

std::string inflate_prefix(const std::filesystem::path& path, std::size_t limit) {
  file_size_of(path);
  std::ifstream in = open_input(path);
  std::vector<unsigned char> input(4096);
  in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw_input_error(path.string() + ": cannot start zlib");
  std::string out(limit, '\0');
  zs.next_in = input.data();
  zs.avail_in = static_cast<uInt>(in.gcount());
  zs.next_out = reinterpret_cast<unsigned char*>(out.data());
  zs.avail_out = static_cast<uInt>(limit);
  int ret = Z_OK;
  while (zs.avail_out > 0 && ret == Z_OK) {
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret == Z_BUF_ERROR || (ret == Z_OK && zs.avail_in == 0)) {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
      if (in.gcount() == 0) break;
      zs.next_in = input.data();
      zs.avail_in = static_cast<uInt>(in.gcount());
      ret = Z_OK;
    }
  }
  const std::string zmsg = zs.msg ? zs.msg : "";
  out.resize(limit - zs.avail_out);
  inflateEnd(&zs);
  if (ret != Z_OK && ret != Z_STREAM_END && ret != Z_BUF_ERROR)
    throw_input_error(path.string() + ": gzip data is corrupt (zlib: " +
                      (zmsg.empty() ? std::to_string(ret) : zmsg) + ")");
  return out;
}

}  // namespace dvrdiff::data::detail
