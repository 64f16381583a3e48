// Pipeline orders and gradients in both object-order renderers: Phong shading and ISO / RB
// surface classification read gradients only where the plan needs them (the frame stats
// prove it), COLOR and COLOR_OW classify grid points once, and the results agree with the
// ray caster where the methods coincide.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "splat/engine_impl.hpp"
#include "splat/splat.hpp"
#include "tests/support/spec_fixtures.hpp"

namespace dvrdiff::splat {
namespace {

Spec lit(Spec s) {
  s.color_lighting.lighting.model = LightingModel::Phong;
  return s;
}

Spec iso(Spec s) {
  s.classification.surface.type = SurfaceType::IsoValue;
  s.classification.surface.contours = {{0.5, 1.5, 0.8}};
  s.classification.color_domain = ColorDomain::NonAssociative;
  return s;
}

Spec gaussian_spec() {
  Spec s = preset_spec("splatting");
  s.image.width = s.image.height = 32;
  s.view.eye = {1.3, 0.9, 2.4};
  s.classification.opacity = {{0, 0.0}, {0.45, 0.0}, {1, 0.4}};
  s.classification.color = {{0, 0, 0, 0}, {0.45, 0, 0, 0}, {1, 0.4, 0.3, 0.2}};
  return s;
}

Spec projection_spec() {
  Spec s = preset_spec("coherent-projection");
  s.image.width = s.image.height = 32;
  s.view.eye = {1.3, 0.9, 2.4};
  s.classification.opacity = {{0, 0.0}, {0.45, 0.0}, {1, 0.4}};
  s.classification.color = {{0, 1, 0.5, 0.2}, {1, 0.2, 0.6, 1}};
  return s;
}

bool images_near(const Image& a, const Image& b, double tolerance, double* worst = nullptr) {
  double w = 0;
  for (std::size_t p = 0; p < a.pixels().size(); ++p) {
    const Rgba x = a.pixels()[p], y = b.pixels()[p];
    w = std::max({w, double(std::fabs(x.r - y.r)), double(std::fabs(x.g - y.g)), double(std::fabs(x.b - y.b)),
                  double(std::fabs(x.a - y.a))});
  }
  if (worst) *worst = w;
  return w <= tolerance;
}

// The Plan principle for splats: no gradient unless shading or the classification reads
// one; then one per visible voxel (shading: voxels already known to be visible), or one per
// voxel whose value can be visible at some gradient magnitude (ISO).
TEST(SplatPipelines, GaussianSplattingComputesGradientsOnlyWhereNeeded) {
  const Volume v = data::marschner_lobb(13);
  const Spec plain = gaussian_spec();
  const Frame f = render(plain, v);
  EXPECT_EQ(f.stats.gradient_evaluations, 0u);
  EXPECT_GT(f.stats.samples, 0u);

  const Frame shaded = render(lit(plain), v);
  EXPECT_EQ(shaded.stats.gradient_evaluations, f.stats.samples);  // visible voxels only
  EXPECT_LT(shaded.stats.gradient_evaluations, std::uint64_t(v.sample_count()));
  double worst = 0;
  EXPECT_FALSE(images_near(f.image, shaded.image, 1e-3, &worst));  // lighting changes the colours ...
  for (std::size_t p = 0; p < f.image.pixels().size(); ++p)
    EXPECT_EQ(f.image.pixels()[p].a, shaded.image.pixels()[p].a);  // ... not the opacity

  const Frame surface = render(iso(plain), v);
  EXPECT_GT(surface.stats.gradient_evaluations, 0u);
  EXPECT_LE(surface.stats.gradient_evaluations, std::uint64_t(v.sample_count()));
  EXPECT_GT(surface.stats.samples, 0u);
}

// Splats are grid-point samples: COLOR and COLOR_OW classify (and shade) the same voxels
// as DATA, and only change how the colour is associated. Under INTEG every association
// composites to C alpha(l), so the three images agree (measured 1.5e-8; asserted 2e-6); the
// COLOR pipelines report their grid-point classification.
TEST(SplatPipelines, GaussianSplattingOrdersAgreeUnderInteg) {
  const Volume v = data::marschner_lobb(13);
  Spec s = lit(gaussian_spec());
  s.classification.color_domain = ColorDomain::NonAssociative;
  s.classification.color = {{0, 1, 0.5, 0.2}, {1, 0.2, 0.6, 1}};
  const Frame data = render(s, v);
  EXPECT_EQ(data.stats.voxels_classified, 0u);
  for (PipelineOrder order : {PipelineOrder::Color, PipelineOrder::ColorOpacityWeighted})
    for (bool sheets : {false, true}) {
      s.pipeline_order = order;
      s.reconstruction.footprint.sheet_buffer = sheets;
      const Frame f = render(s, v);
      EXPECT_EQ(f.stats.voxels_classified, std::uint64_t(v.sample_count()));
      if (!sheets) {
        double worst = 0;
        EXPECT_TRUE(images_near(f.image, data.image, 2e-6, &worst)) << worst;
      }
    }
}

TEST(SplatPipelines, CoherentProjectionComputesGradientsOnlyWhereNeeded) {
  const Volume v = data::marschner_lobb(9);
  const Spec plain = projection_spec();
  const Frame f = render(plain, v);
  EXPECT_EQ(f.stats.gradient_evaluations, 0u);
  EXPECT_EQ(f.stats.voxels_classified, 0u);

  const Frame shaded = render(lit(plain), v);  // DATA: at the polygons' entry and exit points
  EXPECT_GT(shaded.stats.gradient_evaluations, 0u);
  for (std::size_t p = 0; p < f.image.pixels().size(); ++p)
    EXPECT_EQ(f.image.pixels()[p].a, shaded.image.pixels()[p].a);

  Spec color = plain;
  color.pipeline_order = PipelineOrder::Color;
  const Frame pre = render(color, v);
  EXPECT_EQ(pre.stats.gradient_evaluations, 0u);
  EXPECT_EQ(pre.stats.voxels_classified, std::uint64_t(v.sample_count()));
  const Frame pre_lit = render(lit(color), v);  // one gradient per grid point
  EXPECT_EQ(pre_lit.stats.gradient_evaluations, std::uint64_t(v.sample_count()));

  const Frame surface = render(iso(plain), v);
  EXPECT_GT(surface.stats.gradient_evaluations, 0u);
  EXPECT_GT(surface.stats.intervals_composited, 0u);
}

Spec cell_face_ray_spec(const Spec& projection) { return test::cell_face_reference(projection); }

// COLOR and COLOR_OW: grid points classified once and interpolated trilinearly to the
// polygon vertices, then linearly across the polygons. With a transfer function linear in
// the data on a Ramp, COLOR's classified corners are linear in space, so the trilinear
// interpolant is linear, Gouraud interpolation is exact and cell projection equals CF ray
// casting of the same pipeline (measured 1.2e-7; asserted 2e-6), FB and BF. COLOR_OW
// interpolates alpha C, quadratic in the data: its opacity is still exact, its colour is
// the Gouraud approximation of a trilinear interpolant (measured 5.3e-4; asserted 2e-3).
TEST(SplatPipelines, CoherentProjectionColorPipelinesMatchCellFaceRayCasting) {
  const Volume v = data::ramp(6, RampAxis::XYZ, 0, 255);
  for (PipelineOrder order : {PipelineOrder::Color, PipelineOrder::ColorOpacityWeighted})
    for (CompositingDirection direction : {CompositingDirection::BackToFront, CompositingDirection::FrontToBack}) {
      Spec s = projection_spec();
      s.image.width = s.image.height = 40;
      s.pipeline_order = order;
      s.color_lighting.direction = direction;
      s.classification.opacity = {{0, 0.05}, {255, 0.6}};
      s.classification.color = {{0, 1, 0.2, 0.1}, {255, 0.1, 0.4, 0.9}};
      const Frame cp = render(s, v);
      const Frame ray = raycast::render(cell_face_ray_spec(s), v);
      double colour = 0, alpha = 0;
      for (std::size_t p = 0; p < cp.image.pixels().size(); ++p) {
        const Rgba x = cp.image.pixels()[p], y = ray.image.pixels()[p];
        colour = std::max({colour, double(std::fabs(x.r - y.r)), double(std::fabs(x.g - y.g)), double(std::fabs(x.b - y.b))});
        alpha = std::max(alpha, double(std::fabs(x.a - y.a)));
      }
      EXPECT_LT(alpha, 2e-6);
      EXPECT_LT(colour, order == PipelineOrder::Color ? 2e-6 : 2e-3);
    }
}

// Lighting in cell projection (DATA): scalar and gradient interpolated across each polygon
// from its vertices' entry and exit points, classified and shaded per pixel. On the Ramp
// the scalar is linear and the CENTDIFF gradient trilinear, and the lit images agree with
// lit CF ray casting to rounding (measured 6.0e-8; asserted 1e-6); on Marschner-Lobb the
// Gouraud approximation of the bilinear face values bounds it (measured 1.2e-2; asserted
// 3e-2).
TEST(SplatPipelines, CoherentProjectionLightingMatchesCellFaceRayCasting) {
  struct Case {
    Volume volume;
    std::vector<std::array<double, 2>> opacity;
    double tolerance;
  };
  const Case cases[] = {
      {data::ramp(7, RampAxis::XYZ, 0, 255), {{0, 0.05}, {255, 0.6}}, 1e-6},
      {data::marschner_lobb(11), {{0, 0.0}, {1, 0.5}}, 3e-2},
  };
  for (const Case& c : cases) {
    Spec s = lit(projection_spec());
    s.image.width = s.image.height = 40;
    s.classification.opacity = c.opacity;
    s.color_lighting.direction = CompositingDirection::FrontToBack;
    const Frame cp = render(s, c.volume);
    const Frame ray = raycast::render(cell_face_ray_spec(s), c.volume);
    double worst = 0;
    EXPECT_TRUE(images_near(cp.image, ray.image, c.tolerance, &worst)) << worst;
  }
}

// The splat renderer's per-voxel rule (the power law's logarithm taken once, 1 - e^x from
// one_minus_exp) is IntervalRule to within the exponential's 2 ulp (and what follows from
// them: colour products, the opacity's ratio), for both corrections, both colour
// associations and lengths around the unit; most results are the same bits.
TEST(SplatPipelines, SplatRuleIsTheIntervalRule) {
  auto near = [](double x, double y) { return x == y || std::fabs(x - y) <= 8 * 0x1p-52 * std::fabs(y); };
  std::size_t same = 0, all = 0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (OpacityCorrection correction : {OpacityCorrection::Power, OpacityCorrection::Exponential, OpacityCorrection::None})
    for (bool associated : {false, true}) {
      IntervalRule rule;
      rule.correction = correction;
      rule.colors_associated = associated;
      rule.unit = 0.75;
      for (int n = 0; n < 2000; ++n) {
        const float a = n % 7 == 0 ? 0.0f : n % 11 == 0 ? 1.0f : n % 13 == 0 ? 1e-9f : float(u(rng));
        const Material m{float(u(rng)) * a, float(u(rng)), 0.25f, a};
        const detail::SplatRule fast(rule, m);
        for (double length : {0.0, 1e-12, 0.75, 0.3 * u(rng), 5 * u(rng)}) {
          const Contribution x = fast(length), y = rule(m, m, length);
          EXPECT_TRUE(near(x.r, y.r)) << x.r << " " << y.r;
          EXPECT_TRUE(near(x.g, y.g)) << x.g << " " << y.g;
          EXPECT_TRUE(near(x.b, y.b)) << x.b << " " << y.b;
          EXPECT_TRUE(near(x.alpha, y.alpha)) << x.alpha << " " << y.alpha;
          EXPECT_EQ(x.alpha_raw, y.alpha_raw);
          same += x.r == y.r && x.g == y.g && x.b == y.b && x.alpha == y.alpha;
          ++all;
        }
      }
    }
  EXPECT_GT(double(same), 0.8 * double(all));
}

}  // namespace
}  // namespace dvrdiff::splat
