// One entry point for rendering a spec with whichever engine its algorithm.engine names:
// the ray caster (raycast/) or the object-order engine (splat/).
#pragma once

#include "core/frame.hpp"
#include "core/spec.hpp"
#include "core/volume.hpp"

namespace dvrdiff {

// Renders `spec` over `volume` (which must be the volume spec.scene.volume describes, or
// any volume the caller wants rendered under that spec's view and classification).
Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {});

// Builds the spec's volume (generator or file, data::make_volume), then renders it.
// Throws dvrdiff::Error naming the file for unreadable volumes.
Frame render(const Spec& spec, const RenderOptions& options = {});

}  // namespace dvrdiff
