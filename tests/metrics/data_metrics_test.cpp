// Data-level metrics (NS, NSD, Corr, MeanCorr, registration, depth, cells) on hand-built
// sample records with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/error.hpp"
#include "metrics/metrics.hpp"

namespace dvrdiff::metrics {
namespace {

// A record over [t0, t1] with grey colour c (associated: r = g = b = c), opacity a, and the
// accumulated opacity the over operator gives after it (filled in by chain()).
SampleRecord rec(float t0, float t1, float c, float a, std::uint32_t source = kNoSource) {
  SampleRecord r;
  r.t0 = t0;
  r.t1 = t1;
  r.r = r.g = r.b = c;
  r.alpha = r.alpha_raw = a;
  r.source = source;
  return r;
}
std::vector<SampleRecord> chain(std::vector<SampleRecord> v) {
  float acc = 0;
  for (auto& r : v) {
    acc += (1 - acc) * r.alpha;
    r.accumulated_alpha = acc;
  }
  return v;
}
// Records with explicit accumulated opacities.
std::vector<SampleRecord> with_acc(std::vector<float> accs) {
  std::vector<SampleRecord> v;
  float before = 0;
  for (std::size_t i = 0; i < accs.size(); ++i) {
    SampleRecord r = rec(float(i), float(i + 1), 0.1f * float(i + 1), 0, std::uint32_t(i));
    r.alpha = (accs[i] - before) / (1 - before);
    r.accumulated_alpha = accs[i];
    before = accs[i];
    v.push_back(r);
  }
  return v;
}

SampleRecords one_pixel(const std::vector<SampleRecord>& v) {
  return SampleRecords::from_lists(1, 1, {v});
}

TEST(Ns, CountsRecordsUpToTheOneThatReachesAlpha) {
  const auto v = with_acc({0.3f, 0.6f, 0.8f, 0.96f});
  EXPECT_EQ(ns_alpha(v, 0.75), 3);
  EXPECT_EQ(ns_alpha(v, 0.95), 4);
  EXPECT_EQ(ns_alpha(v, 0.6), 2) << "reaching means >=";
  EXPECT_EQ(ns_alpha(v, 0.97), -1) << "never reached";
  EXPECT_EQ(ns_alpha({}, 0.1), -1);
  // Compared in single precision: 0.95f reaches alpha = 0.95 although 0.95f < 0.95.
  EXPECT_EQ(ns_alpha(with_acc({0.95f}), 0.95), 1);
}

TEST(DepthAlpha, InterpolatesInsideTheReachingRecordForConstantExtinction) {
  // One record over [0, 2] with opacity 0.75: 1 - 0.25^f = 0.5 at f = 1/2.
  const auto v = chain({rec(0, 2, 0.5f, 0.75f)});
  EXPECT_FLOAT_EQ(depth_alpha(v, 0.5), 1.0f);
  EXPECT_FLOAT_EQ(depth_alpha(v, 0.75), 2.0f);
  EXPECT_TRUE(std::isnan(depth_alpha(v, 0.8)));
  // After a first record with 0.5: (1 - 0.5)(1 - 0.5)^f = 1 - 0.625 -> f = log2(0.5/0.375).
  const auto w = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 3, 0.1f, 0.5f)});
  EXPECT_NEAR(depth_alpha(w, 0.625), 1 + 2 * std::log2(0.5 / 0.375), 1e-6);
  // A point record (t0 == t1) reaches at its depth.
  EXPECT_FLOAT_EQ(depth_alpha(chain({rec(4, 4, 1, 0.9f)}), 0.5), 4.0f);
}

TEST(Cells, CountsDistinctSourcesUpToAlpha) {
  auto v = with_acc({0.3f, 0.6f, 0.8f, 0.96f});
  v[0].source = 5;
  v[1].source = 5;
  v[2].source = 6;
  v[3].source = kNoSource;
  EXPECT_EQ(cells_alpha(v, 0.75), 2);
  EXPECT_EQ(cells_alpha(v, 0.95), 2) << "kNoSource is not a cell";
  EXPECT_EQ(cells_alpha(v, 0.99), -1);
}

