// A Renderer renders frame after frame and keeps, between frames, what depends only on the
// volume and on spec items the next frame did not change: the volume itself (built again
// only when scene.volume changes), and for the ray caster the classified grid points, the
// macrocell ranges and the Embree scene of the empty-space bounds (raycast::RaycastCache).
// A frame that changes only the view, the image or the compositing reuses all of them; one
// that changes the transfer function reuses the volume and the macrocell ranges (and the
// scene when the same macrocells stay empty). Every frame is bit-identical to what the
// free function render() gives for the same spec and volume (tested).
//
// The object-order and VolPack engines keep nothing yet: through a Renderer they render as
// through render(). One frame at a time: a Renderer is not to be used from two threads at
// once (each thread may have its own).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

namespace raycast {
struct RaycastCache;
}

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders over the volume spec.scene.volume describes (built, i.e. generated or read, only
  // when it differs from the last one this Renderer built). Throws as render(spec) does.
  Frame render(const Spec& spec, const RenderOptions& options = {});
  // Renders over the caller's volume. The Renderer keeps what it derived from it while the
  // same Volume object comes back, so the volume must not be modified in between (call
  // clear() after modifying one in place).
  Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {});

  // Forgets everything kept.
  void clear();

  // How often each kept item was built and how often reused (counted per frame).
  struct Counters {
    std::uint64_t volumes_built = 0, volumes_reused = 0;
    std::uint64_t voxels_built = 0, voxels_reused = 0;  // classified grid points (COLOR)
    std::uint64_t macrocells_built = 0, macrocells_reused = 0;
    std::uint64_t scenes_built = 0, scenes_reused = 0;  // Embree scenes
  };
  Counters counters() const noexcept;

 private:
  std::optional<VolumeSpec> volume_spec_;  // what volume_ was built from
  std::unique_ptr<Volume> volume_;
  std::uint64_t volumes_built_ = 0, volumes_reused_ = 0;
  std::unique_ptr<raycast::RaycastCache> raycast_;
};

}  // namespace dvrdiff
