// The metrics on real renders of both engines: a rendering against itself, variants that
// keep the sampling (index pairing) and variants that force registration.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "core/presets.hpp"
#include "metrics/metrics.hpp"
#include "render/render.hpp"

namespace dvrdiff::metrics {
namespace {

Frame render_records(const std::string& preset, std::vector<std::string> sets, int size = 32) {
  sets.push_back("image.width=" + std::to_string(size));
  sets.push_back("image.height=" + std::to_string(size));
  RenderOptions o;
  o.records = true;
  return render(load_spec(preset, sets), o);
}

// Thresholds that these small scenes reach (levoy on a 9^3 checkerboard stays below 0.95).
DataMetricsOptions low_alphas() {
  DataMetricsOptions o;
  o.alphas = {0.5, 0.75};
  return o;
}

TEST(RealRenders, LevoyAgainstItselfGivesNsdZeroAndCorrOne) {
  const Frame f = render_records("levoy", {"scene.volume.n=9", "scene.volume.d=2"});
  const ImageComparison ic = compare_images(f.image, f.image);
  for (const auto& ch : ic.channels) {
    EXPECT_EQ(ch.mae, 0.0);
    EXPECT_FALSE(ch.psnr_db.has_value());
    ASSERT_TRUE(ch.ssim.has_value());
    EXPECT_NEAR(*ch.ssim, 1.0, 1e-12);
  }
  const DataComparison d = compare_records(*f.records, *f.records, low_alphas());
  EXPECT_EQ(d.pairing, Pairing::Index);
  for (const auto& ac : d.alphas) {
    SCOPED_TRACE(ac.alpha);
    ASSERT_GT(ac.reached_both, 0u);
    EXPECT_EQ(ac.nsd_summary.min, 0);
    EXPECT_EQ(ac.nsd_summary.max, 0);
    for (const Channel c : kChannels) {
      if (!ac[c].summary.defined()) continue;  // e.g. a constant opacity along every ray
      EXPECT_NEAR(ac[c].summary.min, 1.0, 1e-6) << channel_name(c);
      EXPECT_NEAR(ac[c].summary.mean, 1.0, 1e-6) << channel_name(c);
    }
    EXPECT_TRUE(ac[Channel::Grey].summary.defined());
  }
}

TEST(RealRenders, FrontToBackAgainstBackToFrontKeepsTheRecords) {
  // Same samples composited in the other order: the records (front to back in both) agree,
  // so the pairing is index by index, NSD is 0 and Corr 1; the images agree to rounding.
  const std::vector<std::string> base{"scene.volume.n=9", "scene.volume.d=2"};
  auto bf = base;
  bf.push_back("color_lighting.direction=BF");
  const Frame a = render_records("levoy", base), b = render_records("levoy", bf);
  const ImageComparison ic = compare_images(a.image, b.image);
  EXPECT_LT(ic[Channel::Grey].max_abs, 1e-5);
  const DataComparison d = compare_records(*a.records, *b.records, low_alphas());
  EXPECT_EQ(d.pairing, Pairing::Index);
  for (const auto& ac : d.alphas) {
    EXPECT_EQ(ac.nsd_summary.max, 0);
    EXPECT_NEAR(ac[Channel::Grey].summary.mean, 1.0, 1e-6);
  }
}

TEST(RealRenders, RegularAgainstCellFaceSamplingIsRegistered) {
  const std::vector<std::string> base{"scene.volume.n=9", "scene.volume.d=2",
                                      "view.eye=[1.6,1.3,2.5]"};
  auto cf = base;
  cf.push_back("reconstruction.sampling.pattern=CF");
  const Frame a = render_records("levoy", base), b = render_records("levoy", cf);
  const DataComparison d = compare_records(*a.records, *b.records, low_alphas());
  EXPECT_EQ(d.pairing, Pairing::Registered);
  EXPECT_NE(d.pairing_reason.find("different depth intervals"), std::string::npos);
  for (const auto& ac : d.alphas) {
    SCOPED_TRACE(ac.alpha);
    ASSERT_GT(ac.reached_both, 0u);
    EXPECT_TRUE(ac.nsd_summary.defined());
    EXPECT_LT(ac.depth_matched, ac.reached_both);
    const Summary& g = ac[Channel::Grey].summary;
    ASSERT_TRUE(g.defined());
    EXPECT_TRUE(std::isfinite(g.mean));
    EXPECT_GE(g.min, -1.0);
    EXPECT_LE(g.max, 1.0);
    EXPECT_GT(g.mean, 0.0) << "the same material along the same rays correlates";
  }
}

TEST(RealRenders, RayCastingAgainstCoherentProjection) {
  const std::vector<std::string> base{"scene.volume.n=5"};
  const Frame a = render_records("coherent-projection", base);
  auto cf = base;
  for (const char* s : {"reconstruction.sampling.pattern=CF", "pipeline_order=DATA",
                        "color_lighting.integration=INTEG", "color_lighting.composite_color=AVERAGING",
                        "color_lighting.direction=BF", "color_lighting.equation=AS"})
    cf.push_back(s);
  const Frame b = render_records("levoy", cf);
  const DataComparison d = compare_records(*a.records, *b.records, low_alphas());
  // Whatever the pairing, every average is finite and every Corr in [-1, 1].
  for (const auto& ac : d.alphas)
    for (const auto& ch : ac.corr) {
      if (!ch.summary.defined()) continue;
      EXPECT_TRUE(std::isfinite(ch.summary.mean));
      EXPECT_GE(ch.summary.min, -1.0);
      EXPECT_LE(ch.summary.max, 1.0);
    }
}

}  // namespace
}  // namespace dvrdiff::metrics
