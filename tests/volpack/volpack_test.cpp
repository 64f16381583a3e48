// VolPack driven from a spec, against the exact slab law, against our ray caster (an
// independent renderer of the same spec) on a blob's position and on brainsmall, and its
// refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "specs/presets.hpp"
#include "data/volume_file.hpp"
#include "raycast/raycaster.hpp"
#include "volpack/volpack.hpp"

namespace dvrdiff {
namespace {

// levoy without surfaces: COLOR, DISC, SINGLE, NAS, no opacity correction.
Spec peer_spec(int size) {
  Spec s = preset_spec("levoy");
  s.classification.surface.type = SurfaceType::None;
  s.classification.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  s.image.width = s.image.height = size;
  return s;
}

struct Centroid {
  double x = 0, y = 0, mass = 0;
};
Centroid centroid(const Image& image) {
  Centroid c;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const double a = image.at(x, y).a;
      c.x += a * (x + 0.5);
      c.y += a * (y + 0.5);
      c.mass += a;
    }
  c.x /= c.mass;
  c.y /= c.mass;
  return c;
}

TEST(VolPack, ConstantSlabFollowsTheProductOfSliceOpacities) {
  // 16 slices of opacity 0.2 along the view: 1 - 0.8^16 in the interior, as our ray caster
  // (16 samples at unit step over the 15-voxel chord) also gives. VolPack keeps voxel
  // opacities in 8 bits, so the opacity is one that 8 bits hold exactly (51 / 255).
  const Volume v({32, 32, 16}, std::vector<float>(32 * 32 * 16, 200.0f));
  Spec s = peer_spec(64);
  s.classification.opacity = {{0, 0.2}, {255, 0.2}};
  s.view.parallel_extent = 1.0;
  for (volpack::Mode mode : {volpack::Mode::Raw, volpack::Mode::Classified}) {
    const Frame f = volpack::render(s, v, mode);
    const double expected = 1.0 - std::pow(0.8, 16);
    for (int y = 24; y < 40; ++y)
      for (int x = 24; x < 40; ++x) {
        ASSERT_NEAR(f.image.at(x, y).a, expected, 1.5 / 255) << x << "," << y;
        ASSERT_NEAR(f.image.at(x, y).r, expected, 1.5 / 255);
      }
  }
  const Frame ours = raycast::render(s, v, {});
  EXPECT_NEAR(ours.image.at(32, 32).a, 1.0 - std::pow(0.8, 16), 1e-5);
}

TEST(VolPack, ABlobLandsOnTheSamePixelsAsInTheRayCaster) {
  // A 3^3 blob off-centre in a 64 x 48 x 40 volume; VolPack's n/2 voxel origin and its
  // half-pixel sampling are mapped onto our pixel centres, so the centroids agree.
  const Dims n{64, 48, 40};
  std::vector<float> values(std::size_t(n[0] * n[1] * n[2]), 0.0f);
  for (int k = 9; k <= 11; ++k)
    for (int j = 29; j <= 31; ++j)
      for (int i = 14; i <= 16; ++i) values[std::size_t(i + n[0] * (j + n[1] * k))] = 255.0f;
  const Volume v(n, std::move(values));
  Spec s = peer_spec(128);
  s.classification.opacity = {{0, 0}, {255, 0.5}};
  s.reconstruction.termination = 1.0;
  for (bool oblique : {false, true}) {
    if (oblique) {
      s.view.eye = {0.5 - 2.0 * 0.469846, 0.5 + 2.0 * 0.342020, 0.5 + 2.0 * 0.813798};
      s.view.up = {0.171010, 0.939693, -0.296198};
    }
    const Centroid vp = centroid(volpack::render(s, v, volpack::Mode::Raw).image);
    const Centroid ours = centroid(raycast::render(s, v, {}).image);
    EXPECT_NEAR(vp.x, ours.x, 0.25) << (oblique ? "oblique" : "front");
    EXPECT_NEAR(vp.y, ours.y, 0.25) << (oblique ? "oblique" : "front");
    EXPECT_GT(vp.mass, 1.0);
    std::printf("blob centroid: VolPack (%.3f, %.3f), ray caster (%.3f, %.3f)\n", vp.x, vp.y, ours.x, ours.y);
  }
}

TEST(VolPack, BrainsmallAgreesWithTheRayCaster) {
  const char* path = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not installed";
  FileParams file;
  file.path = path;
  const Volume v = data::read_volume(file);
  Spec s = peer_spec(128);
  s.classification.opacity = {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}};
  s.reconstruction.termination = 0.95;
  s.view.parallel_extent = 128.0 / 127.0;
  const Frame raw = volpack::render(s, v, volpack::Mode::Raw);
  const Frame classified = volpack::render(s, v, volpack::Mode::Classified);
  const Frame ours = raycast::render(s, v, {});
  double diff_modes = 0, diff_ours = 0, mass = 0;
  for (std::size_t i = 0; i < raw.image.pixel_count(); ++i) {
    diff_modes = std::max(diff_modes, double(std::fabs(raw.image.pixels()[i].a - classified.image.pixels()[i].a)));
    diff_ours += std::fabs(raw.image.pixels()[i].a - ours.image.pixels()[i].a);
    mass += ours.image.pixels()[i].a;
  }
  diff_ours /= double(raw.image.pixel_count());
  std::printf("brainsmall 128^2: mean abs alpha diff VolPack raw vs ray caster %.4f, raw vs classified max %.4f\n", diff_ours, diff_modes);
  EXPECT_LE(diff_modes, 2.0 / 255);
  EXPECT_GT(mass / double(raw.image.pixel_count()), 0.1) << "the head is visible";
  EXPECT_LT(diff_ours, 0.02) << "mean |alpha difference| VolPack raw vs ray caster";
}

TEST(VolPack, RefusesWhatItCannotRender) {
  const Volume v({8, 8, 8}, std::vector<float>(512, 10.0f));
  Spec s = peer_spec(16);
  s.view.projection = Projection::Perspective;
  try {
    volpack::render(s, v, volpack::Mode::Raw);
    FAIL() << "perspective was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Spec);
    EXPECT_NE(std::string(e.what()).find("view.projection"), std::string::npos) << e.what();
  }
  s = peer_spec(16);
  const Volume wide({8, 8, 8}, std::vector<float>(512, 1000.0f));
  EXPECT_THROW(volpack::render(s, wide, volpack::Mode::Raw), Error);
  s.classification.surface.type = SurfaceType::IsoValue;
  EXPECT_THROW(volpack::render(s, v, volpack::Mode::Raw), Error);
}

}  // namespace
}  // namespace dvrdiff
