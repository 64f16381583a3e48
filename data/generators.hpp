// The test volumes of Kim, Wittenbrink & Pang, "Extended specifications and test data sets
// for data level comparisons of direct volume rendering algorithms" (TVCG 2001), section 5:
// 3DCheckerBoard (Eq. 5), Ramp (Eq. 6-7), the varying-frequency checkerboard of Fig. 19,
// and the Marschner-Lobb function (Vis 1994). Exact definitions: docs/data.md.
#pragma once

#include <array>

#include "model/volume.hpp"
#include "specs/volume_spec.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data {

// n^3 samples of L and H: L where the rule finds odd parity, H elsewhere.
//   BlockParity:  floor(i/d) + floor(j/d) + floor(k/d) odd (checks d wide in each dimension)
//   ParitySumDiv: floor((i+j+k)/d) odd (Eq. 5 literally; the same when d = 1)
// Spacing 1, origin 0, source type F32; n samples per axis (n >= 1), d the check width in
// samples (d >= 1), low and high the data values L and H (finite, any order). Throws a
// Spec error for n < 1, d < 1, non-finite L/H or more than kMaxVolumeSamples samples.
Volume checkerboard(int n, int d, double low, double high,
                    CheckerRule rule = CheckerRule::BlockParity);

// n^3 samples of V = L(1-beta) + H beta (Eq. 6-7), beta = i/(n-1), j/(n-1), k/(n-1) or
// (i+j+k)/(3(n-1)) for RampAxis::XYZ; computed in double, stored as float. Spacing 1,
// origin 0. Throws a Spec error unless n >= 2 and low, high are finite.
Volume ramp(int n, RampAxis axis, double low, double high);

// Marschner & Lobb's test function rho(x,y,z) at a point of [-1,1]^3 (docs/formulas.md
// §10): rho = (1 - sin(pi z/2) + alpha (1 + cos(2 pi fm cos(pi r/2)))) / (2 (1 + alpha)),
// r = sqrt(x^2 + y^2), values in [0, 1]. fm > 0 is the modulation frequency, alpha >= 0 its
// weight (unchecked here).
double marschner_lobb_value(double x, double y, double z, double fm = 6.0, double alpha = 0.25);
// Its analytic gradient; finite at r = sqrt(x^2+y^2) -> 0 (sin(pi r/2)/r -> pi/2).
std::array<double, 3> marschner_lobb_gradient(double x, double y, double z, double fm = 6.0,
                                              double alpha = 0.25);
// n^3 samples of rho over [-1,1]^3. Node lattice: x_i = -1 + 2i/(n-1) (spacing 2/(n-1),
// origin -1). Cell lattice: x_i = -1 + (2i+1)/n (spacing 2/n, origin -1 + 1/n). Throws a
// Spec error unless n >= 2, fm finite and alpha finite and >= 0.
Volume marschner_lobb(int n, double fm = 6.0, double alpha = 0.25, Lattice lattice = Lattice::Node);

// The quantized triangle wave of one axis of the varying-frequency checkerboard at sample
// i >= 0: period 2d samples, values in [0,1] rising then falling in steps of step/d
// (docs/formulas.md §12). Needs 1 <= step <= d (unchecked here).
double vf_triangle_wave(int i, int d, int step);

// The varying-frequency checkerboard of Fig. 19: 3x3 blocks of block_size^3 in x and y
// (block number 3*row + column, row = floor(j/bs), column = floor(i/bs)), so the volume is
// (3 bs) x (3 bs) x bs. In each block, with block-local indices and u_a the triangle wave
// of axis a, V = H - (H-L) * tri(u_x + u_y + u_z), tri(x) = 1 - |1 - (x mod 2)|.
// low and high are L and H (finite); block_size >= 1 samples. Throws a Spec error naming
// the block and axis unless 1 <= d and 1 <= step <= d.
Volume vf_checkerboard(double low, double high, const std::array<VfBlock, 9>& blocks = kFig19Blocks,
                       int block_size = 9);

// The Volume a scene.volume spec describes: a generator (parameters validated, errors
// naming the key, e.g. "scene.volume.n: 0 (expected an integer >= 2)") or a file
// (read_volume(), whose errors are Input errors naming the file).
Volume make_volume(const VolumeSpec& spec);
// Only the grid points `box` names (a brick of a brick-parallel render), as crop() of the
// whole gives them: a file as read_volume(params, box) reads it, a generator's samples
// computed for the box alone (box.bytes_read stays 0). An Input error names the key or file
// when the box is not inside the grid.
Volume make_volume(const VolumeSpec& spec, ReadBox& box);
// The grid of the volume spec describes, without its samples: a file's header, a
// generator's parameters (dims, spacing, origin as make_volume gives them).
GridGeometry volume_grid(const VolumeSpec& spec);

}  // namespace dvrdiff::data
