// The object-order engine: renders specs whose algorithm.engine is splat, by footprint
// profile. Cells and voxels are visited in visibility order and binned to 16 x 16 tiles;
// each tile composites its own work in that order, so the output is bit-identical for any
// thread count.
#pragma once

#include "model/frame.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::splat {

// CELL_PROJECTION: coherent projection. GAUSSIAN: Gaussian splatting.
Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options = {});

namespace detail {
// The same render without skipping anything: every voxel or cell classified, shaded and
// projected, no macrocell passed over, no tile closed at the termination threshold. The
// reference the skipping is tested against (images and records must be bit-identical).
Frame render_without_skipping(const Spec& spec, const Volume& volume, const RenderOptions& options = {});
}  // namespace detail

}  // namespace dvrdiff::splat
