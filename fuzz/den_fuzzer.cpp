// libFuzzer target: VolPack .den files (data/den.hpp), the whole input being the file.
#include "base/error.hpp"
#include "data/den.hpp"
#include "data/volume_file.hpp"
#include "fuzz/fuzz_util.hpp"

using namespace dvrdiff;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzz::ScratchDir::path() / "in.den";
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  FileParams p;
  p.path = path.string();
  p.format = VolumeFormat::Den;
  try {
    const data::DenHeader h = data::read_den_header(path);
    for (int a = 0; a < 3; ++a) DVRDIFF_FUZZ_CHECK(h.dims[a] >= 1);
    DVRDIFF_FUZZ_CHECK(!data::describe_format(data::inspect_volume_file(p)).empty());
    const Volume v = data::read_den(p);
    DVRDIFF_FUZZ_CHECK(v.dims() == h.dims);
    DVRDIFF_FUZZ_CHECK(data::kDenHeaderBytes + v.sample_count() == std::int64_t(size));
    DVRDIFF_FUZZ_CHECK(v.source_type() == ScalarType::U8);
  } catch (const Error&) {
  }
  return 0;
}
