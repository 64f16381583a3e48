// Composite-every-splat Gaussian splatting with the pixels of a footprint row in SIMD lanes:
// the per-pixel loop of splat/gaussian_splatting.cpp (INTEG under the power or the
// exponential correction, "over" front to back, no records) on a tile's colour and opacity
// kept plane by plane. Every lane does the scalar loop's operations in its order, so the
// image and the counters are the same bits with 1, 2 or 4 lanes and with or without
// AVX2 (tests/splat/every_splat_lanes_test.cpp), and the same as the scalar loops'
// (splat_tile and splat_tile_typed), which take the exponential from the same function
// (base/lane_math_impl.hpp).
//
// The kernels are built twice: for the x86-64 baseline (every_splat_lanes.cpp: 1, 2 and 4
// lanes) and, where the compiler can, for AVX2 (every_splat_lanes_avx2.cpp: 4 lanes), which
// runs only on a CPU that has it.
#pragma once

#include <cstdint>
#include <string>

namespace dvrdiff::splat::lanes {

inline constexpr int kPlane = 16;  // a tile's side (detail::kTile): the planes' row stride

// One tile's pixels, kPlane x kPlane, row-major, one plane per channel.
struct Planes {
  double* r;
  double* g;
  double* b;
  double* a;
};

// What is fixed for the frame.
struct FrameTerms {
  const double* table;  // the radial footprint table's entries (footprints::RadialTable)
  double table_scale;   // its index scale, (entries - 1) / R^2
  double radius2;       // R^2 in the footprint's r^2 units
  double unit;          // the voxel unit the lengths are measured in
  double cull;          // the opacity from which a pixel takes no more (+inf: never)
  const double* inverse_ray_norm;  // perspective: 1 / |S^-1 r| per image pixel, row-major
  int width;                       // the image's, for inverse_ray_norm
};

// One splat in one tile: its centre, the footprint's quadratic form, the material's terms
// (SplatRule's) and its box in the tile (the kernel finds each row's span of the ellipse).
struct SplatTerms {
  double sx, sy;            // centre, pixels
  double m00, cross, m11;   // r^2 = m00 dx^2 + cross dx dy + m11 dy^2
  double scale;             // length = scale * table(r^2)
  double ray_norm;          // perspective: the splat's |S^-1 r| factor
  double a, log_keep;       // clamped opacity; log(1 - a) under the power law (0 outside (0, 1))
  double mr, mg, mb;        // colour
  double m01;               // the form's off-diagonal term, (cross) / 2
  double ellipse_r2;        // R^2 of the ellipse whose rows are walked (detail::ellipse_row)
  int x0, y0;               // the tile's first pixel
  int x_lo, x_hi;           // the splat's box in the tile, image coordinates
  int y_lo, y_hi;
};

// A contribution the kernel composited, for the caller to record (sample records): the
// pixel's place in the planes, the footprint's r^2 there, the contribution (corrected
// opacity, colour) and the pixel's opacity before and after it.
struct Taken {
  int offset;
  double r2, alpha, r, g, b, before, after;
};

struct Counts {
  std::uint64_t composited = 0;  // contributions composited
  std::uint64_t culled = 0;      // pixels that passed the cull opacity
  // Non-null: the kernel also appends each contribution it composites here (room for
  // kPlane * kPlane: one per pixel of the tile, since a splat adds at most one to each), in
  // the order of the planes, and counts them in `taken_count`.
  Taken* taken = nullptr;
  int taken_count = 0;
};

using Kernel = void (*)(const FrameTerms&, const SplatTerms&, const Planes&, Counts&);

struct Choice {
  Kernel kernel = nullptr;
  int lanes = 0;
  std::string isa;  // "avx2" or "baseline"
};

// The kernel for the frame's choices with `lanes` lanes (0: the widest this CPU runs fast),
// or none (kernel null) when this build or CPU has no such kernel. `single`: the pixels
// accumulate at float32 opacity precision, else at float64.
Choice choose(int lanes, bool perspective, bool power, bool associated, bool single);

// Whether the AVX2 kernels are built and this CPU runs them.
bool avx2_available() noexcept;

}  // namespace dvrdiff::splat::lanes
