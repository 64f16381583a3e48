// Arithmetic written once for any number of SIMD lanes, so that a kernel gives the same
// bits with 1, 2, 4 or 8 lanes and on any instruction set: every operation is an IEEE
// operation per lane (add, subtract, multiply, divide, compare, select, truncation to an
// integer), in a fixed order, with no fused multiply-add. GCC's vector extensions carry
// the lanes (Lanes<1> is a vector of one element, the scalar form of the same code).
//
// The scalar form of one_minus_exp for code outside the kernels is base/lane_math.hpp.
//
// Everything here has internal linkage: the file is included by translation units built
// for different instruction sets (AVX2 and the x86-64 baseline), whose copies of an inline
// function must never be merged by the linker.
#pragma once

#include <cstdint>

// The lane vectors are passed between always-inline functions of one translation unit, so
// the ABI of wider vectors (which GCC warns about without AVX enabled) never matters.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dvrdiff::lanes {
namespace {

template <int W>
struct Types {
  typedef double D __attribute__((vector_size(8 * W)));
  typedef long long M __attribute__((vector_size(8 * W)));  // masks: -1 (true) or 0
  typedef float F __attribute__((vector_size(4 * W)));
};
template <int W>
using D = typename Types<W>::D;
template <int W>
using M = typename Types<W>::M;

// W floats, for arithmetic in single precision (float operations on each lane, as the
// scalar code's float arithmetic), and the conversions: to_floats rounds each lane to the
// nearest float, to_doubles is exact.
template <int W>
using F = typename Types<W>::F;
template <int W>
[[gnu::always_inline]] inline F<W> to_floats(D<W> x) noexcept {
  return __builtin_convertvector(x, F<W>);
}
template <int W>
[[gnu::always_inline]] inline D<W> to_doubles(F<W> x) noexcept {
  return __builtin_convertvector(x, D<W>);
}

template <int W>
[[gnu::always_inline]] inline D<W> splat(double v) noexcept {
  D<W> r;
  for (int i = 0; i < W; ++i) r[i] = v;
  return r;
}
template <int W>
[[gnu::always_inline]] inline D<W> select(M<W> m, D<W> a, D<W> b) noexcept {
  return m ? a : b;
}
template <int W>
[[gnu::always_inline]] inline int count(M<W> m) noexcept {
  int n = 0;
  for (int i = 0; i < W; ++i) n += m[i] != 0;
  return n;
}
template <int W>
[[gnu::always_inline]] inline bool any(M<W> m) noexcept {
  long long o = 0;
  for (int i = 0; i < W; ++i) o |= m[i];
  return o != 0;
}

// Conversions without the instructions AVX2 lacks (a double to a 64-bit integer): adding
// 1.5 * 2^52 to a double of magnitude below 2^51 rounds it to an integer held in the low
// bits of the sum.
inline constexpr double kShifter = 6755399441055744.0;
template <int W>
[[gnu::always_inline]] inline D<W> round_to_integer(D<W> x) noexcept {  // to nearest, ties to even
  return (x + splat<W>(kShifter)) - splat<W>(kShifter);
}
// An integer-valued double (|k| < 2^51) as an integer.
template <int W>
[[gnu::always_inline]] inline M<W> integer_bits(D<W> k) noexcept {
  const D<W> sum = k + splat<W>(kShifter);
  return (M<W>)sum - (M<W>)splat<W>(kShifter);
}
// C++'s conversion of a double to an integer (truncation towards zero), as a double, for
// |x| < 2^51.
template <int W>
[[gnu::always_inline]] inline D<W> truncate(D<W> x) noexcept {
  const D<W> n = round_to_integer<W>(x), zero = splat<W>(0.0), one = splat<W>(1.0);
  return select<W>((x >= zero) & (n > x), n - one, select<W>((x < zero) & (n < x), n + one, n));
}

// 1 - e^x for x <= 0 (so -expm1(x)), to within 2 units in the last place of the result
// (tests/base/lane_math_test.cpp checks this against std::expm1), by the usual reduction
// x = k ln 2 + r, |r| <= ln 2 / 2, and the Taylor polynomial of e^r - 1 to degree 13
// (its remainder is below 5e-18 there), evaluated by Estrin's scheme. The result is
// (1 - 2^k) - 2^k p(r): for k = 0 exactly -p(r), so small arguments keep their relative
// accuracy; below -708 the result is 1 (the true value rounds to 1 from about -37.5 on). NaN gives NaN. docs/formulas.md,
// "The exponential of the opacity law".
template <int W>
[[gnu::always_inline]] inline D<W> one_minus_exp(D<W> x) noexcept {
  const D<W> lo = splat<W>(-708.0);
  const M<W> nan = x != x;
  const D<W> input = x;
  x = select<W>(nan, splat<W>(0.0), x);
  x = select<W>(x < lo, lo, x);
  x = select<W>(x > splat<W>(0.0), splat<W>(0.0), x);
  const D<W> k = round_to_integer<W>(x * splat<W>(1.4426950408889634));  // round(x / ln 2)
  // ln 2 in two parts (fdlibm's): k * ln2_hi is exact for |k| < 2^11.
  const D<W> r = (x - k * splat<W>(6.93147180369123816490e-01)) - k * splat<W>(1.90821492927058770002e-10);
  // Estrin's scheme (pairs, then pairs of pairs) rather than Horner's: the same degree with
  // a dependency chain a third as long, so that neighbouring lanes' work overlaps.
  const D<W> r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const D<W> p23 = splat<W>(1.0 / 2.0) + r * splat<W>(1.0 / 6.0);
  const D<W> p45 = splat<W>(1.0 / 24.0) + r * splat<W>(1.0 / 120.0);
  const D<W> p67 = splat<W>(1.0 / 720.0) + r * splat<W>(1.0 / 5040.0);
  const D<W> p89 = splat<W>(1.0 / 40320.0) + r * splat<W>(1.0 / 362880.0);
  const D<W> p1011 = splat<W>(1.0 / 3628800.0) + r * splat<W>(1.0 / 39916800.0);
  const D<W> p1213 = splat<W>(1.0 / 479001600.0) + r * splat<W>(1.0 / 6227020800.0);
  const D<W> q2 = p23 + r2 * p45, q6 = p67 + r2 * p89, q10 = p1011 + r2 * p1213;
  const D<W> q = (q2 + r4 * q6) + r8 * q10;  // sum of r^(n-2) / n!, n = 2..13
  const D<W> p = r + r2 * q;  // e^r - 1
  // 2^k from its exponent bits (k >= -1022 here).
  const M<W> bits = (integer_bits<W>(k) + 1023) << 52;
  const D<W> scale = (D<W>)bits;  // a vector cast keeps the bits
  const D<W> result = (splat<W>(1.0) - scale) - scale * p;
  return select<W>(nan, input, result);
}

}  // namespace
}  // namespace dvrdiff::lanes
