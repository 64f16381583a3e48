// explain(): Shapley values against their defining properties on small renders (24 px).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "explain/explain.hpp"
#include "render/render.hpp"

namespace dvrdiff {
namespace {

using explain::ExplainOptions;
using explain::ExplainResult;
using explain::MetricResult;

// A small levoy scene whose rays reach alpha 0.5.
const std::vector<std::string> kSmall = {"image.width=24", "image.height=24", "scene.volume.n=9",
                                         "scene.volume.d=2"};

Spec levoy(std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), kSmall.begin(), kSmall.end());
  return load_spec("levoy", sets);
}

Spec preset(const std::string& name, std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), kSmall.begin(), kSmall.end());
  return load_spec(name, sets);
}

ExplainOptions options(std::vector<std::string> metrics = {"grey.mae", "grey.rmse", "r.mae", "nsd.0.5"}) {
  ExplainOptions o;
  o.metrics = std::move(metrics);
  return o;
}

double shapley_sum(const MetricResult& m) {
  double s = 0;
  for (const auto& g : m.groups) s += g.shapley;
  return s;
}

TEST(Explain, ShapleyValuesAddUpToTheTotalForEveryMetricWhenExact) {
  const Spec a = levoy();
  const Spec b = levoy({"reconstruction.sampling.step=0.5", "pipeline_order=DATA", "classification.opacity=[[0,0.2],[255,0.9]]"});
  const ExplainResult r = explain::explain(a, b, options());
  ASSERT_EQ(r.groups.size(), 3u);
  EXPECT_TRUE(r.exact);
  for (const auto& m : r.metrics) {
    ASSERT_TRUE(m.defined) << m.name << ": " << m.undefined_reason;
    EXPECT_GT(m.total, 0) << m.name;
    EXPECT_NEAR(shapley_sum(m), m.total, 1e-9 * std::abs(m.total)) << m.name;
    double alone = 0;
    for (const auto& g : m.groups) alone += g.alone_from_a;
    EXPECT_NEAR(m.interaction, m.total - alone, 1e-12) << m.name;
  }
}

TEST(Explain, SampledShapleyValuesAddUpToTheTotalWithinThreeStandardErrors) {
  const Spec a = levoy();
  const Spec b = levoy({"reconstruction.sampling.step=0.5", "pipeline_order=DATA",
                        "classification.opacity=[[0,0.2],[255,0.9]]", "reconstruction.termination=0.9"});
  ExplainOptions o = options();
  o.max_exact_groups = 2;  // four groups: sampled
  o.budget = 14;
  const ExplainResult r = explain::explain(a, b, o);
  ASSERT_EQ(r.groups.size(), 4u);
  EXPECT_FALSE(r.exact);
  EXPECT_GE(r.permutations, 2u);
  EXPECT_LE(r.renders, o.budget);
  for (const auto& m : r.metrics) {
    ASSERT_TRUE(m.defined) << m.name << ": " << m.undefined_reason;
    double variance = 0;
    for (const auto& g : m.groups) {
      ASSERT_TRUE(g.error.has_value());
      variance += *g.error * *g.error;
    }
    EXPECT_LE(std::abs(shapley_sum(m) - m.total), 3 * std::sqrt(variance) + 1e-9 * std::abs(m.total)) << m.name;
  }
}

TEST(Explain, APairDifferingInOneGroupAttributesEverythingToIt) {
  const ExplainResult r = explain::explain(levoy(), levoy({"pipeline_order=DATA"}), options());
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.renders, 2u);
  for (const auto& m : r.metrics) {
    ASSERT_TRUE(m.defined) << m.name;
    ASSERT_EQ(m.groups.size(), 1u);
    EXPECT_DOUBLE_EQ(m.groups[0].shapley, m.total);
    EXPECT_DOUBLE_EQ(m.groups[0].alone_from_a, m.total);
    ASSERT_TRUE(m.groups[0].share.has_value());
    EXPECT_DOUBLE_EQ(*m.groups[0].share, 1.0);
    EXPECT_DOUBLE_EQ(m.interaction, 0.0);
  }
}

