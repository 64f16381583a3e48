// 1-D reconstruction and derivative kernels as piecewise polynomials on unit pieces: Teem's
// 80 nrrdKernelTMF kernels (Moller, Muller, Kurzion, Machiraju & Yagel, "Design of accurate
// and smooth filters for function and derivative reconstruction", VolVis 1998) with exact
// fractions instead of Teem's truncated decimals, plus the named kernels of [KWP] (box, tent,
// Catmull-Rom, B-spline, CENTDIFF, InterDiff). See docs/filters.md.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "base/error.hpp"
#include "specs/spec.hpp"

namespace dvrdiff {

inline constexpr int kMaxKernelPieces = 10;       // tmf kernels: 2R <= 8; shifted differences
inline constexpr int kMaxKernelCoefficients = 8;  // polynomial degree <= 7

// A kernel k(x) that is a polynomial on each unit piece i, covering [start+i, start+i+1)
// (half-open, Teem's convention: at a jump the piece on the right wins) and zero outside
// [start, start+pieces). Piece i is stored in the local variable t = x - (start+i) in [0,1),
// ascending powers. Reconstruction: f^(D)(x) = sum_j f_j k(x - j), samples at the integers;
// derivative kernels are signed so that f_j = j gives +1.
struct Kernel {
  double start = 0.0;
  int pieces = 0;
  int degree = 0;
  int derivative = 0;  // D: -1 approximating, 0 interpolating, 1 first, 2 second derivative
  bool even = true;    // k(-x) = k(x); false: k(-x) = -k(x) (away from jumps)
  // coefficients[i * kMaxKernelCoefficients + e] multiplies t^e on piece i.
  std::array<double, kMaxKernelPieces * kMaxKernelCoefficients> coefficients{};
  std::string name;  // ours: "tmf:1,1,4", "tmf:1,0,4,0.3", "catmull-rom", "centdiff:0.5", ...
  std::string teem;  // the Teem kernel that is the same function ("tmf:0,1,3"), or empty

