#include "render/renderer.hpp"

#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "render/render.hpp"

namespace dvrdiff {

Renderer::Renderer() : raycast_(std::make_unique<raycast::RaycastCache>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::clear() {
  volume_spec_.reset();
  volume_.reset();
  raycast_->volume = nullptr;  // the next frame empties the cache (its counters go on)
}

Frame Renderer::render(const Spec& spec, const RenderOptions& options) {
  if (volume_ && volume_spec_ && *volume_spec_ == spec.scene.volume) {
    ++volumes_reused_;
  } else {
    volume_spec_.reset();
    volume_.reset();
    // The cache's contents belong to the old volume, and the new one may be built at its
    // address: forget which volume they came from, so the frame empties the cache.
    raycast_->volume = nullptr;
    volume_ = std::make_unique<Volume>(data::make_volume(spec.scene.volume));
    volume_spec_ = spec.scene.volume;
    ++volumes_built_;
  }
  return render(spec, *volume_, options);
}

Frame Renderer::render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  if (spec.algorithm.engine == Engine::Raycast) return raycast::render(spec, volume, options, raycast_.get());
  return dvrdiff::render(spec, volume, options);
}

Renderer::Counters Renderer::counters() const noexcept {
  Counters c;
  c.volumes_built = volumes_built_;
  c.volumes_reused = volumes_reused_;
  c.voxels_built = raycast_->voxels.built;
  c.voxels_reused = raycast_->voxels.reused;
  c.macrocells_built = raycast_->macrocell_count.built;
  c.macrocells_reused = raycast_->macrocell_count.reused;
  c.scenes_built = raycast_->scene_count.built;
  c.scenes_reused = raycast_->scene_count.reused;
  return c;
}

}  // namespace dvrdiff
