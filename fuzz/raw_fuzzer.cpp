// libFuzzer target: headerless ("raw") volume files (data/raw.hpp) with every reader option
// fuzzed too. The input starts with the options, in a fixed little-endian layout that
// make_seeds writes (kOptionBytes bytes):
//   byte 0: sample type (mod 4: uint8, uint16, int16, float32)
//   byte 1: bit 0 big endian, bit 1 allow non-finite, bit 2 spacing given, bit 3 origin given
//   bytes 2..25: dims, three int64; 26..33: header bytes, int64
//   bytes 34..57: spacing, three doubles; 58..81: origin, three doubles
// and the rest is the file. Any dvrdiff::Error is an accepted answer.
#include <cmath>
#include <cstring>

#include "base/error.hpp"
#include "data/raw.hpp"
#include "data/volume_file.hpp"
#include "fuzz/fuzz_util.hpp"

using namespace dvrdiff;

namespace {

constexpr std::size_t kOptionBytes = 82;

template <class T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // the fuzzing host is little-endian (x86-64)
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kOptionBytes) return 0;
  FileParams p;
  p.format = VolumeFormat::Raw;
  constexpr ScalarType kTypes[] = {ScalarType::U8, ScalarType::U16, ScalarType::I16,
                                   ScalarType::F32};
  p.type = kTypes[data[0] % 4];
  p.endian = data[1] & 1 ? Endian::Big : Endian::Little;
  p.allow_nonfinite = data[1] & 2;
  for (int a = 0; a < 3; ++a) p.dims[a] = load<std::int64_t>(data + 2 + 8 * a);
  p.header_bytes = load<std::int64_t>(data + 26);
  std::array<double, 3> spacing{}, origin{};
  for (int a = 0; a < 3; ++a) {
    spacing[a] = load<double>(data + 34 + 8 * a);
    origin[a] = load<double>(data + 58 + 8 * a);
  }
  if (data[1] & 4) p.spacing = spacing;
  if (data[1] & 8) p.origin = origin;
  const std::string_view file(reinterpret_cast<const char*>(data) + kOptionBytes,
                              size - kOptionBytes);
  const std::filesystem::path path = fuzz::ScratchDir::path() / "in.raw";
  fuzz::write_file(path, file);
  p.path = path.string();
  try {
    DVRDIFF_FUZZ_CHECK(!data::describe_format(data::inspect_volume_file(p)).empty());
  } catch (const Error&) {
  }
  try {
    const Volume v = data::read_volume(p);
    // Whatever is accepted is exactly what was asked for.
    DVRDIFF_FUZZ_CHECK(v.dims() == p.dims);
    const auto bytes = static_cast<std::int64_t>(scalar_type_size(p.type)) * v.sample_count();
    DVRDIFF_FUZZ_CHECK(p.header_bytes >= 0 &&
                       p.header_bytes + bytes == static_cast<std::int64_t>(file.size()));
    for (int a = 0; a < 3; ++a) {
      DVRDIFF_FUZZ_CHECK(std::isfinite(v.spacing()[a]) && v.spacing()[a] > 0);
      DVRDIFF_FUZZ_CHECK(std::isfinite(v.origin()[a]));
    }
    if (!p.allow_nonfinite)
      for (float f : v.float_values()) DVRDIFF_FUZZ_CHECK(std::isfinite(f));
  } catch (const Error&) {
  }
  return 0;
}
