// The metrics on real renders of both engines: a rendering against itself, variants that
// keep the sampling (index pairing) and variants that force registration.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>

#include "specs/presets.hpp"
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

namespace dvrdiff::metrics {
namespace {

// Bit for bit, NaN equal to NaN.
bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

void expect_same_metrics(const DataComparison& planned, const DataComparison& complete) {
  EXPECT_EQ(planned.pairing, complete.pairing);
  ASSERT_EQ(planned.alphas.size(), complete.alphas.size());
  for (std::size_t k = 0; k < planned.alphas.size(); ++k) {
    const AlphaComparison& p = planned.alphas[k];
    const AlphaComparison& c = complete.alphas[k];
    SCOPED_TRACE("alpha " + std::to_string(p.alpha));
    EXPECT_EQ(p.records_cut, 0u);
    EXPECT_EQ(p.a.ns, c.a.ns);
    EXPECT_EQ(p.b.ns, c.b.ns);
    EXPECT_TRUE(same_floats(p.a.depth, c.a.depth));
    EXPECT_TRUE(same_floats(p.b.depth, c.b.depth));
    EXPECT_EQ(p.a.cells, c.a.cells);
    EXPECT_EQ(p.b.cells, c.b.cells);
    EXPECT_EQ(p.nsd, c.nsd);
    EXPECT_EQ(p.reached_both, c.reached_both);
    EXPECT_EQ(p.depth_matched, c.depth_matched);
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      EXPECT_TRUE(same_floats(p.corr[ch].map, c.corr[ch].map)) << "channel " << ch;
      EXPECT_EQ(p.corr[ch].zero_variance, c.corr[ch].zero_variance);
    }
  }
}

std::size_t records_past(const SampleRecords& r, double alpha) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < r.pixel_count(); ++p) {
    float before = 0;
    for (const SampleRecord& s : r.pixel(p)) {
      n += before >= float(alpha);
      before = s.accumulated_alpha;
    }
  }
  return n;
}

// dvrdiff compare renders each input once: recorded to the largest alpha, the first with its
// own records' windows (RenderOptions::records_until at the lowest float), the second as deep
// as the first reaches the alphas (deepen_records_until), the first again only where the
// second reaches deeper. The metrics must be those of complete records, bit for bit, for
// overlapping splat records, back to front, and cell projection as for rays.
TEST(RealRenders, RecordsPlannedFromTheAlphasGiveTheMetricsOfCompleteRecords) {
  const std::vector<double> alphas{0.5, 0.75};
  const double alpha_max = 0.75;
  struct Case {
    std::string a, b;
    std::vector<std::string> sets_a, sets_b;
  };
  const std::vector<Case> cases{
      {"levoy", "splatting", {}, {"classification.color_domain=NAS"}},
      {"splatting", "levoy", {"classification.color_domain=NAS"}, {}},
      {"levoy", "coherent-projection", {}, {}},
      {"splatting", "coherent-projection", {"color_lighting.direction=BF"}, {}},
      {"coherent-projection", "splatting", {"color_lighting.direction=BF"}, {"reconstruction.termination=0.9"}},
  };
  std::size_t windows_used = 0, fallbacks = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.a + " vs " + c.b);
    auto spec = [](const std::string& preset, std::vector<std::string> sets) {
      sets.insert(sets.end(), {"image.width=24", "image.height=24", "scene.volume.n=5", "scene.volume.d=2"});
      return load_spec(preset, sets);
    };
    const Spec sa = spec(c.a, c.sets_a), sb = spec(c.b, c.sets_b);
    RenderOptions full;
    full.records = true;
    const Frame fa = render(sa, full), fb = render(sb, full);
    DataMetricsOptions o;
    o.alphas = alphas;
    const DataComparison complete = compare_records(*fa.records, *fb.records, o);

    RenderOptions planned = full;
    planned.records_alpha = alpha_max;
    planned.records_until.assign(24 * 24, std::numeric_limits<float>::lowest());
    Frame pa = render(sa, planned);
    planned.records_until.clear();
    deepen_records_until(planned.records_until, *pa.records, alphas);
    const Frame pb = render(sb, planned);
    o.cut_alpha_a = std::min(alpha_max, sa.reconstruction.termination);
    o.cut_alpha_b = std::min(alpha_max, sb.reconstruction.termination);
    auto extents = [&] {
      o.complete_to_a = pa.records_complete_to;
      o.prefix_a = pa.records_prefix;
      o.complete_to_b = pb.records_complete_to;
      o.prefix_b = pb.records_prefix;
    };
    extents();
    DataComparison d = compare_records(*pa.records, *pb.records, o);
    std::size_t cut = 0;
    for (const auto& ac : d.alphas) cut += ac.records_cut;
    if (cut > 0) {
      ++fallbacks;
      planned.records_until.clear();
      deepen_records_until(planned.records_until, *pb.records, alphas);
      pa = render(sa, planned);
      extents();
      d = compare_records(*pa.records, *pb.records, o);
    }
    expect_same_metrics(d, complete);
    for (const Frame* f : {static_cast<const Frame*>(&pa), &pb})
      if (records_past(*f->records, alpha_max) > 0) ++windows_used;
    EXPECT_LT(pa.records->total() + pb.records->total(), fa.records->total() + fb.records->total())
        << "recording to the alphas keeps fewer records than recording everything";
    // The images do not depend on what is recorded.
    EXPECT_EQ(pa.image.pixels().size(), fa.image.pixels().size());
    for (std::size_t i = 0; i < fa.image.pixel_count(); ++i)
      ASSERT_TRUE(pa.image.pixels()[i].r == fa.image.pixels()[i].r && pa.image.pixels()[i].a == fa.image.pixels()[i].a);
  }
  EXPECT_GT(windows_used, 0u) << "no render kept a record past alpha: the windows were not exercised";
  std::cout << "renders keeping records past alpha: " << windows_used << ", first input rendered again: " << fallbacks
            << "\n";
}

}  // namespace
}  // namespace dvrdiff::metrics