TEST(ThresholdMaps, PerPixelWithUndefinedPixels) {
  const auto reach = chain({rec(1, 2, 0.5f, 0.5f, 0), rec(2, 3, 0.5f, 0.9f, 1)});
  const auto faint = chain({rec(1, 2, 0.5f, 0.1f, 0)});
  const SampleRecords r = SampleRecords::from_lists(3, 1, {reach, faint, {}});
  const ThresholdMaps m = threshold_maps(r, 0.75);
  EXPECT_EQ(m.ns, (std::vector<std::int32_t>{2, -1, -1}));
  EXPECT_EQ(m.cells, (std::vector<std::int32_t>{2, -1, -1}));
  EXPECT_EQ(m.reached, 1u);
  EXPECT_EQ(m.with_records, 2u);
  EXPECT_TRUE(std::isnan(m.depth[1]));
  EXPECT_NEAR(m.penetration[0], m.depth[0] - 1.0f, 1e-6);
}

TEST(Pearson, ByHand) {
  const std::vector<double> v{1, 2, 3, 4}, w{1, 3, 2, 4};
  EXPECT_NEAR(*pearson(v, w), 0.8, 1e-12);  // cov 4/4, var 5/4 each
  const std::vector<double> up{1, 2, 3}, twice{2, 4, 6}, down{3, 2, 1};
  EXPECT_NEAR(*pearson(up, twice), 1.0, 1e-12);
  EXPECT_NEAR(*pearson(up, down), -1.0, 1e-12);
  const std::vector<double> flat{0.3, 0.3, 0.3};
  EXPECT_FALSE(pearson(up, flat).has_value()) << "zero variance";
  EXPECT_FALSE(pearson(std::vector<double>{1}, std::vector<double>{2}).has_value());
  // A spread below single-precision resolution counts as zero variance.
  const std::vector<double> noise{0.5, 0.5 + 1e-9, 0.5};
  EXPECT_FALSE(pearson(up, noise).has_value());
  try {
    pearson(up, v);
    ADD_FAILURE() << "vectors of different sizes were taken";
  } catch (const Error& e) {  // a Size error (exit 5), not an internal one
    EXPECT_EQ(e.kind(), ErrorKind::Size);
    EXPECT_EQ(exit_code(e.kind()), 5);
    EXPECT_NE(std::string(e.what()).find("pearson: vectors of different sizes"), std::string::npos) << e.what();
  }
}

TEST(Registration, UnionOfBoundariesWithColoursHeld) {
  // A: [0,1] 0.1, [1,2] 0.3.  B: [0,.5] 0.2, [.5,1.5] 0.4, [1.5,2] 0.1.
  const std::vector<SampleRecord> a{rec(0, 1, 0.1f, 0.2f), rec(1, 2, 0.3f, 0.2f)};
  const std::vector<SampleRecord> b{rec(0, 0.5f, 0.2f, 0.1f), rec(0.5f, 1.5f, 0.4f, 0.1f),
                                    rec(1.5f, 2, 0.1f, 0.1f)};
  const RegisteredVectors r = register_pixel(a, b, 2.0);
  ASSERT_EQ(r.t0.size(), 4u);
  EXPECT_EQ(r.t0, (std::vector<double>{0, 0.5, 1, 1.5}));
  EXPECT_EQ(r.t1, (std::vector<double>{0.5, 1, 1.5, 2}));
  const double ea[] = {0.1, 0.1, 0.3, 0.3}, eb[] = {0.2, 0.4, 0.4, 0.1};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.a[i][0], ea[i], 1e-7);
    EXPECT_NEAR(r.b[i][0], eb[i], 1e-7);
    EXPECT_NEAR(r.a[i][std::size_t(Channel::Grey)], ea[i], 1e-6) << "grey of a grey colour";
    EXPECT_NEAR(r.a[i][std::size_t(Channel::A)], 0.2, 1e-7);
  }
  // Corr of (.1,.1,.3,.3) and (.2,.4,.4,.1) by hand: dv = (-.1,-.1,.1,.1),
  // dw = (-.075,.125,.125,-.175): svw = -0.01, svv = 0.04, sww = 0.0675.
  std::vector<double> va, vb;
  for (std::size_t i = 0; i < 4; ++i) {
    va.push_back(r.a[i][0]);
    vb.push_back(r.b[i][0]);
  }
  EXPECT_NEAR(*pearson(va, vb), -0.01 / std::sqrt(0.04 * 0.0675), 1e-6);
}

