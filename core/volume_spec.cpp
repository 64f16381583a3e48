#include "core/volume_spec.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace dvrdiff {

VolumeFormat resolve_volume_format(const FileParams& file) {
  if (file.format != VolumeFormat::Auto) return file.format;
  std::string ext = std::filesystem::path(file.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".nrrd" || ext == ".nhdr") return VolumeFormat::Nrrd;
  if (ext == ".den") return VolumeFormat::Den;
  return VolumeFormat::Raw;
}

}  // namespace dvrdiff