TEST(Explain, AnItemThatChangesNoPixelGetsAShapleyValueOfExactlyZero) {
  // The empty-space bounds and the macrocell size never change a ray cast image: checked first.
  const Spec a = levoy();
  const Spec dummy = levoy({"algorithm.empty_space_bounds=false", "reconstruction.macrocell_size=2"});
  const Frame fa = render(a), fd = render(dummy);
  ASSERT_EQ(fa.image.width(), fd.image.width());
  for (int y = 0; y < fa.image.height(); ++y)
    for (int x = 0; x < fa.image.width(); ++x) {
      const Rgba p = fa.image.at(x, y), q = fd.image.at(x, y);
      ASSERT_TRUE(p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a) << x << "," << y;
    }
  const Spec b = levoy({"algorithm.empty_space_bounds=false", "reconstruction.macrocell_size=2",
                        "reconstruction.sampling.step=0.5"});
  const ExplainResult r = explain::explain(a, b, options());
  ASSERT_EQ(r.groups.size(), 3u);
  for (const auto& m : r.metrics) {
    ASSERT_TRUE(m.defined) << m.name;
    for (const auto& g : m.groups) {
      const std::string& path = r.groups[g.group].items.front().path;
      if (path == "reconstruction.sampling.step") continue;
      EXPECT_EQ(g.shapley, 0.0) << m.name << " " << path;
      EXPECT_EQ(g.alone_from_a, 0.0) << m.name << " " << path;
      EXPECT_EQ(g.alone_from_b, 0.0) << m.name << " " << path;
    }
  }
}

// A ramp along x seen along -z with nearest reconstruction: each pixel column sees one data
// value. The opacity changes only below 40 (value 0) and the colour only above 215 (value 255),
// so the two act on disjoint pixels, and MAE, a sum over pixels, splits between them.
TEST(Explain, DifferencesOnDisjointPixelsGetTheirEffectsAloneAsShapleyValues) {
  const std::vector<std::string> base = {
      "scene.volume={\"generator\":\"ramp\",\"n\":4,\"axis\":\"x\"}", "image.width=24", "image.height=24",
      "reconstruction.interpolation={\"filter\":\"nearest\"}",
      "classification.opacity=[[0,0.2],[40,0.2],[85,0.3],[170,0.5],[215,0.6],[255,0.6]]",
      "classification.color=[[0,1,1,1],[40,1,1,1],[85,1,0.6,0.6],[170,1,0.3,0.3],[215,1,0,0],[255,1,0,0]]"};
  const std::string opacity = "classification.opacity=[[0,0.9],[40,0.2],[85,0.3],[170,0.5],[215,0.6],[255,0.6]]";
  const std::string color = "classification.color=[[0,1,1,1],[40,1,1,1],[85,1,0.6,0.6],[170,1,0.3,0.3],[215,1,0,0],[255,0,0,1]]";
  auto spec = [&](std::vector<std::string> extra) {
    std::vector<std::string> sets = base;
    sets.insert(sets.end(), extra.begin(), extra.end());
    return spec_from_layers(Json::object(), "test", sets);
  };
  const Spec a = spec({}), a1 = spec({opacity}), a2 = spec({color}), b = spec({opacity, color});
  const Image ia = render(a).image, i1 = render(a1).image, i2 = render(a2).image, ib = render(b).image;
  auto same = [](const Rgba& p, const Rgba& q) { return p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a; };
  double mae1 = 0, mae2 = 0;
  std::size_t changed1 = 0, changed2 = 0;
  const int w = ia.width(), h = ia.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool c1 = !same(i1.at(x, y), ia.at(x, y)), c2 = !same(i2.at(x, y), ia.at(x, y));
      ASSERT_FALSE(c1 && c2) << "the two differences share pixel " << x << "," << y;
      ASSERT_TRUE(same(ib.at(x, y), c1 ? i1.at(x, y) : i2.at(x, y)));
      changed1 += c1;
      changed2 += c2;
      auto grey = [](const Rgba& p) { return 0.2126 * p.r + 0.7152 * p.g + 0.0722 * p.b; };
      mae1 += std::abs(grey(i1.at(x, y)) - grey(ia.at(x, y)));
      mae2 += std::abs(grey(i2.at(x, y)) - grey(ia.at(x, y)));
    }
  ASSERT_GT(changed1, 0u);
  ASSERT_GT(changed2, 0u);
  mae1 *= 255.0 / (w * h);
  mae2 *= 255.0 / (w * h);

  const ExplainResult r = explain::explain(a, b, options({"grey.mae", "r.mae", "a.mae"}));
  ASSERT_EQ(r.groups.size(), 2u);
  for (const auto& m : r.metrics) {
    ASSERT_TRUE(m.defined);
    EXPECT_NEAR(m.interaction, 0.0, 1e-9 * m.total) << m.name;
    for (const auto& g : m.groups) EXPECT_NEAR(g.shapley, g.alone_from_a, 1e-9 * m.total) << m.name;
  }
  const MetricResult& grey = r.metrics[0];
  for (const auto& g : grey.groups) {
    const bool is_opacity = r.groups[g.group].items.front().path == "classification.opacity";
    EXPECT_NEAR(g.shapley, is_opacity ? mae1 : mae2, 1e-6 * grey.total);
  }
}

