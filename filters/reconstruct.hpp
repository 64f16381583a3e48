// Separable 3-D reconstruction of values and gradients from a Volume with the kernels of
// filters/filters.hpp, plus the two difference-based gradients of [KWP] Sec. 4.2.3: CENTDIFF at
// grid points interpolated trilinearly (formulas 3.1a, Levoy 1988) and InterDiff on the
// staggered lattice (formulas 3.2). Positions and gradients are in index space (sample
// (i,j,k) at integer (i,j,k)); divide gradient component a by spacing[a] for world units.
//
// Data location: with the VOXEL model each kernel is centred on its voxel, which is exactly
// this convolution; the CELL model with trilinear blending of a cell's 8 corners is the same
// formula with the tent (only the domain of the ray clip differs, see formulas 0).
#pragma once

#include <array>

#include "filters/filters.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

// f(p) = sum_ijk f_ijk k(px-i) k(py-j) k(pz-k); reads outside the grid follow `boundary`.
float reconstruct_value(const Volume& volume, const Kernel& kernel, const Vec3& p,
                        Boundary boundary) noexcept;

// df/dx(p) = sum_ijk f_ijk deriv(px-i) cross(py-j) cross(pz-k), and likewise for y and z
// (index units).
std::array<float, 3> reconstruct_gradient(const Volume& volume, const Kernel& deriv,
                                          const Kernel& cross, const Vec3& p,
                                          Boundary boundary) noexcept;

// CENTDIFF g(i,j,k) = scale * (f(i+1,j,k) - f(i-1,j,k), ...) at the 8 corners of the cell
// holding p, blended trilinearly. Equals reconstruct_gradient(centdiff_kernel(scale),
// tent_kernel()) up to rounding.
std::array<float, 3> centdiff_gradient_trilinear(const Volume& volume, const Vec3& p,
                                                 double scale, Boundary boundary) noexcept;

// InterDiff: g_x(i+1/2, j, k) = f(i+1,j,k) - f(i,j,k) (no 1/2) on the staggered lattice,
// interpolated linearly along x over the half-integer nodes and along y, z over the integer
// nodes; likewise for g_y and g_z. Equals reconstruct_gradient(interdiff_kernel(),
// tent_kernel()) up to rounding.
std::array<float, 3> interdiff_gradient(const Volume& volume, const Vec3& p,
                                        Boundary boundary) noexcept;

namespace detail {
// The same convolutions without the fixed-size fast paths (for tests and timing).
float reconstruct_value_generic(const Volume& volume, const Kernel& kernel, const Vec3& p,
                                Boundary boundary) noexcept;
std::array<float, 3> reconstruct_gradient_generic(const Volume& volume, const Kernel& deriv,
                                                  const Kernel& cross, const Vec3& p,
                                                  Boundary boundary) noexcept;
}  // namespace detail

}  // namespace dvrdiff
