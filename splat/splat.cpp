#include "splat/splat.hpp"

#include "splat/coherent_projection.hpp"
#include "splat/engine_impl.hpp"
#include "splat/gaussian_splatting.hpp"

namespace dvrdiff::splat {

namespace {

Frame render_engine(const Spec& spec, const Volume& volume, const RenderOptions& options, bool skip) {
  if (spec.algorithm.engine != Engine::Splat)
    throw Error(ErrorKind::Spec, "algorithm.engine: " + std::string(enum_name<Engine>(kEngines, spec.algorithm.engine)) +
                                     " (expected splat for the object-order engine)");
  switch (spec.reconstruction.footprint.profile) {
    case FootprintProfile::CellProjection:
      return detail::render_coherent_projection(spec, volume, options, nullptr, skip);
    case FootprintProfile::Gaussian: return detail::render_gaussian_splatting(spec, volume, options, skip);
    case FootprintProfile::None: break;
  }
  throw Error(ErrorKind::Spec, "reconstruction.footprint.profile: NONE (expected GAUSSIAN or CELL_PROJECTION)");
}

}  // namespace

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  return render_engine(spec, volume, options, true);
}

Frame detail::render_without_skipping(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  return render_engine(spec, volume, options, false);
}

}  // namespace dvrdiff::splat