TEST(Registration, GapsAreTransparentAndUncoveredStretchesLeftOut) {
  // A has a transparent gap [1,2] where B has material: A's value there is 0.
  const std::vector<SampleRecord> a{rec(0, 1, 0.5f, 0.5f), rec(2, 3, 0.7f, 0.5f)};
  const std::vector<SampleRecord> b{rec(0, 3, 0.2f, 0.5f)};
  const RegisteredVectors r = register_pixel(a, b, 3.0);
  ASSERT_EQ(r.a.size(), 3u);
  EXPECT_NEAR(r.a[1][0], 0.0, 1e-12);
  EXPECT_NEAR(r.b[1][0], 0.2, 1e-7);
  // Both transparent over [1,2]: that stretch is no entry (as index pairing has none).
  const std::vector<SampleRecord> c{rec(0, 1, 0.5f, 0.5f), rec(2, 3, 0.6f, 0.5f)};
  EXPECT_EQ(register_pixel(a, c, 3.0).a.size(), 2u);
  // Records beginning at or past the window end are left out; a record crossing it is cut.
  const std::vector<SampleRecord> d{rec(0, 1, 0.5f, 0.5f), rec(1, 4, 0.6f, 0.5f), rec(4, 5, 1, 1)};
  const RegisteredVectors cut = register_pixel(d, d, 2.0);
  ASSERT_EQ(cut.t1.size(), 2u);
  EXPECT_EQ(cut.t1.back(), 2.0);
}

TEST(Registration, OverlappingRecordsAddAndPointRecordsStandAlone) {
  // Splat-like overlapping chords: over [1,2] both A records count.
  const std::vector<SampleRecord> a{rec(0, 2, 0.1f, 0.1f), rec(1, 3, 0.2f, 0.1f)};
  const std::vector<SampleRecord> b{rec(0, 3, 0.3f, 0.1f)};
  const RegisteredVectors r = register_pixel(a, b, 3.0);
  ASSERT_EQ(r.a.size(), 3u);
  EXPECT_NEAR(r.a[1][0], 0.3, 1e-7);
  // A point record (MIP) gives one zero-length entry at its depth.
  const std::vector<SampleRecord> p{rec(1.5f, 1.5f, 0.9f, 0.9f)};
  const RegisteredVectors q = register_pixel(p, b, 3.0);
  ASSERT_EQ(q.a.size(), 3u);  // [0,1.5], the point, [1.5,3]
  EXPECT_EQ(q.t0[1], q.t1[1]);
  EXPECT_NEAR(q.a[1][0], 0.9, 1e-7);
  EXPECT_NEAR(q.b[1][0], 0.0, 1e-12);
}

TEST(Registration, LinearPathAgreesWithTheGeneralOne) {
  // Sorted, non-overlapping records with gaps, on unrelated depths: the linear-time merge
  // and the general boundary algorithm give the same entries.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  auto side = [&](float step) {
    std::vector<SampleRecord> v;
    float t = u(rng);
    for (int k = 0; k < 12; ++k) {
      const float len = step * (0.5f + u(rng));
      if (u(rng) < 0.8f) v.push_back(rec(t, t + len, u(rng), u(rng)));
      t += len + (u(rng) < 0.2f ? step * u(rng) : 0.0f);
    }
    return v;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const auto a = side(1.0f), b = side(0.37f);
    const double end = 3.0 + 6.0 * u(rng);
    const RegisteredVectors fast = register_pixel(a, b, end);
    const RegisteredVectors general = register_pixel(a, b, end, 1e-5, true);
    ASSERT_EQ(fast.t0.size(), general.t0.size()) << trial;
    for (std::size_t i = 0; i < fast.t0.size(); ++i) {
      ASSERT_EQ(fast.t0[i], general.t0[i]) << trial;
      ASSERT_EQ(fast.t1[i], general.t1[i]) << trial;
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        ASSERT_EQ(fast.a[i][c], general.a[i][c]) << trial;
        ASSERT_EQ(fast.b[i][c], general.b[i][c]) << trial;
      }
    }
  }
}

