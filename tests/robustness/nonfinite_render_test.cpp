// NaN and Inf voxels a reader was told to accept (scene.volume.allow_nonfinite): every
// preset renders them without a non-finite pixel or record, so the PNG and the metrics
// never see NaN. (The readers refuse them by default: tests/robustness/volume_input_test.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/presets.hpp"
#include "render/render.hpp"
#include "tests/robustness/known_bugs.hpp"

namespace dvrdiff {
namespace {

Volume with_nonfinite(float bad) {
  std::vector<float> v(27, 100.0f);
  for (int i = 0; i < 27; ++i) v[std::size_t(i)] = float(i % 2 ? 200 : 50);
  v[13] = bad;  // the centre
  return Volume({3, 3, 3}, std::move(v));
}

int nonfinite_pixels(const Frame& f) {
  int n = 0;
  for (const Rgba& p : f.image.pixels())
    n += !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a));
  return n;
}

TEST(NonFiniteVoxels, RenderToFinitePixels) {
  std::string report;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), INFINITY, -INFINITY})
    for (const auto& info : preset_infos()) {
      Spec s = preset_spec(info.name);
      s.image.width = s.image.height = 12;
      RenderOptions options;
      options.records = true;
      const Frame f = render(s, with_nonfinite(bad), options);
      const int n = nonfinite_pixels(f);
      if (n) report += std::string(info.name) + " (" + std::to_string(bad) + "): " + std::to_string(n) + " of 144 pixels; ";
    }
  if (!report.empty()) {
    DVRDIFF_KNOWN_BUG(
        "raycast/ and splat/: a NaN voxel accepted with scene.volume.allow_nonfinite makes the "
        "whole image NaN (every sample of a 3^3 volume interpolates the centre voxel, and "
        "0 * NaN = NaN), and an infinite one does for coherent projection; nothing defines what "
        "a non-finite sample renders as (transparent, or refused at render time): " + report);
    ADD_FAILURE() << report;
  }
}

}  // namespace
}  // namespace dvrdiff
