#include "render/render.hpp"

#include "base/error.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "splat/splat.hpp"
#ifdef DVRDIFF_HAVE_VOLPACK
#include "volpack/volpack.hpp"
#endif

namespace dvrdiff {

bool volpack_available() noexcept {
#ifdef DVRDIFF_HAVE_VOLPACK
  return true;
#else
  return false;
#endif
}

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  check_render_options(options);
  switch (spec.algorithm.engine) {
    case Engine::Raycast: return raycast::render(spec, volume, options);
    case Engine::Splat: return splat::render(spec, volume, options);
    case Engine::Volpack: break;
  }
  if (options.records)
    throw Error(ErrorKind::Spec,
                "algorithm.engine: volpack (expected raycast or splat when sample records are "
                "asked for: VolPack keeps none)");
  if (options.rows[0] != 0 || options.rows[1] != 0)
    throw Error(ErrorKind::Usage, "RenderOptions::rows: [" + std::to_string(options.rows[0]) + ", " +
                                      std::to_string(options.rows[1]) +
                                      ") (expected every row, [0, 0), for algorithm.engine volpack: VolPack "
                                      "renders the whole image)");
#ifdef DVRDIFF_HAVE_VOLPACK
  return volpack::render(spec, volume,
                         spec.algorithm.volpack_mode == VolpackMode::Classified ? volpack::Mode::Classified
                                                                                : volpack::Mode::Raw);
#else
  throw Error(ErrorKind::Spec,
              "algorithm.engine: volpack (this build has no VolPack: install libvolpack1-dev and "
              "rebuild, or use raycast or splat)");
#endif
}

Frame render(const Spec& spec, const RenderOptions& options) {
  const Volume volume = data::make_volume(spec.scene.volume);
  return render(spec, volume, options);
}

}  // namespace dvrdiff