TEST(Registration, EqualsIndexPairingOnTheSameDepths) {
  const auto a = chain({rec(0, 1, 0.1f, 0.3f), rec(1, 2, 0.5f, 0.3f), rec(2, 3, 0.2f, 0.5f),
                        rec(4, 5, 0.9f, 0.9f)});
  const auto b = chain({rec(0, 1, 0.2f, 0.2f), rec(1, 2, 0.3f, 0.4f), rec(2, 3, 0.4f, 0.5f),
                        rec(4, 5, 0.1f, 0.9f)});
  ASSERT_TRUE(same_depths(a, b, 4));
  const PixelCorr i = pixel_corr(a, b, 0.95, Pairing::Index);
  const PixelCorr r = pixel_corr(a, b, 0.95, Pairing::Registered);
  ASSERT_EQ(i.status, CorrStatus::Defined);
  ASSERT_EQ(r.status, CorrStatus::Defined);
  EXPECT_EQ(i.entries, 4u);
  EXPECT_EQ(r.entries, 4u);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    ASSERT_EQ(i.corr[c].has_value(), r.corr[c].has_value()) << c;
    if (i.corr[c]) {
      EXPECT_NEAR(*i.corr[c], *r.corr[c], 1e-12) << c;
    }
  }
}

TEST(PixelCorr, IndexByIndexUntilBothReachAlpha) {
  // A reaches 0.75 at record 2, B at record 3: the vectors run over records 0..2 of both.
  const auto a = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 0.6f), rec(2, 3, 0.3f, 0.5f)});
  const auto b = chain({rec(0, 1, 0.3f, 0.2f), rec(1, 2, 0.2f, 0.3f), rec(2, 3, 0.1f, 0.7f)});
  const PixelCorr pc = pixel_corr(a, b, 0.75, Pairing::Index);
  EXPECT_EQ(pc.ns_a, 2);
  EXPECT_EQ(pc.ns_b, 3);
  EXPECT_EQ(pc.entries, 3u);
  ASSERT_TRUE(pc.corr[0].has_value());
  EXPECT_NEAR(*pc.corr[0], -1.0, 1e-6);
  EXPECT_NEAR(*pc.corr[size_t(Channel::Grey)], -1.0, 1e-6);
  // The opacities (0.5, 0.6, 0.5) and (0.2, 0.3, 0.7): by hand.
  const std::vector<double> va{0.5, 0.6, 0.5}, vb{0.2, 0.3, 0.7};
  EXPECT_NEAR(*pc.corr[size_t(Channel::A)], *pearson(va, vb), 1e-6);
}

TEST(PixelCorr, UndefinedCases) {
  const auto reach = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 0.9f)});
  const auto faint = chain({rec(0, 1, 0.1f, 0.1f)});
  EXPECT_EQ(pixel_corr(reach, faint, 0.75, Pairing::Index).status, CorrStatus::NotReached);
  // Constant colour and opacity on both sides: every channel zero variance.
  const auto flat = chain({rec(0, 1, 0.2f, 0.7f), rec(1, 2, 0.2f, 0.7f)});
  const PixelCorr z = pixel_corr(flat, flat, 0.75, Pairing::Index);
  EXPECT_EQ(z.status, CorrStatus::ZeroVariance);
  for (const auto& c : z.corr) EXPECT_FALSE(c.has_value());
  // A's records were cut at 0.8 (rendered with records_alpha 0.8), B needs depth 3.
  const auto cut = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 0.7f)});  // acc 0.85
  const auto slow = chain({rec(0, 1, 0.3f, 0.2f), rec(1, 2, 0.2f, 0.3f), rec(2, 3, 0.1f, 0.9f)});
  EXPECT_EQ(pixel_corr(cut, slow, 0.8, Pairing::Registered, 0.8).status, CorrStatus::RecordsCut);
  EXPECT_EQ(pixel_corr(cut, slow, 0.8, Pairing::Index, 0.8).status, CorrStatus::RecordsCut);
  // Complete records (cut level 1): A's missing stretch is transparent, Corr is defined.
  EXPECT_EQ(pixel_corr(cut, slow, 0.8, Pairing::Registered, 1.0).status, CorrStatus::Defined);
}

