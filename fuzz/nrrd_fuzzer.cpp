// libFuzzer target: NRRD files (data/nrrd.hpp). The input is written as an attached or
// detached header; a few data files it may name (d8.raw, d64.raw, d8.gz) exist beside it.
// Any dvrdiff::Error is an accepted answer; anything else (a crash, a sanitizer report, another
// exception, a volume that disagrees with its header) is a finding.
#include <zlib.h>

#include <cmath>
#include <string>

#include "base/error.hpp"
#include "data/nrrd.hpp"
#include "data/volume_file.hpp"
#include "fuzz/fuzz_util.hpp"

namespace {

using namespace dvrdiff;

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fuzz::ScratchDir::path();
    std::string eight, sixty_four;
    for (int i = 0; i < 8; ++i) eight += char(i * 31);
    for (int i = 0; i < 64; ++i) sixty_four += char(i * 7);
    fuzz::write_file(d / "d8.raw", eight);
    fuzz::write_file(d / "d64.raw", sixty_four);
    gzFile gz = gzopen((d / "d8.gz").c_str(), "wb");
    gzwrite(gz, eight.data(), unsigned(eight.size()));
    gzclose(gz);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Keep the target hermetic: a header may name data files only inside the scratch folder.
  const std::size_t blank = text.find("\n\n");
  const std::string_view header = text.substr(0, blank);
  if (header.find('/') != std::string_view::npos) return 0;
  const std::filesystem::path path = folder() / "in.nrrd";
  fuzz::write_file(path, text);
  FileParams params;
  params.path = path.string();
  params.format = VolumeFormat::Nrrd;
  params.allow_nonfinite = size % 2 == 1;
  try {
    const data::NrrdHeader h = data::read_nrrd_header(path);
    for (int a = 0; a < 3; ++a) {
      DVRDIFF_FUZZ_CHECK(h.dims[a] >= 1);
      DVRDIFF_FUZZ_CHECK(std::isfinite(h.spacing[a]) && h.spacing[a] > 0);
      DVRDIFF_FUZZ_CHECK(std::isfinite(h.origin[a]));
    }
    DVRDIFF_FUZZ_CHECK(!h.data_files.empty());
    const data::VolumeFileInfo info = data::inspect_volume_file(params);
    DVRDIFF_FUZZ_CHECK(!data::describe_format(info).empty());
    const Volume v = data::read_nrrd(params);
    DVRDIFF_FUZZ_CHECK(v.dims() == h.dims);
    DVRDIFF_FUZZ_CHECK(v.sample_count() == h.dims[0] * h.dims[1] * h.dims[2]);
    DVRDIFF_FUZZ_CHECK(v.source_type() == h.type);
    if (!params.allow_nonfinite)
      for (float f : v.float_values()) DVRDIFF_FUZZ_CHECK(std::isfinite(f));
  } catch (const Error&) {
  }
  return 0;
}