namespace dvrdiff::metrics {
namespace {

// records_until needs one depth per pixel: any other count is a Usage error naming it.
TEST(RealRenders, RecordsUntilOfTheWrongSizeIsAUsageError) {
  const Spec spec = load_spec("splatting", {"image.width=8", "image.height=8"});
  RenderOptions o;
  o.records = true;
  o.records_alpha = 0.5;
  o.records_until.assign(63, 0.0f);
  try {
    render(spec, o);
    FAIL() << "63 depths for 64 pixels were taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("records_until has 63 values"), std::string::npos) << e.what();
  }
  // With the depths a partner gives, the records past alpha are the same bits for any
  // thread count.
  RenderOptions full;
  full.records = true;
  const Frame partner = render(load_spec("levoy", {"image.width=8", "image.height=8"}), full);
  o.records_until.clear();
  deepen_records_until(o.records_until, *partner.records, std::vector<double>{0.5});
  o.threads = 1;
  const Frame one = render(spec, o);
  o.threads = 3;
  const Frame three = render(spec, o);
  EXPECT_TRUE(bitwise_equal(*one.records, *three.records));
  EXPECT_EQ(one.records_complete_to, three.records_complete_to);
  EXPECT_EQ(one.records_prefix, three.records_prefix);
}

}  // namespace
}  // namespace dvrdiff::metrics

namespace dvrdiff::metrics {
namespace {

template <class T>
void expect_bits(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(T))) << what;
}
void expect_same(const Summary& a, const Summary& b, const char* what) {
  EXPECT_EQ(a.count, b.count) << what;
  EXPECT_EQ(0, std::memcmp(&a.min, &b.min, sizeof(double))) << what;
  EXPECT_EQ(0, std::memcmp(&a.max, &b.max, sizeof(double))) << what;
  EXPECT_EQ(0, std::memcmp(&a.mean, &b.mean, sizeof(double))) << what;
}
// Every field of two comparisons, bit for bit.
void expect_same(const DataComparison& x, const DataComparison& y) {
  EXPECT_EQ(x.width, y.width);
  EXPECT_EQ(x.height, y.height);
  EXPECT_EQ(x.pairing, y.pairing);
  EXPECT_EQ(x.pairing_reason, y.pairing_reason);
  expect_bits(x.records_a, y.records_a, "records_a");
  expect_bits(x.records_b, y.records_b, "records_b");
  expect_bits(x.cells_a, y.cells_a, "cells_a");
  expect_bits(x.cells_b, y.cells_b, "cells_b");
  ASSERT_EQ(x.alphas.size(), y.alphas.size());
  for (std::size_t i = 0; i < x.alphas.size(); ++i) {
    const AlphaComparison &p = x.alphas[i], &q = y.alphas[i];
    SCOPED_TRACE(p.alpha);
    for (const auto& [m, n] : {std::pair{&p.a, &q.a}, std::pair{&p.b, &q.b}}) {
      expect_bits(m->ns, n->ns, "ns");
      expect_bits(m->depth, n->depth, "depth");
      expect_bits(m->penetration, n->penetration, "penetration");
      expect_bits(m->cells, n->cells, "cells");
      EXPECT_EQ(m->reached, n->reached);
      EXPECT_EQ(m->with_records, n->with_records);
    }
    expect_bits(p.nsd, q.nsd, "nsd");
    expect_same(p.nsd_summary, q.nsd_summary, "nsd");
    EXPECT_EQ(p.reached_both, q.reached_both);
    EXPECT_EQ(p.records_cut, q.records_cut);
    EXPECT_EQ(p.depth_matched, q.depth_matched);
    for (const Channel c : kChannels) {
      expect_bits(p[c].map, q[c].map, channel_name(c));
      expect_same(p[c].summary, q[c].summary, channel_name(c));
      EXPECT_EQ(p[c].zero_variance, q[c].zero_variance) << channel_name(c);
    }
  }
}

