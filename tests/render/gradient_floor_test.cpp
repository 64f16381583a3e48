// Fig. 12's A - C: where the derivative filter is CENTDIFF's own function (Teem's tmf:1,0,1,
// the linear first-derivative filter), the two gradients differ only by rounding residues
// inside the checkerboard, which the shader's gradient floor takes as zero: the images are
// the same bit for bit, in the ray caster and in both object-order renderers. (The
// object-order renderers take gradients at grid points, where the residue is exactly 0;
// the ray caster's samples between grid points have residues up to 1.4e-14, and without
// the floor |A - C| reaches 0.118 there.) A genuine difference of filter (cubic, tmf:1,1,4)
// still shows.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "specs/presets.hpp"
#include "render/render.hpp"

namespace dvrdiff {
namespace {

bool same_bits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) == 0;
}

double max_difference(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i) {
    const Rgba &p = a.pixels()[i], &q = b.pixels()[i];
    for (float d : {p.r - q.r, p.g - q.g, p.b - q.b, p.a - q.a}) m = std::max(m, double(std::abs(d)));
  }
  return m;
}

// fig12's scene (studies/fig12.json) at 48 x 48 under `preset`'s engine.
Spec fig12(const std::string& preset, const std::string& gradient) {
  std::vector<std::string> sets = {
      R"(scene.volume={"generator":"checkerboard","n":7,"d":1,"low":0,"high":255})",
      "image.width=48", "image.height=48", "pipeline_order=DATA",
      R"(classification.surface={"type":"RB","boundaries":[{"value":0,"opacity":0.1,"color":[0.6,0.25,0.2]},)"
      R"({"value":127.5,"opacity":0.2,"color":[1,0.95,0.8]},{"value":255,"opacity":0.1,"color":[0.6,0.25,0.2]}]})",
      "classification.combine=replace", "classification.gradient_scaling=[[0,0.5],[255,1]]",
      "classification.gradient_scaling_target=opacity", "color_lighting.lighting=phong",
      "gradient=" + gradient};
  if (preset == "levoy")
    for (const char* s : {"reconstruction.sampling.pattern=REG", "reconstruction.sampling.step=0.1",
                          "color_lighting.integration=INTEG", "color_lighting.composite_color=AVERAGING",
                          "reconstruction.termination=1"})
      sets.push_back(s);
  return load_spec(preset, sets);
}

const char* kCentdiff = R"({"method":"CENTDIFF"})";
const char* kLinearFilter = R"({"method":"FILTER","continuity":0,"ef":1})";
const char* kCubicFilter = R"({"method":"FILTER","continuity":1,"ef":4})";

class Fig12AMinusC : public ::testing::TestWithParam<const char*> {};

TEST_P(Fig12AMinusC, IsExactlyZeroAndTheCubicFilterStillDiffers) {
  RenderOptions o;
  o.records = true;
  const Frame a = render(fig12(GetParam(), kCentdiff), o);
  const Frame c = render(fig12(GetParam(), kLinearFilter), o);
  const Frame d = render(fig12(GetParam(), kCubicFilter), o);
  EXPECT_TRUE(same_bits(a.image, c.image)) << GetParam() << ": max |A - C| " << max_difference(a.image, c.image);
  ASSERT_TRUE(a.records && c.records);
  EXPECT_TRUE(bitwise_equal(*a.records, *c.records)) << GetParam();
  EXPECT_GT(max_difference(a.image, d.image), 1e-3) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Engines, Fig12AMinusC, ::testing::Values("levoy", "splatting", "coherent-projection"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace dvrdiff
