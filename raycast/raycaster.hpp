// The image-order engine: one ray per pixel centre (or N x N per pixel), sampled as the
// spec's pattern says, reconstructed, classified and composited front to back (or back to
// front). Empty space is skipped with Embree-built bounds without changing any pixel or
// record. Tiles of 16 x 16 pixels run in parallel; each pixel's work is fixed, so the output
// is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"
#include "pipeline/volume_sampler.hpp"
#include "raycast/empty_space.hpp"
#include "raycast/macrocells.hpp"

namespace dvrdiff::raycast {

// What the ray caster keeps from one frame to the next for one volume (dvrdiff::Renderer
// holds one): the classified grid points (VoxelCache: kept while the classification's spec
// items stay the same), the macrocell value ranges (kept while the filter support, data
// location, boundary and macrocell size stay the same) and the Embree scene of the
// non-empty macrocells (kept while, in addition, the same macrocells are non-empty). What a
// spec change invalidates is rebuilt; nothing else is. One frame at a time.
struct RaycastCache {
  struct Counter {
    std::uint64_t built = 0, reused = 0;
  };
  const Volume* volume = nullptr;  // the volume the contents belong to
  VoxelCache voxels;
  std::optional<MacrocellGrid> macrocells;
  std::vector<std::uint8_t> occupied;     // of the scene in `bounds`
  std::optional<EmptySpaceBounds> bounds;
  // COLOR pipelines: the macrocell occupancy of the kept classification and ranges (a
  // visibility pass over every grid point), and whether zero-opacity colour counted.
  std::vector<std::uint8_t> occupancy;
  bool occupancy_valid = false, occupancy_with_color = false;
  Counter macrocell_count, scene_count;
};

// Renders a spec whose algorithm.engine is raycast. Throws a Spec error otherwise. With a
// cache, reuses what the cache holds for this volume and spec, and leaves in it what the
// next frame may reuse; the frame is bit-identical to one rendered without a cache.
Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {},
             RaycastCache* cache = nullptr);

namespace detail {
// The same render through the general per-sample loop only, never a specialised one: the
// reference the specialised loops are tested against (their images and records must be
// bit-identical to it).
Frame render_general_loop(const Spec& spec, const Volume& volume, const RenderOptions& options);
}  // namespace detail

}  // namespace dvrdiff::raycast
