// render/advice.hpp: the warnings about a spec's meaning and its fit to a volume, and
// --fit-tf's mapping of the classification onto the volume's values.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "render/advice.hpp"

namespace dvrdiff {
namespace {

// n x 10 x 10 samples with the values 0 .. 100 n - 1 in storage order (x fastest).
Volume ramp(std::int64_t n = 10) {
  std::vector<float> v(std::size_t(n) * 100);
  std::iota(v.begin(), v.end(), 0.0f);
  return Volume({n, 10, 10}, std::move(v));
}

TEST(Advice, ValuesAreSummarisedByNearestRank) {
  const ValueSummary s = summarize_values(ramp());
  EXPECT_EQ(s.finite, 1000u);
  EXPECT_EQ(s.min, 0);
  EXPECT_EQ(s.max, 999);
  EXPECT_EQ(s.p1, 9);    // floor(0.01 * 999)
  EXPECT_EQ(s.p50, 499);
  EXPECT_EQ(s.p99, 989);
  EXPECT_EQ(s.describe(), "range 0 .. 999, p1 9, p50 499, p99 989");
}

TEST(Advice, AnAssociatedColourAboveItsOpacityIsNamed) {
  Spec s = preset_spec("splatting");  // AS, colour 1 at value 0 where the opacity is 0.1
  auto a = advise(s);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].key, "classification.color");
  EXPECT_NE(a[0].text.find("colour 1 above its opacity 0.1 at value 0"), std::string::npos) << a[0].text;
  EXPECT_NE(a[0].text.find("classification.color_domain=NAS"), std::string::npos) << a[0].text;
  // The same colours unassociated, an opacity-weighted map, or an emission-only medium: nothing.
  s.classification.color_domain = ColorDomain::NonAssociative;
  EXPECT_TRUE(advise(s).empty());
  s.classification.color_domain = ColorDomain::Associative;
  s.classification.opacity = {{0, 0.1}, {255, 0.8}};
  s.classification.color = {{0, 0.1, 0.1, 0.1}, {255, 0.8, 0, 0}};
  EXPECT_TRUE(advise(s).empty());
  // Above the opacity between the points only where a colour point is: at value 100 the
  // opacity is 0.1 + 0.7 * 100 / 255 = 0.3745, the colour 0.5.
  s.classification.color = {{0, 0.1, 0.1, 0.1}, {100, 0.5, 0, 0}, {255, 0.8, 0, 0}};
  a = advise(s);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].text.find("colour 0.5 above its opacity 0.37451 at value 100"), std::string::npos) << a[0].text;
  s.optical_model = OpticalModel::Emission;
  EXPECT_TRUE(advise(s).empty());
}

TEST(Advice, ZeroOrScarceOpacityOverTheVolumeIsNamedWithItsValues) {
  const Volume v = ramp();
  Spec s = preset_spec("coherent-projection");  // no surface
  s.classification.opacity = {{0, 0}, {1000, 0}, {1001, 1}};
  auto a = advise(s, v);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].key, "classification.opacity");
  EXPECT_NE(a[0].text.find("opacity is 0 at every sample"), std::string::npos) << a[0].text;
  EXPECT_NE(a[0].text.find("range 0 .. 999, p1 9"), std::string::npos) << a[0].text;
  // Above 0 at 999 alone: 1 sample of 1000 is 0.1 %, not below it; of 2000, it is.
  s.classification.opacity = {{0, 0}, {998.5, 0}, {999, 1}, {1000, 0}};
  EXPECT_TRUE(advise(s, v).empty());
  const Volume wide = ramp(20);
  a = advise(s, wide);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].text.find("only 1 of 2000 samples (0.05 %)"), std::string::npos) << a[0].text;
  // A binary surface over [2000, 3000]: nothing; an iso-value contour at 2000: no cell
  // crosses it; at 500.5 the cells between 500 and 501 (and 490 .. 510 along y, 400 .. 600
  // along z) do.
  s.classification.surface.type = SurfaceType::Binary;
  s.classification.surface.range = {2000, 3000};
  a = advise(s, v);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].key, "classification.surface");
  s.classification.surface.type = SurfaceType::IsoValue;
  s.classification.surface.contours = {{2000, 1, 1}};
  a = advise(s, v);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].key, "classification.surface.contours");
  EXPECT_NE(a[0].text.find("no cell of the volume crosses"), std::string::npos) << a[0].text;
  s.classification.surface.contours = {{500.5, 1, 1}};
  EXPECT_TRUE(advise(s, v).empty());
}

TEST(Advice, FittingMapsEveryClassificationValueLinearly) {
  const ValueSummary values = summarize_values(ramp());
  Spec s = preset_spec("voltx");  // BIN surface over [128, 255], transfer function 0 .. 255
  s.classification.gradient_scaling = {{0, 0}, {51, 1}};
  const std::string what = fit_transfer_function(s, values, FitMode::Percentiles);
  EXPECT_EQ(what, "classification values 0 .. 255 mapped onto 9 .. 989 (the volume's p1 .. p99)");
  const double k = (989.0 - 9.0) / 255.0;
  EXPECT_DOUBLE_EQ(s.classification.opacity.front()[0], 9);
  EXPECT_DOUBLE_EQ(s.classification.opacity.back()[0], 989);
  EXPECT_DOUBLE_EQ(s.classification.color.back()[0], 989);
  EXPECT_DOUBLE_EQ(s.classification.surface.range[0], 9 + 128 * k);
  EXPECT_DOUBLE_EQ(s.classification.surface.range[1], 989);
  EXPECT_DOUBLE_EQ(s.classification.gradient_scaling[1][0], 51 * k);
  EXPECT_DOUBLE_EQ(s.classification.opacity.back()[1], 0.8);  // opacities stay
  Spec r = preset_spec("levoy");  // ISO contour at 127.5
  fit_transfer_function(r, values, FitMode::Range);
  EXPECT_DOUBLE_EQ(r.classification.surface.contours[0].value, 127.5 * 999.0 / 255.0);
  // Nothing to map from, or onto.
  Spec one = preset_spec("coherent-projection");
  one.classification.opacity = {{5, 0.5}};
  one.classification.color = {{5, 1, 1, 1}};
  EXPECT_THROW(fit_transfer_function(one, values, FitMode::Range), Error);
  ValueSummary flat;
  flat.finite = 10;
  flat.min = flat.max = flat.p1 = flat.p99 = 3;
  EXPECT_THROW(fit_transfer_function(r, flat, FitMode::Percentiles), Error);
  EXPECT_THROW(parse_fit_mode("p5", "--fit-tf"), Error);
}

}  // namespace
}  // namespace dvrdiff