TEST(CompareRecords, ARenderingWithItselfHasNsdZeroAndCorrOne) {
  std::vector<std::vector<SampleRecord>> lists;
  for (int p = 0; p < 6; ++p) {
    std::vector<SampleRecord> v;
    for (int k = 0; k < 3 + p; ++k)
      v.push_back(rec(float(k), float(k + 1), 0.05f * float((k * 7 + p) % 5), 0.4f + 0.05f * float(k % 3),
                      std::uint32_t(k / 2)));
    lists.push_back(chain(v));
  }
  lists[5] = chain({rec(0, 1, 0.1f, 0.1f)});  // never reaches
  const SampleRecords r = SampleRecords::from_lists(3, 2, lists);
  const DataComparison d = compare_records(r, r);
  EXPECT_EQ(d.pairing, Pairing::Index);
  EXPECT_NE(d.pairing_reason.find("same depth"), std::string::npos);
  ASSERT_EQ(d.alphas.size(), 2u);
  for (const auto& ac : d.alphas) {
    EXPECT_TRUE(ac.nsd_summary.defined());
    EXPECT_EQ(ac.nsd_summary.min, 0);
    EXPECT_EQ(ac.nsd_summary.max, 0);
    for (const Channel c : kChannels) {
      ASSERT_TRUE(ac[c].summary.defined()) << channel_name(c);
      EXPECT_NEAR(ac[c].summary.mean, 1.0, 1e-6) << channel_name(c);
      EXPECT_NEAR(ac[c].summary.min, 1.0, 1e-6) << channel_name(c);
    }
    EXPECT_TRUE(std::isnan(ac[Channel::R].map[5]));
    EXPECT_EQ(ac.nsd[5], std::numeric_limits<std::int32_t>::min());
    EXPECT_TRUE(std::isnan(ac.nsd_float()[5]));
  }
  EXPECT_EQ(d.cells_a[0], 2);  // sources 0, 0, 1
  EXPECT_EQ(d.records_a[4], 7);
}

TEST(CompareRecords, NsdAndMeanCorrOverDefinedPixelsOnly) {
  // Pixel 0: A reaches 0.75 after 2, B after 3 -> NSD -1, Corr -1 (by construction above).
  const auto a0 = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 0.6f), rec(2, 3, 0.3f, 0.5f)});
  const auto b0 = chain({rec(0, 1, 0.3f, 0.2f), rec(1, 2, 0.2f, 0.3f), rec(2, 3, 0.1f, 0.7f)});
  // Pixel 1: identical, non-constant -> NSD 0, Corr 1.
  const auto a1 = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.4f, 0.8f)});
  // Pixel 2: constant -> zero variance (undefined, counted apart, not averaged).
  const auto a2 = chain({rec(0, 1, 0.2f, 0.7f), rec(1, 2, 0.2f, 0.7f)});
  // Pixel 3: B never reaches.
  const auto b3 = chain({rec(0, 1, 0.2f, 0.1f)});
  const SampleRecords a = SampleRecords::from_lists(4, 1, {a0, a1, a2, a1});
  const SampleRecords b = SampleRecords::from_lists(4, 1, {b0, a1, a2, b3});
  DataMetricsOptions o;
  o.alphas = {0.75};
  const DataComparison d = compare_records(a, b, o);
  EXPECT_EQ(d.pairing, Pairing::Index);
  const AlphaComparison& ac = d.alphas[0];
  EXPECT_EQ(ac.nsd, (std::vector<std::int32_t>{-1, 0, 0, std::numeric_limits<std::int32_t>::min()}));
  EXPECT_EQ(ac.nsd_summary.count, 3u);
  EXPECT_EQ(ac.nsd_summary.min, -1);
  EXPECT_EQ(ac.nsd_summary.max, 0);
  EXPECT_NEAR(ac.nsd_summary.mean, -1.0 / 3, 1e-12);
  EXPECT_EQ(ac.reached_a, 4u);
  EXPECT_EQ(ac.reached_b, 3u);
  EXPECT_EQ(ac.reached_both, 3u);
  const CorrChannel& r = ac[Channel::R];
  EXPECT_EQ(r.summary.count, 2u);
  EXPECT_NEAR(r.summary.mean, 0.0, 1e-6);  // (-1 + 1) / 2
  EXPECT_EQ(r.zero_variance, 1u);
  EXPECT_TRUE(std::isnan(r.map[2]));
  EXPECT_TRUE(std::isnan(r.map[3]));
}

