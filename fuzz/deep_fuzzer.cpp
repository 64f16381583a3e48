// libFuzzer target: deep EXR sample records as io::read_deep_exr reads them (sample counts,
// offsets, channels, attributes) and as io::inspect_image_file counts them for `dvrdiff
// info`. Any dvrdiff::Error is an accepted answer; a crash, a sanitizer report, another
// exception, or answers that disagree are findings: the records' offsets add up their
// counts, inspect counts the same samples, and a small set written back with
// io::write_deep_exr reads back bit for bit.
#include <algorithm>
#include <string>

#include "base/error.hpp"
#include "fuzz/fuzz_util.hpp"
#include "io/deep_exr.hpp"
#include "io/inspect.hpp"

using namespace dvrdiff;

namespace {

void check_records(const io::DeepExr& d, const std::filesystem::path& path) {
  const SampleRecords& r = d.records;
  DVRDIFF_FUZZ_CHECK(r.width() >= 1 && r.height() >= 1);
  const std::size_t pixels = std::size_t(r.width()) * std::size_t(r.height());
  DVRDIFF_FUZZ_CHECK(r.pixel_count() == pixels);
  DVRDIFF_FUZZ_CHECK(r.offsets().front() == 0 && r.offsets().back() == r.total());
  std::uint64_t max = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    DVRDIFF_FUZZ_CHECK(r.offsets()[p] <= r.offsets()[p + 1]);
    max = std::max<std::uint64_t>(max, r.count(p));
  }
  const io::FileInfo info = io::inspect_image_file(path);
  DVRDIFF_FUZZ_CHECK(info.kind == io::FileKind::DeepExr);
  DVRDIFF_FUZZ_CHECK(info.width == r.width() && info.height == r.height());
  DVRDIFF_FUZZ_CHECK(info.spec_json == d.spec_json);
  DVRDIFF_FUZZ_CHECK(info.samples.has_value());
  DVRDIFF_FUZZ_CHECK(info.samples->total == r.total() && info.samples->max == max);
  DVRDIFF_FUZZ_CHECK(!io::format_file_info(info).empty());
  if (r.total() + pixels > 4096) return;
  const std::filesystem::path again = fuzz::ScratchDir::path() / "again.exr";
  io::write_deep_exr(r, again, d.spec_json);
  const io::DeepExr back = io::read_deep_exr(again);
  DVRDIFF_FUZZ_CHECK(bitwise_equal(back.records, r));
  DVRDIFF_FUZZ_CHECK(back.spec_json == d.spec_json);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzz::ScratchDir::path() / "in.exr";
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    check_records(io::read_deep_exr(path), path);
  } catch (const Error&) {
  }
  try {
    DVRDIFF_FUZZ_CHECK(!io::format_file_info(io::inspect_image_file(path)).empty());
  } catch (const Error&) {
  }
  return 0;
}
