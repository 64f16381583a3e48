#include "data/raw.hpp"

#include "base/error.hpp"
#include "data/samples_impl.hpp"

namespace dvrdiff::data {

Volume read_raw(const FileParams& params, ReadBox* box) {
  const std::string& path = params.path;
  if (params.dims[0] == 0 && params.dims[1] == 0 && params.dims[2] == 0)
    throw_spec_error(path +
                     ": a raw file needs its sample type and dims (scene.volume.type, "
                     "scene.volume.dims), or a file with a header (NRRD, NIfTI, MetaImage, VTK "
                     "image data)");
  if (params.header_bytes < 0)
    throw_spec_error(path + ": header_bytes is " + std::to_string(params.header_bytes) +
                     " (expected >= 0)");
  detail::SampleLayout layout;
  layout.type = detail::stored_type(params.type);
  layout.endian = params.endian;
  layout.dims = params.dims;
  layout.count = checked_sample_count(params.dims, path);
  layout.sources.push_back({path, 0, 0, params.header_bytes});
  layout.box = box;
  Samples values = detail::load_samples(layout, params.allow_nonfinite);
  return detail::finish_volume(layout, std::move(values), params);
}

}  // namespace dvrdiff::data
