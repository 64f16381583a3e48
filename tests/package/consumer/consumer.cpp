// Calls into every module of the installed package through dvrdiff::dvrdiff, so that the
// link proves each library and its dependencies are found: prints the version, the number
// of presets and what two tiny renderings (one per engine) and their comparison give.
#include <cstdio>

#include "specs/presets.hpp"
#include "base/version.hpp"
#include "data/generators.hpp"
#include "footprints/gaussian.hpp"
#include "io/exr.hpp"
#include "metrics/metrics.hpp"
#include "render/render.hpp"

int main() {
  using namespace dvrdiff;
  const Volume volume = data::checkerboard(3, 1, 0, 255);
  const footprints::Gaussian g{0.7, 2.0};
  Frame frames[2];
  const char* presets[2] = {"levoy", "splatting"};
  for (int i = 0; i < 2; ++i) {
    Spec spec = preset_spec(presets[i]);
    spec.image.width = spec.image.height = 8;
    validate(spec);
    frames[i] = render(spec, volume);
  }
  const metrics::ImageComparison c = metrics::compare_images(frames[0].image, frames[1].image);
  std::printf("dvrdiff %s (writer %s): %zu presets, footprint integral %.6f, "
              "levoy vs splatting MAE(grey) %.6f\n",
              kVersion, io::writer_version(), preset_infos().size(), g.integral(),
              c[metrics::Channel::Grey].mae);
  return 0;
}
