// One entry point for rendering a spec with whichever engine its algorithm.engine names:
// the ray caster (raycast/), the object-order engine (splat/), or VolPack's shear-warp
// (volpack/, when built with it) for comparison.
#pragma once

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

// Renders `spec` (valid: see validate(); load_spec() and spec_from_json() return valid
// specs) over `volume` (the volume spec.scene.volume describes, or any volume the caller
// wants rendered under that spec's view and classification) with the engine
// spec.algorithm.engine names. The image is spec.image.width x height, associated RGBA;
// records are kept when options.records is set. Deterministic: the same inputs give
// bit-identical frames for any options.threads. Throws a Spec error naming the key for a
// valid spec the engine does not support yet (e.g. Gaussian splatting with a perspective
// view, coherent projection with MIP) and an Input error for a volume it cannot render
// (e.g. coherent projection of a grid with fewer than 2 samples on an axis).
Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {});

// Whether this build has the volpack engine (Debian's libvolpack1-dev was found).
bool volpack_available() noexcept;

// Builds the spec's volume (generator or file, data::make_volume), then renders it.
// Throws dvrdiff::Error naming the file for unreadable volumes (an Input error) or the
// key for invalid generator parameters (a Spec error).
Frame render(const Spec& spec, const RenderOptions& options = {});

}  // namespace dvrdiff
