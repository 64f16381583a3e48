// The shader's gradient floor: gradients at or below zero_gradient_floor shade as zero
// (ambient only); anything above it is a direction and is lit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "specs/presets.hpp"
#include "pipeline/shading.hpp"
#include "model/volume.hpp"

namespace dvrdiff {
namespace {

Spec phong_spec() {
  Spec s = default_spec();
  s.color_lighting.lighting.model = LightingModel::Phong;
  s.color_lighting.lighting.ambient = 0.3;
  s.color_lighting.lighting.diffuse = 0.6;
  s.color_lighting.lighting.specular = 0.3;
  return s;
}

const Material kWhite{1, 1, 1, 0.5f};
constexpr std::array<double, 3> kView{0, 0, 1};  // rays along +z: the headlight faces -z

float lit_red(const Shader& s, const Vec3f& g) { return s.shade(kWhite, false, g, 0.0).r; }

TEST(ZeroGradientFloor, IsTheRelativeThresholdTimesRangeOverTheSmallestSpacing) {
  const Volume v({2, 2, 2}, std::vector<float>{0, 255, 0, 255, 0, 255, 0, 255}, {0.5, 2, 1});
  EXPECT_DOUBLE_EQ(zero_gradient_floor(v), kZeroGradientRelative * 255.0 / 0.5);
  const Volume rl = Volume::rectilinear({3, 2, 2}, std::vector<float>(12, 0.0f),
                                        {std::vector<double>{0, 1, 1.25}, {0, 1}, {0, 1}});
  EXPECT_EQ(zero_gradient_floor(rl), 0.0);  // constant data: no floor at all
  std::vector<float> ramp(12);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = float(i);
  const Volume rr = Volume::rectilinear({3, 2, 2}, ramp, {std::vector<double>{0, 1, 1.25}, {0, 1}, {0, 1}});
  EXPECT_DOUBLE_EQ(zero_gradient_floor(rr), kZeroGradientRelative * 11.0 / 0.25);  // the finest gap
}

TEST(ShaderGradientFloor, AtOrBelowTheFloorIsAmbientAboveItIsLit) {
  const double floor = kZeroGradientRelative * 255.0;  // 0-255 data, unit spacing
  const Shader s(phong_spec(), kView, floor);
  const float ambient = lit_red(s, {0, 0, 0});
  EXPECT_FLOAT_EQ(ambient, 0.3f);
  // A denormal, a double-precision residue and the floor itself: ambient, bit for bit.
  EXPECT_EQ(lit_red(s, {0, 0, std::numeric_limits<float>::denorm_min()}), ambient);
  EXPECT_EQ(lit_red(s, {0, 0, -3e-12f}), ambient);
  EXPECT_EQ(lit_red(s, {0, 0, -float(floor) * 0.999f}), ambient);
  // Just above it the direction counts: facing the light, fully lit.
  EXPECT_GT(lit_red(s, {0, 0, -float(floor) * 1.01f}), 0.8f);
  // Without a floor any non-zero gradient is a direction (the behaviour the floor changes).
  const Shader unfloored(phong_spec(), kView);
  EXPECT_GT(lit_red(unfloored, {0, 0, -3e-12f}), 0.8f);
  EXPECT_GT(lit_red(unfloored, {0, 0, -std::numeric_limits<float>::denorm_min()}), 0.8f);
}

TEST(ShaderGradientFloor, GenuineSmallGradientsOfSmoothDataStillShade) {
  // 0-255 data whose one bright voxel sets the range, elsewhere a smooth ramp rising by
  // 0.01 per voxel along z: 4e-5 of the range, 40 times the floor.
  const int n = 16;
  std::vector<float> v(std::size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v[std::size_t(i + n * (j + n * k))] = 0.01f * float(k);
  v.back() = 255.0f;
  const Volume data({n, n, n}, v);
  const double floor = zero_gradient_floor(data);
  EXPECT_DOUBLE_EQ(floor, kZeroGradientRelative * 255.0);
  const Shader s(phong_spec(), kView, floor);
  EXPECT_GT(lit_red(s, {0, 0, -0.01f}), 0.8f);
}

}  // namespace
}  // namespace dvrdiff
