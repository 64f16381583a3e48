// The scalar forms of the lane arithmetic (base/lane_math_impl.hpp), for loops that must
// give the same bits as the SIMD kernels built on it.
#pragma once

namespace dvrdiff {

// 1 - e^x for x <= 0 (-expm1(x)), within 2 units in the last place; the same bits as every
// lane of lanes::one_minus_exp. Positive x is taken as 0; NaN gives NaN.
double one_minus_exp(double x) noexcept;

}  // namespace dvrdiff
