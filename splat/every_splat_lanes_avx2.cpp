// The every-splat lane kernels built for AVX2 (4 lanes); run only where
// __builtin_cpu_supports("avx2") holds (every_splat_lanes.cpp). Built with -mavx2 and
// without FMA, so that each lane rounds as the baseline kernels do.
#include "splat/every_splat_lanes_impl.hpp"

namespace dvrdiff::splat::lanes {

Kernel pick_avx2(bool perspective, bool power, bool associated, bool single) {
  return pick<4>(perspective, power, associated, single);
}

}  // namespace dvrdiff::splat::lanes
