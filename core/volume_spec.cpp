#include "core/volume_spec.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string_view>

namespace dvrdiff {

VolumeFormat resolve_volume_format(const FileParams& file) {
  if (file.format != VolumeFormat::Auto) return file.format;
  std::string name = std::filesystem::path(file.path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto ends = [&](std::string_view tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends(".nrrd") || ends(".nhdr")) return VolumeFormat::Nrrd;
  if (ends(".nii") || ends(".nii.gz") || ends(".hdr")) return VolumeFormat::Nifti;
  if (ends(".mha") || ends(".mhd")) return VolumeFormat::MetaImage;
  if (ends(".vti")) return VolumeFormat::Vti;
  if (ends(".den")) return VolumeFormat::Den;
  return VolumeFormat::Raw;
}

std::string unread_volume_format(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto ends = [&](std::string_view tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends(".vtk")) return "legacy VTK";
  if (ends(".dcm")) return "DICOM";
  if (ends(".tif") || ends(".tiff")) return "TIFF";
  if (ends(".h5") || ends(".hdf5")) return "HDF5";
  if (ends(".mrc")) return "MRC";
  return {};
}

}  // namespace dvrdiff
