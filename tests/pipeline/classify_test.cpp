// Classification against the formulas of Levoy 1988 as [KWP] Tables 10-13 use them.
#include <gtest/gtest.h>

#include "pipeline/camera.hpp"
#include "pipeline/classify.hpp"
#include "pipeline/composite.hpp"

namespace dvrdiff {
namespace {

Spec spec_with_surface(const SurfaceSpec& surface) {
  Spec s = default_spec();
  s.classification.surface = surface;
  return s;
}

TEST(PiecewiseLinear, InterpolatesStepsAndClampsAtTheEnds) {
  const PiecewiseLinear f({0, 10, 10, 20}, {0, 1, 3, 5});
  EXPECT_EQ(f(-5), 0);
  EXPECT_DOUBLE_EQ(f(5), 0.5);
  EXPECT_EQ(f(10), 3);  // at a step the right point wins
  EXPECT_DOUBLE_EQ(f(15), 4);
  EXPECT_EQ(f(25), 5);
  EXPECT_TRUE(PiecewiseLinear({0, 5, 9}, {0, 0, 1}).zero_on(0, 5));
  EXPECT_FALSE(PiecewiseLinear({0, 5, 9}, {0, 0, 1}).zero_on(0, 5.5));
  EXPECT_FALSE(PiecewiseLinear({0, 5, 5, 9}, {0, 0, 1, 1}).zero_on(4, 6));
}

// Table 13 on the n = 4 ramp (gradient magnitude 85 in index units): docs/formulas.md §1.6.
TEST(Classify, IsoValueContourMatchesLevoy) {
  SurfaceSpec iso;
  iso.type = SurfaceType::IsoValue;
  iso.contours = {{100, 0.7, 0.45}};
  iso.color = {1, 1, 1};
  const Classifier c(spec_with_surface(iso));
  EXPECT_TRUE(c.needs_gradient_magnitude());
  EXPECT_NEAR(c.classify(100, 85).a, 0.45, 1e-7);
  EXPECT_NEAR(c.classify(85, 85).a, 0.336555, 1e-6);
  EXPECT_NEAR(c.classify(120, 85).a, 0.298739, 1e-6);
  EXPECT_NEAR(c.classify(60, 85).a, 0.147479, 1e-6);
  EXPECT_NEAR(c.classify(40.5, 85).a, 0.0, 1e-7);
  EXPECT_EQ(c.classify(30, 85).a, 0.0f);
  // Zero gradient: only the iso-value itself.
  EXPECT_NEAR(c.classify(100, 0).a, 0.45, 1e-7);
  EXPECT_EQ(c.classify(100.5, 0).a, 0.0f);
  // Twice the gradient (no 1/2 in CENTDIFF) doubles the slab: 0.45 (1 - 15/119).
  EXPECT_NEAR(c.classify(85, 170).a, 0.45 * (1 - 15.0 / 119.0), 1e-6);
}

// Table 11: region boundaries (0, 0), (126, 0), (127, 0.45), (255, 0.45) times G(|grad f|).
TEST(Classify, RegionBoundaryMatchesLevoy) {
  SurfaceSpec rb;
  rb.type = SurfaceType::RegionBoundary;
  rb.boundaries = {{0, 0, {0, 0, 0}}, {126, 0, {0, 0, 0}}, {127, 0.45, {1, 1, 1}}, {255, 0.45, {1, 1, 1}}};
  Spec s = spec_with_surface(rb);
  s.classification.gradient_scaling = {{0, 0}, {85, 1}};
  const Classifier c(s);
  EXPECT_EQ(c.classify(100, 85).a, 0.0f);
  EXPECT_NEAR(c.classify(126.5, 85).a, 0.225, 1e-7);
  EXPECT_NEAR(c.classify(200, 85).a, 0.45, 1e-7);
  EXPECT_NEAR(c.classify(200, 42.5).a, 0.225, 1e-7);
  EXPECT_NEAR(c.classify(255, 85).a, 0.45, 1e-7);  // the last boundary keeps its opacity
  EXPECT_EQ(c.classify(256, 85).a, 0.0f);          // beyond f_vN: transparent
  EXPECT_NEAR(c.classify(126.5, 85).r, 0.5, 1e-7);
  EXPECT_TRUE(c.transparent_on(0, 126));
  EXPECT_FALSE(c.transparent_on(0, 126.5));
}

// Table 10: binary 127..255, colour 1.0, opacity 0.45 (closed range).
TEST(Classify, BinaryAndCombinations) {
  SurfaceSpec bin;
  bin.type = SurfaceType::Binary;
  bin.range = {127, 255};
  bin.opacity = 0.45;
  Spec s = spec_with_surface(bin);
  const Classifier replace(s);
  EXPECT_FALSE(replace.needs_gradient_magnitude());
  EXPECT_EQ(replace.classify(126.9, 0).a, 0.0f);
  EXPECT_NEAR(replace.classify(127, 0).a, 0.45, 1e-7);
  EXPECT_NEAR(replace.classify(255, 0).r, 1.0, 1e-7);
  EXPECT_TRUE(replace.transparent_on(0, 126));
  s.classification.combine = SurfaceCombine::Multiply;
  const Classifier multiply(s);
  // Transfer function at 255: red (1, 0, 0), opacity 0.8; times the surface's 0.45.
  const Material m = multiply.classify(255, 0);
  EXPECT_NEAR(m.a, 0.8 * 0.45, 1e-7);
  EXPECT_NEAR(m.r, 1.0, 1e-7);
  EXPECT_NEAR(m.g, 0.0, 1e-7);
}

TEST(Classify, AssociativeTransferFunctionKeepsItsColours) {
  Spec s = default_spec();
  s.classification.color_domain = ColorDomain::Associative;
  const Classifier c(s);
  EXPECT_TRUE(c.output_associated());
  EXPECT_NEAR(c.classify(255, 0).r, 1.0, 1e-7);  // as the table gives it
  s.classification.color_domain = ColorDomain::NonAssociative;
  EXPECT_FALSE(Classifier(s).output_associated());
}

TEST(Composite, IntervalRules) {
  IntervalRule rule;
  rule.integration = ColorIntegration::Integrated;
  rule.correction = OpacityCorrection::Power;
  const Material red{1, 0, 0, 0.5f}, blue{0, 0, 1, 0.5f};
  Contribution c = rule(red, blue, 2.0);
  EXPECT_NEAR(c.alpha, 0.75, 1e-12);
  EXPECT_NEAR(c.r, 0.75, 1e-12);  // C alpha(len) for an unassociated colour
  rule.averaging = true;
  c = rule(red, blue, 1.0);
  EXPECT_NEAR(c.alpha, 0.5, 1e-12);
  EXPECT_NEAR(c.r, 0.25, 1e-12);
  EXPECT_NEAR(c.b, 0.25, 1e-12);
  // DISC: Eq. 4 multiplies the colour by alpha, Eq. 3 takes it as associated.
  IntervalRule disc;
  disc.integration = ColorIntegration::Discrete;
  disc.equation_associated = false;
  EXPECT_NEAR(disc(red, red, 5.0).r, 0.5, 1e-12);
  disc.equation_associated = true;
  EXPECT_NEAR(disc(red, red, 5.0).r, 1.0, 1e-12);
  EXPECT_NEAR(disc(red, red, 5.0).alpha, 0.5, 1e-12);
  // Two samples, red then blue, alpha 1/2 each: (0.5, 0, 0.25), alpha 0.75 (formulas 5).
  FrontToBack<double, false> acc;
  IntervalRule nas = disc;
  nas.equation_associated = false;
  acc.add(nas(red, red, 1));
  acc.add(nas(blue, blue, 1));
  EXPECT_NEAR(acc.r, 0.5, 1e-12);
  EXPECT_NEAR(acc.b, 0.25, 1e-12);
  EXPECT_NEAR(acc.a, 0.75, 1e-12);
}

TEST(Camera, DefaultViewLooksAtTheFrontFaceWithXToTheRight) {
  const Volume v({3, 3, 3}, std::vector<float>(27, 0.0f));
  const Camera cam(default_spec().view, grid_box(v), 256, 256);
  const Ray centre = cam.ray(128.0, 128.0);
  EXPECT_NEAR(centre.origin[0], 1.0, 1e-12);
  EXPECT_NEAR(centre.origin[1], 1.0, 1e-12);
  EXPECT_NEAR(centre.direction[2], -1.0, 1e-12);
  const Ray left = cam.ray(0.5, 128.0), top = cam.ray(128.0, 0.5);
  EXPECT_NEAR(left.origin[0], 2.0 / 512.0, 1e-12);  // pixel 0's centre, x increasing rightwards
  EXPECT_NEAR(top.origin[1], 2.0 - 2.0 / 512.0, 1e-12);  // row 0 at the top
  ViewSpec p = default_spec().view;
  p.projection = Projection::Perspective;
  const Camera persp(p, grid_box(v), 100, 50);
  const Ray corner = persp.ray(0.0, 0.0);
  EXPECT_NEAR(corner.origin[2], 1.0 + 2.0 * 2.0, 1e-12);
  const double len = std::sqrt(corner.direction[0] * corner.direction[0] +
                               corner.direction[1] * corner.direction[1] +
                               corner.direction[2] * corner.direction[2]);
  EXPECT_NEAR(len, 1.0, 1e-12);
  // Vertical half-angle 15 degrees at the top edge.
  const Ray top_mid = persp.ray(50.0, 0.0);
  EXPECT_NEAR(std::atan2(top_mid.direction[1], -top_mid.direction[2]) * 180 / M_PI, 15.0, 1e-9);
}

}  // namespace
}  // namespace dvrdiff
