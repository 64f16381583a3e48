// VTK XML image data (.vti, https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html):
// one Piece of an ImageData grid and one scalar point-data array, in ascii, base64
// ("binary") or appended (raw or base64) form, optionally compressed by
// vtkZLibDataCompressor, in either byte order. Read by a small XML scanner of our own.
#pragma once

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data {

// Reads and checks the XML of params.path: VTKFile type ImageData, byte_order, header_type,
// compressor; ImageData WholeExtent, Origin, Spacing, Direction (a note when it is not the
// identity); one Piece covering the WholeExtent; the PointData array named by its Scalars
// attribute, else the first, of one component. The origin is Origin + Spacing * the
// extent's first index. Throws an Input error naming the file: `x.vti: DataArray "density":
// NumberOfComponents 3 (expected 1: dvrdiff reads scalar volumes)`.
VolumeFileInfo inspect_vti(const FileParams& params);

// Reads params.path into a float32 Volume; sample types as read_nifti (Int8, UInt8, Int16,
// UInt16, Int32, UInt32, Float32, Float64). params.spacing/origin override the file's;
// params.type, dims, endian and header_bytes are ignored. The array must hold exactly the
// extent's samples.
Volume read_vti(const FileParams& params);

}  // namespace dvrdiff::data
