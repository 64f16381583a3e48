#include "data/den.hpp"

#include <array>
#include <fstream>

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {
namespace {

// denfile.c: map_version is MAP_CUR_VERSION (1) in the writer's order; read natively it is
// 1 or its byte swap 0x0100. We decide from the bytes instead of the host: 01 00 is a
// little-endian writer, 00 01 a big-endian one.
constexpr int kMapVersion = 1;

}  // namespace

DenHeader read_den_header(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::int64_t size = detail::file_size_of(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(where + ": cannot open for reading");
  std::array<unsigned char, kDenHeaderBytes> h{};
  in.read(reinterpret_cast<char*>(h.data()), kDenHeaderBytes);
  if (in.gcount() < 2)
    throw_input_error(where + ": not a .den file (shorter than its 2-byte magic number)");

  DenHeader header;
  if (h[0] == kMapVersion && h[1] == 0)
    header.endian = Endian::Little;
  else if (h[0] == 0 && h[1] == kMapVersion)
    header.endian = Endian::Big;
  else
    throw_input_error(where + ": not a .den file (map_version is neither 1 nor its byte swap)");
  if (in.gcount() < kDenHeaderBytes)
    throw_input_error(where + ": truncated header: expected " + std::to_string(kDenHeaderBytes) +
                      " bytes, found " + std::to_string(size));

  const bool big = header.endian == Endian::Big;
  auto short_at = [&](int n) {
    const unsigned char* b = h.data() + 2 * n;
    return static_cast<std::int16_t>(big ? (b[0] << 8 | b[1]) : (b[1] << 8 | b[0]));
  };
  // Shorts: 0 map_version, 1-3 orig_min, 4-6 orig_max, 7-9 orig_len, 10-12 extr_min,
  // 13-15 extr_max, 16-18 extr_len, 19-21 map_min, 22-24 map_max, 25-27 map_len,
  // 28 map_warps; then the int map_length at byte 58.
  for (int a = 0; a < 3; ++a) header.dims[a] = short_at(25 + a);
  header.map_warps = short_at(28);
  const unsigned char* w = h.data() + 58;
  const std::uint32_t word =
      big ? std::uint32_t(w[0]) << 24 | std::uint32_t(w[1]) << 16 | std::uint32_t(w[2]) << 8 | w[3]
          : std::uint32_t(w[3]) << 24 | std::uint32_t(w[2]) << 16 | std::uint32_t(w[1]) << 8 | w[0];
  const auto map_length = static_cast<std::int64_t>(static_cast<std::int32_t>(word));
  const std::int64_t count = checked_sample_count(header.dims, where);
  if (map_length != count)
    throw_input_error(where + ": inconsistent header: map_length " + std::to_string(map_length) +
                      " is not the product of map_len " + std::to_string(header.dims[0]) + "x" +
                      std::to_string(header.dims[1]) + "x" + std::to_string(header.dims[2]));
  return header;
}

Volume read_den(const FileParams& params) {
  const DenHeader header = read_den_header(params.path);
  detail::SampleLayout layout;
  layout.type = detail::StoredType::U8;
  layout.endian = header.endian;
  layout.dims = header.dims;
  layout.count = checked_sample_count(header.dims, params.path);
  layout.sources.push_back({params.path, 0, 0, kDenHeaderBytes});
  Samples values = detail::load_samples(layout, params.allow_nonfinite);
  return detail::finish_volume(layout, std::move(values), params);
}

}  // namespace dvrdiff::data
