// Visibility orders for the object-order engine. For a rectilinear grid of cells (or
// voxels) and a camera, a front-to-back order is nested loops over k, j, i in which each
// axis runs outward from the eye: neighbours differ in one index only, and the one on the
// eye's side of their shared face comes first (for a parallel view the eye is at infinity
// against the view direction). The relation is acyclic on rectilinear grids, so the nested
// order is a valid visibility order for parallel and perspective views alike.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "pipeline/camera.hpp"
#include "model/volume.hpp"

namespace dvrdiff::splat {

// Per axis, the cell (or voxel) indices 0..count-1 in front-to-back order.
using AxisOrder = std::array<std::vector<std::int64_t>, 3>;

// Cells: index c spans grid lines c..c+1 (count = n - 1 per axis).
AxisOrder cell_order(const Volume& volume, const Camera& camera);
// Voxels: index c sits at grid line c (count = n per axis).
AxisOrder voxel_order(const Volume& volume, const Camera& camera);

// The outward order of `count` unit intervals [c, c+1) for an eye at fractional index `eye`
// (parallel views: eye = -inf or +inf by the sign of the view direction).
std::vector<std::int64_t> outward_order(std::int64_t count, double eye);

}  // namespace dvrdiff::splat
