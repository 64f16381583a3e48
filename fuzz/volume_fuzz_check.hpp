// Shared by the NIfTI, MetaImage and VTK fuzz targets: the format detection and guess on
// the input, and the invariants every reader's answer must keep (the header's description
// agrees with the volume read).
#pragma once

#include <cmath>
#include <string>

#include "base/error.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"
#include "fuzz/fuzz_util.hpp"

namespace dvrdiff::fuzz {

// Reads `path` as `format` (inspect, then read) and checks what comes back; any
// dvrdiff::Error is an accepted answer. Auto detection and the guess run on it too.
inline void check_volume_file(const std::string& path, VolumeFormat format, bool allow_nonfinite) {
  FileParams params;
  params.path = path;
  (void)resolve_volume_format(params);
  (void)guess_file_kind(path);
  (void)unknown_volume_format_message(params, "--type and --dims");
  params.format = format;
  params.allow_nonfinite = allow_nonfinite;
  try {
    const data::VolumeFileInfo info = data::inspect_volume_file(params);
    for (int a = 0; a < 3; ++a) {
      DVRDIFF_FUZZ_CHECK(info.dims[a] >= 1);
      DVRDIFF_FUZZ_CHECK(std::isfinite(info.spacing[a]) && info.spacing[a] > 0);
      DVRDIFF_FUZZ_CHECK(std::isfinite(info.origin[a]));
    }
    DVRDIFF_FUZZ_CHECK(info.format == format);
    DVRDIFF_FUZZ_CHECK(!info.data_files.empty());
    DVRDIFF_FUZZ_CHECK(!data::describe_format(info).empty());
    const Volume v = data::read_volume(params);
    DVRDIFF_FUZZ_CHECK(v.dims() == info.dims);
    DVRDIFF_FUZZ_CHECK(v.sample_count() == info.dims[0] * info.dims[1] * info.dims[2]);
    DVRDIFF_FUZZ_CHECK(v.source_type() == info.type);
    DVRDIFF_FUZZ_CHECK(v.spacing() == info.spacing);
    DVRDIFF_FUZZ_CHECK(v.origin() == info.origin);
    if (!allow_nonfinite)
      for (float f : v.values()) DVRDIFF_FUZZ_CHECK(std::isfinite(f));
  } catch (const Error&) {
  }
}

}  // namespace dvrdiff::fuzz