TEST(CompareRecords, AutoRegistersWhenDepthsDiffer) {
  // Same material, A sampled every 1, B every 0.5 over [0, 4].
  std::vector<SampleRecord> a, b;
  for (int k = 0; k < 4; ++k) a.push_back(rec(float(k), float(k + 1), 0.1f * float(k + 1), 0.4f));
  for (int k = 0; k < 8; ++k)
    b.push_back(rec(0.5f * float(k), 0.5f * float(k + 1), 0.1f * float(k / 2 + 1), 0.23f));
  const SampleRecords ra = one_pixel(chain(a)), rb = one_pixel(chain(b));
  DataMetricsOptions o;
  o.alphas = {0.5};
  const DataComparison d = compare_records(ra, rb, o);
  EXPECT_EQ(d.pairing, Pairing::Registered);
  EXPECT_NE(d.pairing_reason.find("different depth intervals"), std::string::npos);
  EXPECT_NE(d.pairing_reason.find("pixel (0, 0)"), std::string::npos);
  // B's colour is A's colour held over each half interval: perfectly correlated.
  EXPECT_NEAR(d.alphas[0][Channel::R].summary.mean, 1.0, 1e-6);
  // Forcing index pairing pairs record k with record k: a different (worse) answer.
  o.pairing = Pairing::Index;
  const DataComparison di = compare_records(ra, rb, o);
  EXPECT_EQ(di.pairing, Pairing::Index);
  EXPECT_NE(di.pairing_reason.find("as requested"), std::string::npos);
  EXPECT_LT(di.alphas[0][Channel::R].summary.mean, 0.999);
}

TEST(CompareRecords, CountsCutRecords) {
  const auto cut = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 0.7f)});
  const auto slow = chain({rec(0, 1, 0.3f, 0.2f), rec(1, 2, 0.2f, 0.3f), rec(2, 3, 0.1f, 0.9f)});
  DataMetricsOptions o;
  o.alphas = {0.8};
  o.cut_alpha_a = 0.8;
  const DataComparison d = compare_records(one_pixel(cut), one_pixel(slow), o);
  EXPECT_EQ(d.alphas[0].records_cut, 1u);
  EXPECT_FALSE(d.alphas[0][Channel::R].summary.defined());
  EXPECT_EQ(d.alphas[0][Channel::R].zero_variance, 0u);
}

TEST(CompareRecords, RejectsBadInput) {
  EXPECT_THROW(compare_records(SampleRecords(2, 2), SampleRecords(3, 2)), Error);
  DataMetricsOptions o;
  o.alphas = {0.0};
  try {
    compare_records(SampleRecords(1, 1), SampleRecords(1, 1), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
  }
}

}  // namespace
}  // namespace dvrdiff::metrics

