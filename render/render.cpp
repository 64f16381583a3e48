#include "render/render.hpp"

#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "splat/splat.hpp"

namespace dvrdiff {

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  if (spec.algorithm.engine == Engine::Raycast) return raycast::render(spec, volume, options);
  return splat::render(spec, volume, options);
}

Frame render(const Spec& spec, const RenderOptions& options) {
  const Volume volume = data::make_volume(spec.scene.volume);
  return render(spec, volume, options);
}

}  // namespace dvrdiff
