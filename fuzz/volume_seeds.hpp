// Seeds and dictionaries of the NIfTI, MetaImage and VTK fuzz targets, written by the test
// writers (tests/data/volume_writers.hpp): valid files of every type, encoding, byte order
// and compression, and near misses of each check.
#pragma once

#include <filesystem>

namespace dvrdiff::fuzz {

void nifti_seeds(const std::filesystem::path& dir, const std::filesystem::path& dict);
void metaimage_seeds(const std::filesystem::path& dir, const std::filesystem::path& dict);
void vti_seeds(const std::filesystem::path& dir, const std::filesystem::path& dict);

}  // namespace dvrdiff::fuzz