namespace dvrdiff::metrics {
namespace {

CorrReading reading(const char* text) { return parse_corr_reading(text); }

TEST(CorrReading, ParsesPrintsAndNamesWhatIsWrong) {
  EXPECT_TRUE(parse_corr_reading("").is_default());
  EXPECT_TRUE(parse_corr_reading("default").is_default());
  EXPECT_EQ(corr_reading_string({}), "values=composited,form=pearson,leading=keep");
  const CorrReading r = reading("values=accumulated,form=cosine,leading=drop");
  EXPECT_EQ(r.values, CorrValues::Accumulated);
  EXPECT_EQ(r.form, CorrForm::Cosine);
  EXPECT_TRUE(r.drop_leading);
  EXPECT_EQ(parse_corr_reading(corr_reading_string(r)), r);
  EXPECT_EQ(reading("form=cosine").values, CorrValues::Composited);  // parts are optional
  for (const char* bad : {"values=opacity", "form=spearman", "leading=yes", "colour=grey", "values"}) {
    try {
      parse_corr_reading(bad, "comparisons[0].corr");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find("comparisons[0].corr: \"" + std::string(bad) + "\""), std::string::npos)
          << e.what();
    }
  }
}

// The paper's Fig. 11 case: a surface of one colour and opacity makes constant sample
// vectors, where Pearson's form is undefined and the other readings are not.
TEST(CorrReading, ConstantVectorsAreDefinedUnderCosineAndAccumulated) {
  const auto a = chain({rec(0, 1, 0.45f, 0.45f), rec(1, 2, 0.45f, 0.45f), rec(2, 3, 0.45f, 0.45f),
                        rec(3, 4, 0.45f, 0.45f)});
  const auto b = chain({rec(0, 1, 0.3f, 0.3f), rec(1, 2, 0.3f, 0.3f), rec(2, 3, 0.3f, 0.3f),
                        rec(3, 4, 0.3f, 0.3f)});
  EXPECT_EQ(pixel_corr(a, b, 0.75, Pairing::Index).status, CorrStatus::ZeroVariance);
  const PixelCorr cos = pixel_corr(a, b, 0.75, Pairing::Index, 1, 1, 1e-5, reading("form=cosine"));
  ASSERT_EQ(cos.status, CorrStatus::Defined);
  EXPECT_NEAR(*cos.corr[std::size_t(Channel::A)], 1.0, 1e-12);  // parallel vectors
  // Accumulated: 1 - (1 - a)^k, by hand, then Pearson of the two.
  const PixelCorr acc = pixel_corr(a, b, 0.75, Pairing::Index, 1, 1, 1e-5, reading("values=accumulated"));
  ASSERT_EQ(acc.status, CorrStatus::Defined);
  std::vector<double> va, vb;
  for (int k = 1; k <= int(acc.entries); ++k) {
    va.push_back(1 - std::pow(1 - double(0.45f), k));
    vb.push_back(1 - std::pow(1 - double(0.3f), k));
  }
  EXPECT_NEAR(*acc.corr[std::size_t(Channel::A)], *pearson(va, vb), 1e-6);
  EXPECT_LT(*acc.corr[std::size_t(Channel::A)], 1.0);
}

TEST(CorrReading, ClassifiedValuesAreTheUnassociatedColourAndTheRawOpacity) {
  // A's associated colour follows its opacity (colour 0.5 unassociated), B's does not.
  std::vector<SampleRecord> a = chain({rec(0, 1, 0.1f, 0.2f), rec(1, 2, 0.2f, 0.4f), rec(2, 3, 0.3f, 0.6f)});
  const auto b = chain({rec(0, 1, 0.3f, 0.3f), rec(1, 2, 0.1f, 0.5f), rec(2, 3, 0.2f, 0.9f)});
  for (auto& r : a) r.alpha_raw = 1.5f * r.alpha;  // before the correction
  const PixelCorr composited = pixel_corr(a, b, 0.8, Pairing::Index);
  ASSERT_TRUE(composited.corr[0].has_value());
  const PixelCorr classified = pixel_corr(a, b, 0.8, Pairing::Index, 1, 1, 1e-5, reading("values=classified"));
  EXPECT_FALSE(classified.corr[0].has_value());  // A's unassociated colour is constant
  // The opacity channel reads alpha_raw: a multiple of alpha, so the same correlation.
  ASSERT_TRUE(classified.corr[std::size_t(Channel::A)].has_value());
  EXPECT_NEAR(*classified.corr[std::size_t(Channel::A)], *composited.corr[std::size_t(Channel::A)], 1e-6);
}

TEST(CorrReading, RegisteredAccumulatedValuesCarryOverGaps) {
  // A has a gap at [1, 2]; B covers it. A's accumulated opacity there is still its first
  // record's (0.5), not 0.
  const auto a = chain({rec(0, 1, 0.1f, 0.5f), rec(2, 3, 0.2f, 0.5f)});
  const auto b = chain({rec(0, 1, 0.1f, 0.2f), rec(1, 2, 0.1f, 0.3f), rec(2, 3, 0.1f, 0.9f)});
  const PixelCorr pc = pixel_corr(a, b, 0.75, Pairing::Registered, 1, 1, 1e-5, reading("values=accumulated"));
  ASSERT_EQ(pc.status, CorrStatus::Defined);
  EXPECT_EQ(pc.entries, 3u);
  const std::vector<double> va{0.5, 0.5, 0.75};
  const std::vector<double> vb{0.2, 1 - 0.8 * 0.7, 1 - 0.8 * 0.7 * 0.1};
  EXPECT_NEAR(*pc.corr[std::size_t(Channel::A)], *pearson(va, vb), 1e-6);
}

TEST(CorrReading, DroppingTheLeadingEntriesStartsWhereBothHaveBegun) {
  // B begins one interval later: its first registered entry is 0.
  const auto a = chain({rec(0, 1, 0.1f, 0.3f), rec(1, 2, 0.4f, 0.4f), rec(2, 3, 0.2f, 0.5f), rec(3, 4, 0.3f, 0.6f)});
  const auto b = chain({rec(1, 2, 0.3f, 0.2f), rec(2, 3, 0.1f, 0.6f), rec(3, 4, 0.2f, 0.8f)});
  const PixelCorr keep = pixel_corr(a, b, 0.8, Pairing::Registered);
  const PixelCorr drop = pixel_corr(a, b, 0.8, Pairing::Registered, 1, 1, 1e-5, reading("leading=drop"));
  EXPECT_EQ(keep.entries, 4u);
  EXPECT_EQ(drop.entries, 3u);
  const std::vector<double> va{0.4, 0.5, 0.6}, vb{0.2, 0.6, 0.8};
  EXPECT_NEAR(*drop.corr[std::size_t(Channel::A)], *pearson(va, vb), 1e-6);
}

// "Normalized" vectors (Eq. 8): scaling a side's vector by a constant, by its length or by
// its mean, does not change either form, which is why normalisation is not a reading.
TEST(CorrReading, ScalingASideChangesNeitherForm) {
  const auto a = chain({rec(0, 1, 0.1f, 0.2f), rec(1, 2, 0.4f, 0.3f), rec(2, 3, 0.2f, 0.5f), rec(3, 4, 0.3f, 0.6f)});
  auto b = chain({rec(0, 1, 0.3f, 0.1f), rec(1, 2, 0.1f, 0.5f), rec(2, 3, 0.2f, 0.3f), rec(3, 4, 0.25f, 0.9f)});
  for (const char* form : {"form=pearson", "form=cosine"}) {
    const PixelCorr before = pixel_corr(a, b, 0.8, Pairing::Index, 1, 1, 1e-5, reading(form));
    auto scaled = b;
    for (auto& r : scaled) r.r = r.g = r.b = r.r * 0.25f;  // exact in float
    const PixelCorr after = pixel_corr(a, scaled, 0.8, Pairing::Index, 1, 1, 1e-5, reading(form));
    ASSERT_TRUE(before.corr[0] && after.corr[0]) << form;
    EXPECT_NEAR(*before.corr[0], *after.corr[0], 1e-12) << form;
  }
}

}  // namespace
}  // namespace dvrdiff::metrics

