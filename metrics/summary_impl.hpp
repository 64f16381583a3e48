// The one summary loop (min, max, mean over the defined values) behind every summarize().
#pragma once

#include <algorithm>
#include <span>

#include "metrics/metrics.hpp"

namespace dvrdiff::metrics::detail {

template <class T, class Defined>
Summary summarize_where(std::span<const T> values, Defined defined) noexcept {
  Summary s;
  double sum = 0;
  for (const T v : values) {
    if (!defined(v)) continue;
    if (s.count == 0) s.min = s.max = double(v);
    s.min = std::min(s.min, double(v));
    s.max = std::max(s.max, double(v));
    sum += double(v);
    ++s.count;
  }
  if (s.count) s.mean = sum / double(s.count);
  return s;
}

}  // namespace dvrdiff::metrics::detail
