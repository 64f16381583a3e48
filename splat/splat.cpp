#include "splat/splat.hpp"

#include "splat/coherent_projection.hpp"
#include "splat/gaussian_splatting.hpp"

namespace dvrdiff::splat {

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  if (spec.algorithm.engine != Engine::Splat)
    throw Error(ErrorKind::Spec, "algorithm.engine: raycast (expected splat for the object-order engine)");
  if (options.records && spec.image.supersampling != 1)
    throw Error(ErrorKind::Spec, "image.supersampling: " + std::to_string(spec.image.supersampling) +
                                     " (expected 1 when sample records are kept)");
  if (spec.image.supersampling != 1)
    throw Error(ErrorKind::Spec, "image.supersampling: " + std::to_string(spec.image.supersampling) +
                                     " (expected 1: the object-order engine samples pixel centres)");
  switch (spec.reconstruction.footprint.profile) {
    case FootprintProfile::CellProjection: return render_coherent_projection(spec, volume, options);
    case FootprintProfile::Gaussian: return render_gaussian_splatting(spec, volume, options);
    case FootprintProfile::None: break;
  }
  throw Error(ErrorKind::Spec, "reconstruction.footprint.profile: NONE (expected GAUSSIAN or CELL_PROJECTION)");
}

}  // namespace dvrdiff::splat