TEST(Explain, AnIntermediateThatDoesNotResolveIsMergedAndReported) {
  const Spec a = levoy(), b = preset("coherent-projection");
  const ExplainResult r = explain::explain(a, b, options({"grey.mae"}));
  ASSERT_FALSE(r.merged.empty());
  EXPECT_LT(r.groups.size(), r.initial_groups);
  for (const auto& m : r.merged) {
    EXPECT_FALSE(m.message.empty());
    EXPECT_GE(m.merged.size(), 2u);
    EXPECT_FALSE(m.switched.empty());
  }
  // The engine switches with the sampling pattern and the footprint.
  bool engine_group = false;
  for (const auto& g : r.groups) {
    std::set<std::string> paths;
    for (const auto& i : g.items) paths.insert(i.path);
    if (paths.count("algorithm.engine")) {
      engine_group = true;
      EXPECT_TRUE(paths.count("reconstruction.sampling.pattern") || paths.count("reconstruction.sampling"));
      EXPECT_TRUE(paths.count("reconstruction.footprint.profile") || paths.count("reconstruction.footprint"));
    }
  }
  EXPECT_TRUE(engine_group);
  ASSERT_EQ(r.metrics.size(), 1u);
  EXPECT_NEAR(shapley_sum(r.metrics[0]), r.metrics[0].total, 1e-9 * r.metrics[0].total);
}

TEST(Explain, RendersEachDistinctResolvedSpecOnce) {
  const Spec a = levoy();
  const Spec b = levoy({"reconstruction.sampling.step=0.5", "pipeline_order=DATA", "classification.opacity=[[0,0.2],[255,0.9]]"});
  ExplainOptions o = options();
  o.keep_images = true;  // the path's pictures too
  const ExplainResult r = explain::explain(a, b, o);
  std::set<std::string> distinct;
  for (std::uint64_t m = 0; m < (std::uint64_t{1} << r.groups.size()); ++m)
    distinct.insert(dump_spec(explain::switched_spec(a, b, r.groups, m)));
  EXPECT_EQ(r.renders, distinct.size());
  EXPECT_GT(r.lookups, r.renders);  // effects alone, subsets and the path share the renders
  // Switching every group gives B itself; switching none gives A (the preset label aside).
  Spec a_plain = a, b_plain = b;
  a_plain.algorithm.preset.clear();
  b_plain.algorithm.preset.clear();
  EXPECT_EQ(explain::switched_spec(a, b, r.groups, 0), a_plain);
  EXPECT_EQ(explain::switched_spec(a, b, r.groups, (std::uint64_t{1} << r.groups.size()) - 1), b_plain);
}

TEST(Explain, GroupsAVariantSelectorWithTheKeysOfItsVariant) {
  const auto groups = explain::difference_groups(levoy(), levoy({"reconstruction.sampling.pattern=VS",
                                                                 "image.width=32"}));
  ASSERT_EQ(groups.size(), 2u);
  std::set<std::string> paths;
  for (const auto& g : groups)
    if (g.items.front().path == "reconstruction.sampling.pattern")
      for (const auto& i : g.items) paths.insert(i.path);
  EXPECT_TRUE(paths.count("reconstruction.sampling.step"));
  EXPECT_TRUE(paths.count("reconstruction.sampling.spacing"));
  // The preset label is never a difference.
  Spec relabelled = levoy();
  relabelled.algorithm.preset = "voltx";
  EXPECT_TRUE(explain::difference_groups(levoy(), relabelled).empty());
}

