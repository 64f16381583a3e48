// libFuzzer target: PNG files as io::read_png reads them (any colour type and depth, the
// dvrdiff-spec text chunk) and as io::read_png_header and io::inspect_image_file describe
// them for `dvrdiff info`. Any dvrdiff::Error is an accepted answer; a crash, a sanitizer
// report, another exception, or answers that disagree are findings: the pixels are width *
// height * 3 bytes, and the header and inspect give the same size.
#include <string>

#include "base/error.hpp"
#include "fuzz/fuzz_util.hpp"
#include "io/inspect.hpp"
#include "io/png.hpp"

using namespace dvrdiff;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzz::ScratchDir::path() / "in.png";
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const io::PngImage png = io::read_png(path);
    DVRDIFF_FUZZ_CHECK(png.width >= 1 && png.height >= 1);
    DVRDIFF_FUZZ_CHECK(png.rgb.size() == std::size_t(png.width) * std::size_t(png.height) * 3);
    const io::PngHeader h = io::read_png_header(path);
    DVRDIFF_FUZZ_CHECK(h.width == png.width && h.height == png.height);
    DVRDIFF_FUZZ_CHECK(h.bit_depth == 1 || h.bit_depth == 2 || h.bit_depth == 4 ||
                       h.bit_depth == 8 || h.bit_depth == 16);
    const io::FileInfo info = io::inspect_image_file(path);
    DVRDIFF_FUZZ_CHECK(info.kind == io::FileKind::Png);
    DVRDIFF_FUZZ_CHECK(info.width == png.width && info.height == png.height);
    DVRDIFF_FUZZ_CHECK(!info.channels.empty());
  } catch (const Error&) {
  }
  try {
    DVRDIFF_FUZZ_CHECK(!io::format_file_info(io::inspect_image_file(path)).empty());
  } catch (const Error&) {
  }
  return 0;
}