namespace dvrdiff::metrics {
namespace {

// Records that were not cut (cut alpha 1: complete) are complete even where a pixel's
// accumulated opacity saturates at 1, as splats over dense data do: such a pixel is compared,
// not counted as "records cut" (a deep EXR of a complete render read back is this case).
TEST(PixelCorr, CompleteRecordsThatSaturateAreNotCut) {
  const auto saturated = chain({rec(0, 1, 0.1f, 0.5f), rec(1, 2, 0.2f, 1.0f)});  // reaches 1
  ASSERT_EQ(saturated.back().accumulated_alpha, 1.0f);
  const auto slow = chain({rec(0, 1, 0.3f, 0.2f), rec(1, 2, 0.2f, 0.3f), rec(2, 3, 0.1f, 0.9f)});
  for (Pairing p : {Pairing::Index, Pairing::Registered}) {
    EXPECT_NE(pixel_corr(saturated, slow, 0.8, p, 1.0).status, CorrStatus::RecordsCut) << int(p);
    // Cut at 0.95 they may have stopped early: then the window past them is refused.
    EXPECT_EQ(pixel_corr(saturated, slow, 0.8, p, 0.95).status, CorrStatus::RecordsCut);
  }
}

}  // namespace
}  // namespace dvrdiff::metrics
