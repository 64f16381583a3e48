// Coherent projection: the CELL model's object-order renderer (docs/splat.md).
#pragma once

#include "core/frame.hpp"
#include "core/spec.hpp"
#include "core/volume.hpp"

namespace dvrdiff::splat {

// Renders a spec with footprint CELL_PROJECTION. In this version: DATA pipeline, no
// gradients (no lighting, no ISO/RB), accumulation in double whatever the opacity precision.
Frame render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options);

}  // namespace dvrdiff::splat
