// libFuzzer target: flat EXR files as io::read_exr reads them (channels, the dvrdiff/spec,
// dvrdiff/version and dvrdiff/channels attributes) and as io::inspect_image_file describes
// them for `dvrdiff info`. Any dvrdiff::Error is an accepted answer; a crash, a sanitizer
// report, another exception, or answers that disagree are findings: an image read is
// described by inspect with the same size, channels and spec, and a small one written back
// with io::write_exr reads back bit for bit.
#include <algorithm>
#include <cstring>
#include <set>
#include <string>

#include "base/error.hpp"
#include "fuzz/fuzz_util.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"

using namespace dvrdiff;

namespace {

bool is_rgba(const std::string& name) {
  return name == "R" || name == "G" || name == "B" || name == "A";
}

bool same_bits(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height() ||
      a.channels().size() != b.channels().size())
    return false;
  if (std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) != 0)
    return false;
  for (std::size_t c = 0; c < a.channels().size(); ++c) {
    const auto& x = a.channels()[c];
    const auto& y = b.channels()[c];
    if (x.name != y.name || x.values.size() != y.values.size() ||
        std::memcmp(x.values.data(), y.values.data(), x.values.size() * sizeof(float)) != 0)
      return false;
  }
  return true;
}

void check_image(const io::ExrImage& e, const std::filesystem::path& path) {
  const Image& im = e.image;
  DVRDIFF_FUZZ_CHECK(im.width() >= 1 && im.height() >= 1);
  const std::size_t pixels = std::size_t(im.width()) * std::size_t(im.height());
  DVRDIFF_FUZZ_CHECK(im.pixels().size() == pixels);
  std::set<std::string> names;
  for (const auto& c : im.channels()) {
    DVRDIFF_FUZZ_CHECK(!is_rgba(c.name));
    DVRDIFF_FUZZ_CHECK(c.values.size() == pixels);
    DVRDIFF_FUZZ_CHECK(names.insert(c.name).second);
  }
  // dvrdiff info on the same file: the same size, spec and (non-RGBA) channels.
  const io::FileInfo info = io::inspect_image_file(path);
  DVRDIFF_FUZZ_CHECK(info.kind == io::FileKind::FlatExr);
  DVRDIFF_FUZZ_CHECK(info.width == im.width() && info.height == im.height());
  DVRDIFF_FUZZ_CHECK(info.spec_json == e.spec_json);
  std::set<std::string> described;
  for (const auto& c : info.channels)
    if (!is_rgba(c.name)) described.insert(c.name);
  DVRDIFF_FUZZ_CHECK(described == names);
  DVRDIFF_FUZZ_CHECK(!io::format_file_info(info).empty());
  // A small image written back reads back unchanged.
  if (pixels * (4 + names.size()) > 4096) return;
  const std::filesystem::path again = fuzz::ScratchDir::path() / "again.exr";
  io::write_exr(im, again, e.spec_json);
  const io::ExrImage back = io::read_exr(again);
  DVRDIFF_FUZZ_CHECK(same_bits(back.image, im));
  DVRDIFF_FUZZ_CHECK(back.spec_json == e.spec_json);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzz::ScratchDir::path() / "in.exr";
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    check_image(io::read_exr(path), path);
  } catch (const Error&) {
  }
  try {
    DVRDIFF_FUZZ_CHECK(!io::format_file_info(io::inspect_image_file(path)).empty());
  } catch (const Error&) {
  }
  return 0;
}
