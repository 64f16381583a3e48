// Gaussian splatting: the VOXEL model's object-order renderer (docs/splat.md).
#pragma once

#include "core/frame.hpp"
#include "core/spec.hpp"
#include "core/volume.hpp"

namespace dvrdiff::splat {

// Renders a spec with footprint GAUSSIAN, compositing every splat front to back. In this
// version: parallel views, regular grids with equal spacings, DATA, no gradients, no sheet
// buffers, no EWA low-pass (footprints/ewa.hpp has the math for it).
Frame render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options);

}  // namespace dvrdiff::splat