// The comparison of records rendered band by band (RenderOptions::rows) and added band by
// band is the comparison of the whole records, bit for bit: under index pairing throughout,
// under registration found in the first band, and under registration found only in the last
// band (the earlier bands' Corr then comes from what was kept aside).
TEST(RealRenders, BandByBandIsTheWholeComparison) {
  const std::vector<std::string> base{"scene.volume.n=9", "scene.volume.d=2", "image.width=24", "image.height=40"};
  auto spec_of = [&](const std::string& preset, std::vector<std::string> sets) {
    sets.insert(sets.begin(), base.begin(), base.end());
    return load_spec(preset, sets);
  };
  const std::vector<std::array<int, 2>> bands{{0, 16}, {16, 32}, {32, 40}};
  auto banded = [&](const Spec& spec, const std::array<int, 2>& rows) {
    RenderOptions o;
    o.records = true;
    o.rows = rows;
    return render(spec, o);
  };
  const Spec levoy = spec_of("levoy", {}), back = spec_of("levoy", {"color_lighting.direction=BF"});
  const Spec splat = spec_of("splatting", {"classification.color_domain=NAS"});
  DataMetricsOptions o = low_alphas();
  o.threads = 2;
  RenderOptions whole;
  whole.records = true;
  const Frame a = render(levoy, whole);
  for (const Spec* other : {&back, &splat}) {
    SCOPED_TRACE(other == &back ? "levoy BF" : "splatting");
    const Frame b = render(*other, whole);
    const DataComparison expected = compare_records(*a.records, *b.records, o);
    EXPECT_EQ(expected.pairing, other == &back ? Pairing::Index : Pairing::Registered);
    RecordsComparison c(24, 40, o);
    for (const auto& rows : bands) {
      const Frame part = banded(*other, rows);
      c.add(*a.records, *part.records, std::size_t(rows[0]) * 24, std::size_t(rows[1]) * 24);
    }
    expect_same(c.finish(), expected);
  }
  // The same depths in the first two bands (splatting against splatting with its colours
  // taken as associated: overlapping records, where index pairing and registration differ),
  // other depths in the last (ray casting against splatting).
  const Frame s = render(splat, whole), s2 = render(spec_of("splatting", {}), whole);
  auto mix = [&](const SampleRecords& top, const SampleRecords& bottom) {
    std::vector<std::vector<SampleRecord>> lists(24 * 40);
    for (std::size_t p = 0; p < lists.size(); ++p) {
      const auto r = p < 32 * 24 ? top.pixel(p) : bottom.pixel(p);
      lists[p].assign(r.begin(), r.end());
    }
    return SampleRecords::from_lists(24, 40, lists);
  };
  const SampleRecords mixed_a = mix(*s.records, *a.records), mixed_b = mix(*s2.records, *s.records);
  const DataComparison expected = compare_records(mixed_a, mixed_b, o);
  ASSERT_EQ(expected.pairing, Pairing::Registered);
  EXPECT_NE(expected.pairing_reason.find("the first at pixel (0, 32)"), std::string::npos) << expected.pairing_reason;
  RecordsComparison c(24, 40, o);
  c.add(*s.records, *s2.records, 0, 16 * 24);
  c.add(*s.records, *s2.records, 16 * 24, 32 * 24);
  c.add(*a.records, *s.records, 32 * 24, 40 * 24);
  const DataComparison got = c.finish();
  expect_same(got, expected);
  // Index pairing of the first bands would differ: the aside Corr was used.
  const DataComparison index_first = [&] {
    DataMetricsOptions io = o;
    io.pairing = Pairing::Index;
    return compare_records(mixed_a, mixed_b, io);
  }();
  bool differs = false;
  for (std::size_t p = 0; p < 32 * 24; ++p)
    differs = differs || std::memcmp(&index_first.alphas[0][Channel::Grey].map[p],
                                     &got.alphas[0][Channel::Grey].map[p], sizeof(float)) != 0;
  EXPECT_TRUE(differs) << "index and registered Corr agree on the first bands: the test shows nothing";
}

}  // namespace
}  // namespace dvrdiff::metrics
