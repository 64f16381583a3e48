// Gaussian splatting: the VOXEL model's object-order renderer (docs/splat.md).
#pragma once

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::splat {

// Renders a spec with footprint GAUSSIAN on a regular grid (any spacing), parallel or
// perspective: every voxel classified (and shaded) at its grid point, its EWA footprint
// (footprints/splat_footprint.hpp; the low-pass filter when footprint.low_pass) composited
// splat by splat, or added per sheet and the sheets composited (footprint.sheet_buffer).
// Throws Spec errors for MIP, rectilinear grids, and sheet buffers without INTEG and a
// power or exponential opacity correction.
Frame render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options);

}  // namespace dvrdiff::splat
