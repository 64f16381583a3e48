// The one render entry point dispatches on algorithm.engine and builds the spec's volume.
#include <gtest/gtest.h>

#include "core/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "render/render.hpp"
#include "splat/splat.hpp"

namespace dvrdiff {
namespace {

Spec small(const std::string& preset) {
  return load_spec(preset, {"image.width=32", "image.height=32"});
}

TEST(Render, DispatchesToTheEngineTheSpecNames) {
  for (const char* preset : {"levoy", "coherent-projection", "splatting"}) {
    SCOPED_TRACE(preset);
    const Spec spec = small(preset);
    const Volume volume = data::make_volume(spec.scene.volume);
    const Frame direct = spec.algorithm.engine == Engine::Raycast
                             ? raycast::render(spec, volume, {})
                             : splat::render(spec, volume, {});
    const Frame via = render(spec);
    ASSERT_EQ(via.image.pixel_count(), direct.image.pixel_count());
    double sum = 0;
    for (std::size_t i = 0; i < via.image.pixel_count(); ++i) {
      const Rgba& a = via.image.pixels()[i];
      const Rgba& b = direct.image.pixels()[i];
      ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a) << "pixel " << i;
      sum += a.a;
    }
    EXPECT_GT(sum, 0.0) << "the default checkerboard is not all transparent";
  }
}

}  // namespace
}  // namespace dvrdiff
