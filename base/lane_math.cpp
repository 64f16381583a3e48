#include "base/lane_math.hpp"

#include "base/lane_math_impl.hpp"

namespace dvrdiff {

double one_minus_exp(double x) noexcept {
  lanes::D<1> v;
  v[0] = x;
  return lanes::one_minus_exp<1>(v)[0];
}

}  // namespace dvrdiff
