// NIfTI-1 and NIfTI-2 volumes (nifti1.h and nifti2.h of https://nifti.nimh.nih.gov): single
// files (.nii, or gzip-compressed .nii.gz) and header/image pairs (.hdr with .img), either
// byte order, 3-D scalar data. Read by our own code: the header has a fixed layout
// (docs/file-formats.md says why we do not use libnifti, and every rule below).
#pragma once

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data {

// Reads and checks the header of params.path (a .nii, .nii.gz, .hdr or, for a pair, the
// .img beside its .hdr): format NiftiFormat, the sample type (and the stored type when it
// is converted), the scaling, dims, spacing |pixdim[1..3]|, the origin from the sform or
// qform offset, and a note when that transform is rotated. Throws an Input error naming the
// file and the field: `x.nii: datatype 128 (RGB24) is not read (expected ...)`.
VolumeFileInfo inspect_nifti(const FileParams& params);

// Reads params.path into a float32 Volume. uint8, uint16, int16 and float32 samples are
// read as they are; int8 as int16; uint32, int32 and float64 rounded to float32. With
// scl_slope not 0 (and not slope 1 with intercept 0) every sample becomes
// slope * value + intercept, computed in double, and the volume's source type is float32.
// params.spacing/origin override the file's; params.type, dims, endian and header_bytes are
// ignored. The data must be exactly as long as the header says.
Volume read_nifti(const FileParams& params);

}  // namespace dvrdiff::data
