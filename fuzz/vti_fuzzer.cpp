// libFuzzer target: VTK XML image data (data/vti.hpp and its XML scanner), the input being
// the .vti.
#include "fuzz/volume_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = dvrdiff::fuzz::ScratchDir::path() / "in.vti";
  dvrdiff::fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  dvrdiff::fuzz::check_volume_file(path.string(), dvrdiff::VolumeFormat::Vti, size % 2 == 1);
  return 0;
}
