// MetaImage volumes (ITK's MetaIO, https://itk.org/Wiki/ITK/MetaIO/Documentation): a text
// header of "Key = Value" lines, with the samples after it (.mha, ElementDataFile = LOCAL)
// or in separate files (.mhd), raw or zlib-compressed, 3-D scalar data.
#pragma once

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data {

// Reads and checks the header of params.path: NDims 3, DimSize, ElementType,
// ElementNumberOfChannels 1, BinaryData, the byte order (BinaryDataByteOrderMSB or
// ElementByteOrderMSB), CompressedData, ElementSpacing (else ElementSize), Offset (or Origin,
// Position), TransformMatrix (a note when it is not the identity), HeaderSize and
// ElementDataFile (LOCAL, a file, or LIST). Other keys are ignored. Throws an Input error
// naming the file and the line: `x.mha: line 4: NDims 2 (expected 3: ...)`.
VolumeFileInfo inspect_metaimage(const FileParams& params);

// Reads params.path into a float32 Volume; sample types as read_nifti (MET_UCHAR, MET_CHAR,
// MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE). params.spacing/origin
// override the file's; params.type, dims, endian and header_bytes are ignored. The data
// must be exactly as long as the header says.
Volume read_metaimage(const FileParams& params);

}  // namespace dvrdiff::data
