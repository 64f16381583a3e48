// libFuzzer target: NIfTI files (data/nifti.hpp), the input being the .nii (or, by its
// magic, a gzip-compressed one, or the .hdr of a pair whose in.img exists beside it).
#include "fuzz/volume_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = dvrdiff::fuzz::ScratchDir::path();
  static const bool image = [&] {
    std::string bytes;
    for (int i = 0; i < 64; ++i) bytes += static_cast<char>(i * 37);
    dvrdiff::fuzz::write_file(dir / "in.img", bytes);
    return true;
  }();
  (void)image;
  const std::filesystem::path path = dir / "in.nii";
  dvrdiff::fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  dvrdiff::fuzz::check_volume_file(path.string(), dvrdiff::VolumeFormat::Nifti, size % 2 == 1);
  return 0;
}
