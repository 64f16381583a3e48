// Coherent projection: the CELL model's object-order renderer (docs/splat.md).
#pragma once

#include <cstdint>

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::splat {

// What a coherent projection rendered, beside the frame stats: the cells that were not
// empty, the polygons they were split into (each scan-converted once per tile it reaches),
// and the cells that reach a perspective view's eye plane and were ray-cast per pixel.
struct ProjectionCounts {
  std::uint64_t cells = 0;
  std::uint64_t polygons = 0;
  std::uint64_t raycast_cells = 0;
};

// Renders a spec with footprint CELL_PROJECTION: DATA (scalars, and gradients when lighting
// or the classification needs them, interpolated across each polygon and classified per
// pixel) or COLOR / COLOR_OW (colours classified at grid points, interpolated to the polygon
// vertices and across the polygons); accumulated at the spec's opacity precision.
Frame render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options,
                                 ProjectionCounts* counts = nullptr);

}  // namespace dvrdiff::splat