TEST(Explain, UnknownMetricIsAUsageErrorNamingIt) {
  try {
    explain::explain(levoy(), levoy({"pipeline_order=DATA"}), options({"grey.mae", "grey.mad"}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("grey.mad"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// The group of the item at `path`, or -1.
int group_of(const std::vector<explain::Group>& groups, const std::string& path) {
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (const auto& i : groups[g].items)
      if (i.path == path) return int(g);
  return -1;
}

// levoy (DISC, the NAS equation, no opacity correction, an ISO surface multiplied onto the
// transfer function) against coherent projection (INTEG, AS, the power correction, no
// surface): the equation is read only under DISC and the correction only under INTEG, so
// each switches with the integration; combine is read only with a surface, so it switches
// with the surface type. An item both sides read stays its own group.
TEST(Explain, AnItemOnlyOneSideReadsSwitchesWithTheItemThatDecidesIt) {
  const auto groups = explain::difference_groups(levoy(), preset("coherent-projection"));
  const int integration = group_of(groups, "color_lighting.integration");
  ASSERT_GE(integration, 0);
  EXPECT_EQ(group_of(groups, "color_lighting.equation"), integration);
  EXPECT_EQ(group_of(groups, "color_lighting.opacity_correction.convention"), integration);
  const int surface = group_of(groups, "classification.surface.type");
  ASSERT_GE(surface, 0);
  EXPECT_EQ(group_of(groups, "classification.combine"), surface);
  const int composite = group_of(groups, "color_lighting.composite_color");
  ASSERT_GE(composite, 0);
  EXPECT_NE(composite, integration);  // read under DISC and INTEG alike
  // Both sides DISC: the equation is read by both and switches alone.
  const auto both = explain::difference_groups(levoy(), levoy({"color_lighting.equation=AS"}));
  ASSERT_EQ(both.size(), 1u);
  EXPECT_EQ(both.front().items.size(), 1u);
  EXPECT_EQ(both.front().items.front().path, "color_lighting.equation");
  // Neither side reads it (both INTEG): its own group again, with exactly no effect.
  const Spec integ = levoy({"color_lighting.integration=INTEG"});
  const auto neither = explain::difference_groups(integ, levoy({"color_lighting.integration=INTEG",
                                                                "color_lighting.equation=AS"}));
  ASSERT_EQ(neither.size(), 1u);
  EXPECT_EQ(neither.front().items.front().path, "color_lighting.equation");
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

TEST(Explain, TheGroupsCarryingNinetyPercentAreTheShortestPrefixByShare) {
  MetricResult m;
  m.total = 10;
  auto gv = [](std::size_t g, double v) {
    explain::GroupValue x;
    x.group = g;
    x.shapley = v;
    x.share = v / 10;
    return x;
  };
  m.groups = {gv(2, 6), gv(0, 3.5), gv(1, 0.5)};
  EXPECT_EQ(explain::carrying(m), (std::vector<std::size_t>{2, 0}));
  EXPECT_EQ(explain::carrying(m, 0.5), (std::vector<std::size_t>{2}));
  m.groups = {gv(0, 30), gv(1, -25), gv(2, 5)};  // one group past the total: it carries it
  EXPECT_EQ(explain::carrying(m), (std::vector<std::size_t>{0}));
  m.groups = {gv(0, 5), gv(1, 3), gv(2, -1), gv(3, 3)};  // 5, 8, 7, 10: reached at the fourth
  EXPECT_EQ(explain::carrying(m), (std::vector<std::size_t>{0, 1, 2, 3}));
  m.total = -10;  // a negative total: the prefix must reach -9
  m.groups = {gv(0, -8), gv(1, -1.5), gv(2, -0.5)};
  EXPECT_EQ(explain::carrying(m), (std::vector<std::size_t>{0, 1}));
  m.total = 0;
  EXPECT_TRUE(explain::carrying(m).empty());
}

}  // namespace
}  // namespace dvrdiff
