// The image-order engine: one ray per pixel centre (or N x N per pixel), sampled as the
// spec's pattern says, reconstructed, classified and composited front to back (or back to
// front). Empty space is skipped with Embree-built bounds without changing any pixel or
// record. Tiles of 16 x 16 pixels run in parallel; each pixel's work is fixed, so the output
// is bit-identical for any thread count.
#pragma once

#include "core/frame.hpp"
#include "core/spec.hpp"
#include "core/volume.hpp"

namespace dvrdiff::raycast {

// Renders a spec whose algorithm.engine is raycast. Throws a Spec error otherwise.
Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {});

namespace detail {
// The same render through the general per-sample loop only, never a specialised one: the
// reference the specialised loops are tested against (their images and records must be
// bit-identical to it).
Frame render_general_loop(const Spec& spec, const Volume& volume, const RenderOptions& options);
}  // namespace detail

}  // namespace dvrdiff::raycast
