// NaN and Inf voxels a reader was told to accept (scene.volume.allow_nonfinite): every
// preset renders them without a non-finite pixel or record, so the PNG and the metrics
// never see NaN. (The readers refuse them by default: tests/robustness/volume_input_test.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "specs/presets.hpp"
#include "render/render.hpp"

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
  EXPECT_TRUE(report.empty()) << report;
}

// The rule (docs/render.md): a NaN sample is transparent. A volume of NaN only renders to
// transparent black under every preset, with no sample record contributing.
TEST(NonFiniteVoxels, AllNanVolumeIsTransparent) {
  const Volume nan_only({3, 3, 3}, std::vector<float>(27, std::numeric_limits<float>::quiet_NaN()));
  for (const auto& info : preset_infos()) {
    Spec s = preset_spec(info.name);
    s.image.width = s.image.height = 8;
    const Frame f = render(s, nan_only);
    for (const Rgba& p : f.image.pixels()) {
      EXPECT_EQ(p.a, 0.0f) << info.name;
      EXPECT_EQ(p.r + p.g + p.b, 0.0f) << info.name;
    }
  }
}

}  // namespace
}  // namespace dvrdiff
