#include "data/volume_file.hpp"

#include <algorithm>
#include <cctype>

#include "base/error.hpp"
#include "data/den.hpp"
#include "data/metaimage.hpp"
#include "data/nifti.hpp"
#include "data/nrrd.hpp"
#include "data/raw.hpp"
#include "data/vti.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {

Volume read_volume(const FileParams& params) {
  if (params.path.empty()) throw_spec_error("scene.volume.file: empty (expected a file name)");
  switch (resolve_volume_format(params)) {
    case VolumeFormat::Nrrd: return read_nrrd(params);
    case VolumeFormat::Nifti: return read_nifti(params);
    case VolumeFormat::MetaImage: return read_metaimage(params);
    case VolumeFormat::Vti: return read_vti(params);
    case VolumeFormat::Den: return read_den(params);
    case VolumeFormat::Raw:
    case VolumeFormat::Auto: break;
  }
  return read_raw(params);
}

Volume read_volume(const FileParams& params, ReadBox& box) {
  if (params.path.empty()) throw_spec_error("scene.volume.file: empty (expected a file name)");
  const VolumeFormat format = resolve_volume_format(params);
  if (format == VolumeFormat::Nrrd) return read_nrrd(params, &box);
  if (format == VolumeFormat::Raw) return read_raw(params, &box);
  const Volume whole = read_volume(params);
  for (int a = 0; a < 3; ++a)
    if (!(0 <= box.lo[a] && box.lo[a] < box.hi[a] && box.hi[a] <= whole.dims()[a]))
      throw_input_error(params.path + ": grid points " + std::to_string(box.lo[a]) + " to " +
                        std::to_string(box.hi[a]) + " on axis " + std::to_string(a) +
                        " asked for (expected a range inside its " + std::to_string(whole.dims()[a]) + ")");
  box.bytes_read = whole.sample_bytes();
  box.whole_file = true;
  return crop(whole, box.lo, box.hi);
}

VolumeFileInfo inspect_volume_file(const FileParams& params) {
  VolumeFileInfo info;
  info.path = params.path;
  info.format = resolve_volume_format(params);
  switch (info.format) {
    case VolumeFormat::Nifti: info = inspect_nifti(params); break;
    case VolumeFormat::MetaImage: info = inspect_metaimage(params); break;
    case VolumeFormat::Vti: info = inspect_vti(params); break;
    case VolumeFormat::Nrrd: {
      const NrrdHeader h = read_nrrd_header(params.path);
      info.type = h.type;
      info.endian = h.endian;
      info.encoding = h.encoding == NrrdEncoding::Gzip ? "gzip" : "raw";
      info.dims = h.dims;
      info.spacing = h.spacing;
      info.origin = h.origin;
      info.header_bytes = h.data_start;
      info.detached = h.detached;
      info.data_files = h.data_files;
      break;
    }
    case VolumeFormat::Den: {
      const DenHeader h = read_den_header(params.path);
      info.endian = h.endian;
      info.dims = h.dims;
      info.header_bytes = kDenHeaderBytes;
      info.data_files = {params.path};
      break;
    }
    case VolumeFormat::Raw:
    case VolumeFormat::Auto:
      if (params.dims == Dims{0, 0, 0})
        throw_spec_error(params.path +
                         ": a raw file needs its sample type and dims "
                         "(scene.volume.type, scene.volume.dims)");
      info.format = VolumeFormat::Raw;
      info.type = params.type;
      info.endian = params.endian;
      info.dims = params.dims;
      info.header_bytes = params.header_bytes;
      info.data_files = {params.path};
      break;
  }
  if (params.spacing) info.spacing = *params.spacing;
  if (params.origin) info.origin = *params.origin;
  return info;
}

std::string describe_format(const VolumeFileInfo& info) {
  using detail::format_number;
  std::string out;
  switch (info.format) {
    case VolumeFormat::Nrrd:
      out = info.detached ? "NRRD, detached header" : "NRRD, attached header";
      break;
    case VolumeFormat::Den: out = "VolPack .den"; break;
    case VolumeFormat::Raw:
    case VolumeFormat::Auto: out = "raw"; break;
    default: out = info.variant; break;
  }
  if (info.detached && !info.data_files.empty()) {
    out += " (data in " + info.data_files.front().filename().string();
    if (info.data_files.size() > 1)
      out += " and " + std::to_string(info.data_files.size() - 1) + " more files";
    out += ")";
  }
  const std::string type(enum_name<ScalarType>(kScalarTypes, info.type));
  out += ", " + (info.file_type.empty() ? type : info.file_type);
  if (info.scaling)
    out += " scaled to float32 (slope " + format_number((*info.scaling)[0]) + ", intercept " +
           format_number((*info.scaling)[1]) + ")";
  else if (!info.file_type.empty())
    out += " read as " + type;
  const bool one_byte = info.file_type.empty() ? scalar_type_size(info.type) == 1
                                               : info.file_type == "int8";
  if (!one_byte || info.format == VolumeFormat::Den)
    out += info.endian == Endian::Big ? ", big endian" : ", little endian";
  out += ", " + info.encoding;
  if (info.header_bytes > 0 && info.encoding == "raw")
    out += ", " + std::to_string(info.header_bytes) + " header bytes";
  out += ", " + std::to_string(info.dims[0]) + "x" + std::to_string(info.dims[1]) + "x" +
         std::to_string(info.dims[2]);
  out += ", spacing " + format_number(info.spacing[0]) + " " + format_number(info.spacing[1]) +
         " " + format_number(info.spacing[2]);
  out += ", origin " + format_number(info.origin[0]) + " " + format_number(info.origin[1]) + " " +
         format_number(info.origin[2]);
  return out;
}

}  // namespace dvrdiff::data
