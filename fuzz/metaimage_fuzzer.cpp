// libFuzzer target: MetaImage files (data/metaimage.hpp), the input being an .mha; the data
// files it may name (d8.raw, d64.raw, z8.raw: 8 bytes zlib-compressed) exist beside it.
// Inputs naming files outside the scratch folder are skipped, to keep the target hermetic.
#include <zlib.h>

#include "fuzz/volume_fuzz_check.hpp"

namespace {

// True when an ElementDataFile value, or a LIST after one, has a '/' in it.
bool names_a_path(std::string_view text) {
  for (std::size_t at = text.find("ElementDataFile"); at != std::string_view::npos;
       at = text.find("ElementDataFile", at + 1)) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view value = text.substr(at, end - at);
    if (value.find('/') != std::string_view::npos) return true;
    if (value.find("LIST") != std::string_view::npos &&
        text.substr(end).find('/') != std::string_view::npos)
      return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = dvrdiff::fuzz::ScratchDir::path();
  static const bool files = [&] {
    std::string eight, sixty_four;
    for (int i = 0; i < 8; ++i) eight += static_cast<char>(i * 31);
    for (int i = 0; i < 64; ++i) sixty_four += static_cast<char>(i * 7);
    dvrdiff::fuzz::write_file(dir / "d8.raw", eight);
    dvrdiff::fuzz::write_file(dir / "d64.raw", sixty_four);
    std::string z(64, '\0');
    uLongf z_size = z.size();
    compress(reinterpret_cast<Bytef*>(z.data()), &z_size,
             reinterpret_cast<const Bytef*>(eight.data()), eight.size());
    dvrdiff::fuzz::write_file(dir / "z8.raw", z.substr(0, z_size));
    return true;
  }();
  (void)files;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (names_a_path(text)) return 0;
  const std::filesystem::path path = dir / "in.mha";
  dvrdiff::fuzz::write_file(path, text);
  dvrdiff::fuzz::check_volume_file(path.string(), dvrdiff::VolumeFormat::MetaImage, size % 2 == 1);
  return 0;
}
