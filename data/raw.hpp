// Headerless ("raw") volume files: the caller gives the sample type, dims, endianness and
// how many header bytes to skip; the rest of the file must be exactly the samples, x fastest.
#pragma once

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"

namespace dvrdiff::data {

struct ReadBox;  // data/volume_file.hpp

// Reads params.path as raw samples of params.type, params.dims (x fastest, each >= 1),
// params.endian, after params.header_bytes (>= 0). Integer samples keep their values
// (0..255 for uint8) as float. Spacing and origin come from params (default
// 1 and 0). Throws an Input error starting with the path when the file is not exactly
// header_bytes + samples long, holds NaN/Inf (unless allow_nonfinite) or the dims are bad.
Volume read_raw(const FileParams& params, ReadBox* box = nullptr);

}  // namespace dvrdiff::data
