// The every-splat lane kernels for the x86-64 baseline (1, 2 and 4 lanes), and the choice
// between them and the AVX2 ones (every_splat_lanes_avx2.cpp).
#include "splat/every_splat_lanes.hpp"

#include "splat/every_splat_lanes_impl.hpp"

namespace dvrdiff::splat::lanes {

#ifdef DVRDIFF_HAVE_AVX2_KERNELS
Kernel pick_avx2(bool perspective, bool power, bool associated, bool single);  // every_splat_lanes_avx2.cpp
#endif

bool avx2_available() noexcept {
#ifdef DVRDIFF_HAVE_AVX2_KERNELS
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
#else
  return false;
#endif
}

Choice choose(int lanes, bool perspective, bool power, bool associated, bool single) {
  Choice c;
  if (lanes == 0) lanes = avx2_available() ? 4 : 2;
#ifdef DVRDIFF_HAVE_AVX2_KERNELS
  if (avx2_available() && lanes == 4) {
    c.kernel = pick_avx2(perspective, power, associated, single);
    c.lanes = lanes;
    c.isa = "avx2";
    return c;
  }
#endif
  c.isa = "baseline";
  c.lanes = lanes;
  switch (lanes) {
    case 1: c.kernel = pick<1>(perspective, power, associated, single); break;
    case 2: c.kernel = pick<2>(perspective, power, associated, single); break;
    case 4: c.kernel = pick<4>(perspective, power, associated, single); break;
    default: c.lanes = 0; break;
  }
  return c;
}

}  // namespace dvrdiff::splat::lanes