  // k(x); 0 outside [start, start+pieces).
  double eval(double x) const noexcept {
    const double u = x - start;
    const double fl = std::floor(u);
    if (!(fl >= 0.0 && fl < pieces)) return 0.0;
    return piece(static_cast<int>(fl), u - fl);
  }
  // Smallest r with k = 0 outside [-r, r].
  double radius() const noexcept {
    return std::fmax(-start, start + pieces);
  }
  // The weights of the `pieces` samples that x (in sample-index units) can see:
  // w[m] = k(x - (j0 + m)) for m = 0..pieces-1; returns j0. No allocation, Horner per piece.
  int weights(double x, double* w) const noexcept {
    const double u = x - start;
    const double fl = std::floor(u);
    const double t = u - fl;
    for (int m = 0; m < pieces; ++m) w[m] = piece(pieces - 1 - m, t);
    return static_cast<int>(fl) - pieces + 1;
  }
  // Piece i at local t (Horner).
  double piece(int i, double t) const noexcept {
    const double* c = &coefficients[static_cast<std::size_t>(i) * kMaxKernelCoefficients];
    double r = c[degree];
    for (int e = degree - 1; e >= 0; --e) r = r * t + c[e];
    return r;
  }
  double& coefficient(int i, int e) noexcept {
    return coefficients[static_cast<std::size_t>(i) * kMaxKernelCoefficients +
                        static_cast<std::size_t>(e)];
  }
  double coefficient(int i, int e) const noexcept {
    return coefficients[static_cast<std::size_t>(i) * kMaxKernelCoefficients +
                        static_cast<std::size_t>(e)];
  }
};

// ---- Teem's TMF table ---------------------------------------------------------------------

// What scripts/tmf_kernels.json records for one table entry (docs/filters.md: derived from
// Teem's source, checked against libteem). Properties are those at Teem's default a = 0.
struct TmfInfo {
  int d, c, a;             // the request tmf:D,C,A (D, C: -1 = "n")
  int radius;              // support [-R, R), 2R pieces
  int degree;              // largest polynomial degree over all a
  int continuity;          // measured C^k of the kernel (at a = 0)
  int exact_degree;        // reproduces the D-th derivative of polynomials up to this degree
  bool interpolating;      // D <= 0: k(0) = 1 and k(j) = 0 at the other integers (at a = 0)
  bool even;               // symmetry
  bool free_parameter;     // depends on the 4th field of tmf:D,C,A,a
  const char* name;        // "tmf:1,1,4"
  const char* teem_function;  // Moller's function: "TMF_d1_c1_4ef"
  const char* alias;       // Moller's alias chain, or ""
};

// The documented properties of tmf:D,C,A; throws a Spec error when D, C or A is out of range.
const TmfInfo& tmf_info(int d, int c, int a);

// Teem's tmf:D,C,A,a with D in -1..2, C in -1..3, A in 1..4 (-1 = "n"), following Moller's
// alias rules; `a` matters only for the kernels with a free parameter. Throws a Spec error for
// an out-of-range D, C or A, or a non-finite a.
Kernel tmf_kernel(int d, int c, int a, double parameter = 0.0);

// ---- named kernels -------------------------------------------------------------------------

Kernel nearest_kernel();      // box: 1 on [-1/2, 1/2), D = 0
Kernel tent_kernel();         // tmf:0,0,2
Kernel catmull_rom_kernel();  // tmf:0,1,3
Kernel bspline_kernel();      // uniform cubic B-spline, tmf:n,2,2
// InterDiff (formulas 3.2): D_ID(x) = tent(x + 1/2) - tent(x - 1/2), start -3/2, 3 pieces.
Kernel interdiff_kernel();
// CENTDIFF g_i = s (f_{i+1} - f_{i-1}) interpolated by the tent: 2s * tmf:1,0,2.
Kernel centdiff_kernel(double scale = 0.5);

// scale * (h(x + shift) - h(x - shift)) for shift a positive multiple of 1/2: the kernel of
// the difference f(x + shift) - f(x - shift) of the field reconstructed with h. With h = tent,
// shift 1, scale s it is centdiff_kernel(s); with shift 1/2, scale 1, interdiff_kernel().
Kernel shifted_difference(const Kernel& h, double shift, double scale, std::string name);

// The kernel scaled by s (name and Teem name given by the caller).
Kernel scaled_kernel(const Kernel& k, double s, std::string name, std::string teem = {});

// ---- spec items ---------------------------------------------------------------------------

// reconstruction.interpolation: Nearest, Trilinear (tent), CatmullRom, BSpline, or
// Tmf -> tmf:D,continuity,ef,parameter with D = 0 if interpolating, else D = -1.
Kernel reconstruction_kernel(const FilterSpec& spec);

// The derivative kernel of gradient.method, for the derivative axis (the cross axes use the
// reconstruction kernel): CENTDIFF -> centdiff_kernel(centdiff_scale) (grid-point differences
// interpolated by the tent), INTERDIFF -> interdiff_kernel() (staggered differences
// interpolated linearly), FILTER -> tmf:1,continuity,ef,parameter.
Kernel derivative_kernel(const GradientSpec& spec);

// As above, but CENTDIFF and INTERDIFF differences are interpolated with `interpolation`
// instead of the tent on the derivative axis (shifted_difference of it); FILTER is unchanged.
// derivative_kernel(spec, tent_kernel()) equals derivative_kernel(spec).
Kernel derivative_kernel(const GradientSpec& spec, const Kernel& interpolation);

namespace detail {
// One row of the generated table (filters/tmf_kernels.cpp): 2R pieces of degree+1 coefficients,
// each c0 + a * c1 (c1 is null for the kernels without a free parameter).
struct TmfEntry {
  TmfInfo info;
  const double* c0;
  const double* c1;
};
extern const TmfEntry kTmfTable[4][5][4];  // [D+1][C+1][A-1]
}  // namespace detail

}  // namespace dvrdiff
