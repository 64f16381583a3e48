// Data-level metrics from sample records: NS, NSD, Corr, MeanCorr, depth reached, cells.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "base/error.hpp"
#include "metrics/metrics.hpp"
#include "metrics/summary_impl.hpp"

namespace dvrdiff::metrics {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::int32_t kNsdUndefined = std::numeric_limits<std::int32_t>::min();

template <class F>
void parallel_pixels(std::size_t n, int threads, F&& body) {
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t p = r.begin(); p < r.end(); ++p) body(p);
                      });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(run);
  } else {
    run();
  }
}

bool close(double x, double y, double tolerance) noexcept {
  return std::abs(x - y) <= tolerance * std::max({1.0, std::abs(x), std::abs(y)});
}

std::array<double, kChannelCount> values_of(const SampleRecord& r) noexcept {
  return {double(r.r), double(r.g), double(r.b), double(r.alpha), grey(r.r, r.g, r.b)};
}

using Values = std::array<double, kChannelCount>;

// The values Corr correlates for each record of one side, under a reading.
void reading_values(std::span<const SampleRecord> r, CorrValues how, std::vector<Values>& out) {
  out.resize(r.size());
  double cr = 0, cg = 0, cb = 0, ca = 0;  // accumulated front to back ("over")
  for (std::size_t i = 0; i < r.size(); ++i) {
    const SampleRecord& x = r[i];
    switch (how) {
      case CorrValues::Composited: out[i] = values_of(x); break;
      case CorrValues::Classified: {
        // Unassociated: the associated colour over its opacity; an emission-only record
        // (opacity 0) keeps its colour.
        const double k = x.alpha > 0 ? 1.0 / double(x.alpha) : 1.0;
        const double r0 = x.r * k, g0 = x.g * k, b0 = x.b * k;
        out[i] = {r0, g0, b0, double(x.alpha_raw), grey(r0, g0, b0)};
        break;
      }
      case CorrValues::Accumulated: {
        const double keep = 1.0 - ca;
        cr += keep * x.r;
        cg += keep * x.g;
        cb += keep * x.b;
        ca += keep * x.alpha;
        out[i] = {cr, cg, cb, ca, grey(cr, cg, cb)};
        break;
      }
    }
  }
}

// Whether a side's records may stop before its contributions did: never when they were not
// cut (cut_alpha 1, DataMetricsOptions: complete), even where a pixel saturates at 1.
bool is_cut(std::span<const SampleRecord> recs, double cut_alpha) noexcept {
  return cut_alpha < 1.0 && !recs.empty() && recs.back().accumulated_alpha >= float(cut_alpha);
}

// What is known of one side's records at one pixel: how they were cut (cut_alpha), and,
// when the engine said (DataMetricsOptions::complete_to_*), what was left out.
struct SideCut {
  double cut_alpha = 1.0;
  bool known = false;
  float complete_to = INFINITY;  // every record starting before it is there
  std::uint32_t prefix = 0;      // the first `prefix` records are the first in order
};

SideCut side_cut(double cut_alpha, std::span<const float> complete_to, std::span<const std::uint32_t> prefix,
                 std::size_t p) noexcept {
  SideCut c;
  c.cut_alpha = cut_alpha;
  if (!complete_to.empty() && !prefix.empty()) {
    c.known = true;
    c.complete_to = complete_to[p];
    c.prefix = prefix[p];
  }
  return c;
}

// Whether each record starts where the one before it ends or later (a ray's records): then
// records cut at an opacity hold every record that starts before the last one ends.
bool in_depth_order(std::span<const SampleRecord> r, double tol) noexcept {
  for (std::size_t i = 1; i < r.size(); ++i)
    if (double(r[i].t0) < double(r[i - 1].t1) - tol * std::max(1.0, std::abs(double(r[i - 1].t1)))) return false;
  return true;
}

std::int32_t distinct_sources(std::span<const SampleRecord> recs, std::vector<std::uint32_t>& tmp) {
  // Consecutive repeats first (a ray stays in a cell for several records); a monotone list
  // of run heads is already distinct, anything else is sorted.
  tmp.clear();
  std::uint32_t last = kNoSource;
  for (const auto& r : recs)
    if (r.source != kNoSource && r.source != last) {
      tmp.push_back(r.source);
      last = r.source;
    }
  if (tmp.size() <= 1) return std::int32_t(tmp.size());
  bool inc = true, dec = true;
  for (std::size_t i = 1; i < tmp.size(); ++i) {
    inc = inc && tmp[i] > tmp[i - 1];
    dec = dec && tmp[i] < tmp[i - 1];
  }
  if (inc || dec) return std::int32_t(tmp.size());
  std::sort(tmp.begin(), tmp.end());
  return std::int32_t(std::unique(tmp.begin(), tmp.end()) - tmp.begin());
}

std::string alpha_string(double alpha) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", alpha);
  return buf;
}

void check_alpha(double alpha) {
  if (!(alpha > 0 && alpha <= 1))
    throw Error(ErrorKind::Usage,
                "alpha " + std::to_string(alpha) + " (expected an opacity in (0, 1])");
}

// Pearson correlation of every channel over n value tuples; same zero-variance rule as
// pearson(). Two passes, all channels together.
std::array<std::optional<double>, kChannelCount> pearson_all(const Values* v, const Values* w,
                                                             std::size_t n) noexcept {
  std::array<std::optional<double>, kChannelCount> out{};
  if (n < 2) return out;
  Values mv{}, mw{}, maxv{}, maxw{};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      mv[c] += v[i][c];
      mw[c] += w[i][c];
      maxv[c] = std::max(maxv[c], std::abs(v[i][c]));
      maxw[c] = std::max(maxw[c], std::abs(w[i][c]));
    }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    mv[c] /= double(n);
    mw[c] /= double(n);
  }
  Values svv{}, sww{}, svw{};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const double dv = v[i][c] - mv[c], dw = w[i][c] - mw[c];
      svv[c] += dv * dv;
      sww[c] += dw * dw;
      svw[c] += dv * dw;
    }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const double fv = 1e-6 * maxv[c], fw = 1e-6 * maxw[c];
    if (svv[c] <= double(n) * fv * fv || sww[c] <= double(n) * fw * fw) continue;
    out[c] = std::clamp(svw[c] / std::sqrt(svv[c] * sww[c]), -1.0, 1.0);
  }
  return out;
}

// The uncentred form: sum v w / sqrt(sum v^2 sum w^2), the inner product of the
// length-normalised vectors; undefined where a vector is 0 (or has fewer than 2 entries,
// as Pearson).
std::array<std::optional<double>, kChannelCount> cosine_all(const Values* v, const Values* w,
                                                            std::size_t n) noexcept {
  std::array<std::optional<double>, kChannelCount> out{};
  if (n < 2) return out;
  Values svv{}, sww{}, svw{};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      svv[c] += v[i][c] * v[i][c];
      sww[c] += w[i][c] * w[i][c];
      svw[c] += v[i][c] * w[i][c];
    }
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (svv[c] > 0 && sww[c] > 0) out[c] = std::clamp(svw[c] / std::sqrt(svv[c] * sww[c]), -1.0, 1.0);
  return out;
}

struct Scratch {
  bool force_general = false;  // tests: the general registration even where the fast one applies
  std::vector<double> tmp_a, tmp_b;
  std::vector<std::array<double, kChannelCount>> va, vb;
  std::vector<Values> xa, xb;  // per record, the values of the reading
  std::vector<std::uint32_t> sources;
  RegisteredVectors reg;
  std::vector<double> bounds;
  std::vector<int> cover_a, cover_b;
  std::vector<std::array<double, kChannelCount>> sum_a, sum_b;
  std::vector<int> point_a, point_b;  // zero-length records per boundary
  std::vector<std::array<double, kChannelCount>> psum_a, psum_b;
};

// Records in the window (t0 < end - end_tol) of a side, when they are sorted, of positive
// length and do not overlap: the case of every ray-cast and cell-projected pixel. Returns
// how many there are, or -1 when the side needs the general algorithm.
std::ptrdiff_t simple_window(std::span<const SampleRecord> r, double end, double end_tol, double tol) noexcept {
  std::size_t n = 0;
  double last_t1 = -std::numeric_limits<double>::infinity();
  for (; n < r.size(); ++n) {
    const double t0 = r[n].t0, t1 = r[n].t1;
    if (!(t0 < end - end_tol)) break;
    if (!(t1 > t0) || close(t0, t1, tol)) return -1;
    if (t0 < last_t1 && !close(t0, last_t1, tol)) return -1;
    last_t1 = t1;
  }
  for (std::size_t i = n; i < r.size(); ++i)
    if (double(r[i].t0) < end - end_tol) return -1;  // unsorted
  return std::ptrdiff_t(n);
}

// The same registration as the general algorithm below, in linear time: merge the two sorted
// boundary lists, then walk the sub-intervals with one cursor per side.
// xa, xb: each record's values; `carry`: a side that covers no part of a sub-interval keeps
// the value of its last record before it (accumulated values) instead of 0.
void register_simple(std::span<const SampleRecord> a, std::size_t na, std::span<const SampleRecord> b,
                     std::size_t nb, double end, double tol, Scratch& s, RegisteredVectors& out,
                     bool with_depths, const Values* xa, const Values* xb, bool carry) {
  auto& bd = s.bounds;
  auto& ta = s.tmp_a;
  auto& tb = s.tmp_b;
  ta.clear();
  tb.clear();
  for (std::size_t i = 0; i < na; ++i) {
    ta.push_back(a[i].t0);
    ta.push_back(std::min(double(a[i].t1), end));
  }
  for (std::size_t i = 0; i < nb; ++i) {
    tb.push_back(b[i].t0);
    tb.push_back(std::min(double(b[i].t1), end));
  }
  ta.push_back(end);
  bd.resize(ta.size() + tb.size());
  std::merge(ta.begin(), ta.end(), tb.begin(), tb.end(), bd.begin());
  std::size_t m = 0;
  for (std::size_t i = 0; i < bd.size(); ++i)
    if (m == 0 || !close(bd[i], bd[m - 1], tol)) bd[m++] = bd[i];
  bd.resize(m);
  std::size_t ia = 0, ib = 0;
  for (std::size_t k = 0; k + 1 < m; ++k) {
    const double mid = 0.5 * (bd[k] + bd[k + 1]);
    while (ia < na && double(a[ia].t1) <= mid) ++ia;
    while (ib < nb && double(b[ib].t1) <= mid) ++ib;
    const bool ca = ia < na && double(a[ia].t0) <= mid, cb = ib < nb && double(b[ib].t0) <= mid;
    if (!ca && !cb) continue;
    if (with_depths) {
      out.t0.push_back(bd[k]);
      out.t1.push_back(bd[k + 1]);
    }
    out.a.push_back(ca ? xa[ia] : carry && ia > 0 ? xa[ia - 1] : Values{});
    out.b.push_back(cb ? xb[ib] : carry && ib > 0 ? xb[ib - 1] : Values{});
  }
}

// xa, xb: each record's values (values_of when null); `carry` as in register_simple, and
// where records overlap, a sub-interval takes the value of the latest covering record in
// the side's order instead of the sum.
void register_into(std::span<const SampleRecord> a, std::span<const SampleRecord> b, double end,
                   double tol, Scratch& s, RegisteredVectors& out, bool with_depths = true,
                   const Values* xa = nullptr, const Values* xb = nullptr, bool carry = false) {
  if (!xa || !xb) {
    reading_values(a, CorrValues::Composited, s.xa);
    reading_values(b, CorrValues::Composited, s.xb);
    xa = s.xa.data();
    xb = s.xb.data();
  }
  out.t0.clear();
  out.t1.clear();
  out.a.clear();
  out.b.clear();
  const double end_tol = tol * std::max(1.0, std::abs(end));
  const std::ptrdiff_t na = simple_window(a, end, end_tol, tol), nb = simple_window(b, end, end_tol, tol);
  if (na >= 0 && nb >= 0 && !s.force_general) {
    register_simple(a, std::size_t(na), b, std::size_t(nb), end, tol, s, out, with_depths, xa, xb, carry);
    return;
  }
  auto in_window = [&](const SampleRecord& r) { return double(r.t0) < end - end_tol; };
  auto& bd = s.bounds;
  bd.clear();
  bd.push_back(end);
  for (auto side : {a, b})
    for (const auto& r : side)
      if (in_window(r)) {
        bd.push_back(r.t0);
        bd.push_back(std::min(double(r.t1), end));
      }
  std::sort(bd.begin(), bd.end());
  std::size_t m = 0;
  for (std::size_t i = 0; i < bd.size(); ++i)
    if (m == 0 || !close(bd[i], bd[m - 1], tol)) bd[m++] = bd[i];
  bd.resize(m);
  const std::size_t segs = m ? m - 1 : 0;
  s.cover_a.assign(segs, 0);
  s.cover_b.assign(segs, 0);
  s.sum_a.assign(segs, {});
  s.sum_b.assign(segs, {});
  s.point_a.assign(m, 0);
  s.point_b.assign(m, 0);
  s.psum_a.assign(m, {});
  s.psum_b.assign(m, {});
  auto index_of = [&](double t) {
    // The merged boundary closest to t (t was one of the merged values).
    auto it = std::lower_bound(bd.begin(), bd.end(), t);
    std::size_t i = std::size_t(it - bd.begin());
    if (i == bd.size()) --i;
    if (i > 0 && std::abs(bd[i - 1] - t) < std::abs(bd[i] - t)) --i;
    return i;
  };
  auto add_side = [&](std::span<const SampleRecord> side, const Values* x, std::vector<int>& cover,
                      std::vector<std::array<double, kChannelCount>>& sum, std::vector<int>& point,
                      std::vector<std::array<double, kChannelCount>>& psum) {
    for (std::size_t q = 0; q < side.size(); ++q) {
      const SampleRecord& r = side[q];
      if (!in_window(r)) continue;
      const Values& v = x[q];
      const std::size_t i0 = index_of(r.t0), i1 = index_of(std::min(double(r.t1), end));
      if (i1 <= i0) {
        point[i0] += 1;
        if (carry) psum[i0] = v;  // the latest in order
        else
          for (std::size_t c = 0; c < kChannelCount; ++c) psum[i0][c] += v[c];
        continue;
      }
      for (std::size_t k = i0; k < i1; ++k) {
        cover[k] += 1;
        if (carry) sum[k] = v;
        else
          for (std::size_t c = 0; c < kChannelCount; ++c) sum[k][c] += v[c];
      }
    }
  };
  add_side(a, xa, s.cover_a, s.sum_a, s.point_a, s.psum_a);
  add_side(b, xb, s.cover_b, s.sum_b, s.point_b, s.psum_b);
  Values last_a{}, last_b{};  // carried values
  // One entry over [t0, t1]: each side's value there (summed, or with `carry` the latest, and
  // the side's last value where it has none).
  auto entry = [&](double t0, double t1, bool has_a, bool has_b, const Values& va, const Values& vb) {
    out.t0.push_back(t0);
    out.t1.push_back(t1);
    if (carry) {
      if (has_a) last_a = va;
      if (has_b) last_b = vb;
      out.a.push_back(last_a);
      out.b.push_back(last_b);
    } else {
      out.a.push_back(va);
      out.b.push_back(vb);
    }
  };
  for (std::size_t k = 0; k < m; ++k) {
    if (s.point_a[k] || s.point_b[k]) entry(bd[k], bd[k], s.point_a[k], s.point_b[k], s.psum_a[k], s.psum_b[k]);
    if (k < segs && (s.cover_a[k] || s.cover_b[k]))
      entry(bd[k], bd[k + 1], s.cover_a[k], s.cover_b[k], s.sum_a[k], s.sum_b[k]);
  }
}

PixelCorr pixel_corr_impl(std::span<const SampleRecord> a, std::span<const SampleRecord> b,
                          std::int32_t ns_a, std::int32_t ns_b, Pairing pairing, const SideCut& cut_a,
                          const SideCut& cut_b, double tol, Scratch& s, const CorrReading& reading) {
  PixelCorr pc;
  pc.ns_a = ns_a;
  pc.ns_b = ns_b;
  if (ns_a < 0 || ns_b < 0) {
    pc.status = CorrStatus::NotReached;
    return pc;
  }
  const std::size_t n = std::size_t(std::max(ns_a, ns_b));
  const double end = std::max(double(a[std::size_t(ns_a) - 1].t1), double(b[std::size_t(ns_b) - 1].t1));
  const std::vector<std::array<double, kChannelCount>>* v = nullptr;
  const std::vector<std::array<double, kChannelCount>>* w = nullptr;
  if (pairing == Pairing::Index) {
    // The first n records of each side, in order.
    auto short_of = [&](std::span<const SampleRecord> r, const SideCut& cut) {
      return cut.known ? cut.prefix < n : r.size() < n && is_cut(r, cut.cut_alpha);
    };
    if (short_of(a, cut_a) || short_of(b, cut_b)) {
      pc.status = CorrStatus::RecordsCut;
      return pc;
    }
    // A side with fewer than n records gives 0 for the missing entries, or with accumulated
    // values keeps its last one.
    const bool carry = reading.values == CorrValues::Accumulated;
    for (auto [side, vec] : {std::pair{a, &s.va}, std::pair{b, &s.vb}}) {
      reading_values(side.first(std::min(n, side.size())), reading.values, *vec);
      vec->resize(n, carry && !vec->empty() ? vec->back() : Values{});
    }
    v = &s.va;
    w = &s.vb;
  } else {
    // Every record that starts before the window's end (register_into's in_window). Known:
    // as the engine said. Otherwise, for records in depth order, those up to the last one
    // that ends before the end; records that overlap in depth (object order) may have left
    // out a later one that starts before it, unless they were not cut at all.
    const double end_tol = tol * std::max(1.0, std::abs(end));
    auto short_of = [&](std::span<const SampleRecord> r, const SideCut& cut) {
      if (cut.known) return double(cut.complete_to) < end - end_tol;
      if (!is_cut(r, cut.cut_alpha)) return false;
      if (!in_depth_order(r, tol)) return true;
      double last = -std::numeric_limits<double>::infinity();
      for (const auto& x : r) last = std::max(last, double(x.t1));
      return last < end - end_tol;
    };
    if (short_of(a, cut_a) || short_of(b, cut_b)) {
      pc.status = CorrStatus::RecordsCut;
      return pc;
    }
    reading_values(a, reading.values, s.xa);
    reading_values(b, reading.values, s.xb);
    register_into(a, b, end, tol, s, s.reg, false, s.xa.data(), s.xb.data(),
                  reading.values == CorrValues::Accumulated);
    v = &s.reg.a;
    w = &s.reg.b;
  }
  // Leading entries in which one side has not begun (all of its channels 0).
  std::size_t first = 0;
  if (reading.drop_leading) {
    auto started = [](const Values& x) {
      for (double c : x)
        if (c != 0) return true;
      return false;
    };
    while (first < v->size() && !(started((*v)[first]) && started((*w)[first]))) ++first;
  }
  const std::size_t count = v->size() - first;
  pc.entries = count;
  pc.corr = reading.form == CorrForm::Cosine ? cosine_all(v->data() + first, w->data() + first, count)
                                             : pearson_all(v->data() + first, w->data() + first, count);
  bool any = false;
  for (const auto& c : pc.corr) any = any || c.has_value();
  pc.status = any ? CorrStatus::Defined : CorrStatus::ZeroVariance;
  return pc;
}

}  // namespace

// ---- One rendering --------------------------------------------------------------------------

std::int32_t ns_alpha(std::span<const SampleRecord> records, double alpha) noexcept {
  const float a = float(alpha);
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].accumulated_alpha >= a) return std::int32_t(i + 1);
  return -1;
}

void deepen_records_until(std::vector<float>& until, const SampleRecords& other, std::span<const double> alphas) {
  until.resize(other.pixel_count(), -INFINITY);
  for (std::size_t p = 0; p < other.pixel_count(); ++p) {
    const auto records = other.pixel(p);
    for (const double alpha : alphas) {
      const std::int32_t ns = ns_alpha(records, alpha);
      if (ns > 0) until[p] = std::max(until[p], records[std::size_t(ns) - 1].t1);
    }
  }
}

namespace {
float depth_at(std::span<const SampleRecord> records, std::int32_t ns, double alpha) noexcept {
  const SampleRecord& r = records[std::size_t(ns) - 1];
  const double before = ns > 1 ? double(records[std::size_t(ns) - 2].accumulated_alpha) : 0.0;
  double f = 0;
  const double ak = double(r.alpha);
  if (r.t1 > r.t0 && ak > 0 && ak < 1 && before < alpha) {
    f = std::log((1 - alpha) / (1 - before)) / std::log(1 - ak);
    if (!std::isfinite(f)) f = 1;
    f = std::clamp(f, 0.0, 1.0);
  }
  return float(double(r.t0) + f * (double(r.t1) - double(r.t0)));
}
}  // namespace

float depth_alpha(std::span<const SampleRecord> records, double alpha) noexcept {
  const std::int32_t ns = ns_alpha(records, alpha);
  return ns < 0 ? kNaN : depth_at(records, ns, alpha);
}

std::int32_t cells_alpha(std::span<const SampleRecord> records, double alpha) {
  const std::int32_t ns = ns_alpha(records, alpha);
  if (ns < 0) return -1;
  std::vector<std::uint32_t> tmp;
  return distinct_sources(records.first(std::size_t(ns)), tmp);
}

ThresholdMaps threshold_maps(const SampleRecords& records, double alpha, int threads) {
  check_alpha(alpha);
  ThresholdMaps m;
  m.alpha = alpha;
  const std::size_t n = records.pixel_count();
  m.ns.assign(n, -1);
  m.depth.assign(n, kNaN);
  m.penetration.assign(n, kNaN);
  m.cells.assign(n, -1);
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> tmp;
  parallel_pixels(n, threads, [&](std::size_t p) {
    const auto recs = records.pixel(p);
    const std::int32_t ns = ns_alpha(recs, alpha);
    m.ns[p] = ns;
    if (ns < 0) return;
    m.depth[p] = depth_at(recs, ns, alpha);
    m.penetration[p] = m.depth[p] - recs.front().t0;
    m.cells[p] = distinct_sources(recs.first(std::size_t(ns)), tmp.local());
  });
  for (std::size_t p = 0; p < n; ++p) {
    m.reached += m.ns[p] >= 0;
    m.with_records += records.count(p) > 0;
  }
  return m;
}

// ---- Two renderings -------------------------------------------------------------------------

const char* pairing_name(Pairing p) noexcept {
  switch (p) {
    case Pairing::Auto: return "auto";
    case Pairing::Index: return "index";
    case Pairing::Registered: return "registered";
  }
  return "?";
}

const char* corr_status_name(CorrStatus s) noexcept {
  switch (s) {
    case CorrStatus::Defined: return "defined";
    case CorrStatus::NotReached: return "not reached";
    case CorrStatus::ZeroVariance: return "zero variance";
    case CorrStatus::RecordsCut: return "records cut";
  }
  return "?";
}

std::string corr_reading_string(const CorrReading& r) {
  const char* values = r.values == CorrValues::Composited   ? "composited"
                       : r.values == CorrValues::Classified ? "classified"
                                                            : "accumulated";
  return std::string("values=") + values + ",form=" + (r.form == CorrForm::Pearson ? "pearson" : "cosine") +
         ",leading=" + (r.drop_leading ? "drop" : "keep");
}

CorrReading parse_corr_reading(std::string_view text, const std::string& where) {
  CorrReading r;
  if (text.empty() || text == "default") return r;
  auto bad = [&](std::string_view part, const char* expected) {
    throw Error(ErrorKind::Usage, where + ": \"" + std::string(part) + "\" (expected " + expected + ")");
  };
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string_view part = text.substr(pos, comma - pos);
    const std::size_t eq = part.find('=');
    if (eq == std::string_view::npos) bad(part, "key=value with the keys values, form and leading");
    const std::string_view key = part.substr(0, eq), value = part.substr(eq + 1);
    if (key == "values") {
      if (value == "composited") r.values = CorrValues::Composited;
      else if (value == "classified") r.values = CorrValues::Classified;
      else if (value == "accumulated") r.values = CorrValues::Accumulated;
      else bad(part, "values=composited, classified or accumulated");
    } else if (key == "form") {
      if (value == "pearson") r.form = CorrForm::Pearson;
      else if (value == "cosine") r.form = CorrForm::Cosine;
      else bad(part, "form=pearson or cosine");
    } else if (key == "leading") {
      if (value == "keep") r.drop_leading = false;
      else if (value == "drop") r.drop_leading = true;
      else bad(part, "leading=keep or drop");
    } else {
      bad(part, "the keys values, form and leading");
    }
    pos = comma + 1;
  }
  return r;
}

std::optional<double> pearson(std::span<const double> v, std::span<const double> w) {
  if (v.size() != w.size())
    throw Error(ErrorKind::Size, "pearson: vectors of different sizes (" + std::to_string(v.size()) + " and " +
                                     std::to_string(w.size()) + ")");
  std::vector<Values> a(v.size()), b(w.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    a[i][0] = v[i];
    b[i][0] = w[i];
  }
  return pearson_all(a.data(), b.data(), a.size())[0];
}

bool same_depths(std::span<const SampleRecord> a, std::span<const SampleRecord> b, std::size_t n,
                 double tolerance) noexcept {
  if (a.size() < n || b.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!close(a[i].t0, b[i].t0, tolerance) || !close(a[i].t1, b[i].t1, tolerance)) return false;
  return true;
}

RegisteredVectors register_pixel(std::span<const SampleRecord> a, std::span<const SampleRecord> b,
                                 double end, double tolerance, bool general_algorithm) {
  Scratch s;
  s.force_general = general_algorithm;
  RegisteredVectors out;
  register_into(a, b, end, tolerance, s, out);
  return out;
}

PixelCorr pixel_corr(std::span<const SampleRecord> a, std::span<const SampleRecord> b, double alpha,
                     Pairing pairing, double cut_alpha_a, double cut_alpha_b, double tolerance, const CorrReading& reading) {
  check_alpha(alpha);
  if (pairing == Pairing::Auto)
    throw Error(ErrorKind::Usage, "pixel_corr: pairing must be index or registered");
  Scratch s;
  return pixel_corr_impl(a, b, ns_alpha(a, alpha), ns_alpha(b, alpha), pairing, side_cut(cut_alpha_a, {}, {}, 0),
                         side_cut(cut_alpha_b, {}, {}, 0), tolerance, s, reading);
}

std::vector<float> AlphaComparison::nsd_float() const {
  std::vector<float> out(nsd.size());
  for (std::size_t i = 0; i < nsd.size(); ++i)
    out[i] = nsd[i] == kNsdUndefined ? kNaN : float(nsd[i]);
  return out;
}

namespace {

void init_maps(ThresholdMaps& m, double alpha, std::size_t n) {
  m.alpha = alpha;
  m.ns.assign(n, -1);
  m.depth.assign(n, kNaN);
  m.penetration.assign(n, kNaN);
  m.cells.assign(n, -1);
}

void threshold_pixel(ThresholdMaps& m, std::size_t p, std::span<const SampleRecord> recs, double alpha,
                     std::vector<std::uint32_t>& tmp) {
  const std::int32_t ns = ns_alpha(recs, alpha);
  m.ns[p] = ns;
  if (ns < 0) return;
  m.depth[p] = depth_at(recs, ns, alpha);
  m.penetration[p] = m.depth[p] - recs.front().t0;
  m.cells[p] = distinct_sources(recs.first(std::size_t(ns)), tmp);
}

Summary summarize_nsd(const std::vector<std::int32_t>& nsd) noexcept {
  // -1 is a valid NSD, so not summarize(span<int32>): skip INT32_MIN instead.
  return detail::summarize_where(std::span<const std::int32_t>(nsd),
                                 [](std::int32_t v) { return v != kNsdUndefined; });
}

}  // namespace

// Throws an Error of kind Size (exit 5) unless a and b are of one size.
void check_same_size(const SampleRecords& a, const SampleRecords& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw Error(ErrorKind::Size, "the sample records differ in size: " +
                                      std::to_string(a.width()) + "x" + std::to_string(a.height()) +
                                      " and " + std::to_string(b.width()) + "x" +
                                      std::to_string(b.height()));
}

// The state of a comparison made band by band: the maps of the whole image, filled as the
// bands come.
struct RecordsComparison::State {
  DataMetricsOptions o;
  DataComparison d;
  std::size_t n = 0, na = 0;
  std::vector<std::vector<std::uint8_t>> matched, status;
  tbb::enumerable_thread_specific<Scratch> scratch;
  bool mismatch = false;  // auto pairing: a pixel where the depths differ was seen
  // Auto pairing, before any mismatch, over bands of part of the image: Corr registered
  // onto common depths too, kept aside for the bands done (index pairing, kept in the maps,
  // may turn out not to be the comparison's pairing once a later band's depths differ).
  std::vector<std::vector<std::uint8_t>> registered_status;
  std::vector<std::array<std::vector<float>, kChannelCount>> registered_corr;
  std::vector<std::array<std::size_t, 2>> registered_bands;
  bool finished = false;

  // Corr of pixel p at alpha ai under `pairing`, written to status_out and corr_out.
  void corr_pixel(const SampleRecords& a, const SampleRecords& b, std::size_t ai, std::size_t p, Pairing pairing,
                  Scratch& s, std::vector<std::uint8_t>& status_out,
                  std::array<std::vector<float>, kChannelCount>* corr_out) {
    auto& ac = d.alphas[ai];
    const PixelCorr pc = pixel_corr_impl(a.pixel(p), b.pixel(p), ac.a.ns[p], ac.b.ns[p], pairing,
                                         side_cut(o.cut_alpha_a, o.complete_to_a, o.prefix_a, p),
                                         side_cut(o.cut_alpha_b, o.complete_to_b, o.prefix_b, p),
                                         o.depth_tolerance, s, o.corr);
    status_out[p] = std::uint8_t(pc.status);
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const float v = pc.corr[c] ? float(*pc.corr[c]) : kNaN;
      if (corr_out) (*corr_out)[c][p] = v;
      else ac.corr[c].map[p] = v;
    }
  }
  // Corr registered onto common depths at every pixel of [p0, p1) where both reach an alpha.
  void register_band(const SampleRecords& a, const SampleRecords& b, std::size_t p0, std::size_t p1, bool aside) {
    parallel_pixels(p1 - p0, o.threads, [&](std::size_t q) {
      const std::size_t p = p0 + q;
      auto& s = scratch.local();
      for (std::size_t ai = 0; ai < na; ++ai)
        if (d.alphas[ai].a.ns[p] >= 0 && d.alphas[ai].b.ns[p] >= 0)
          corr_pixel(a, b, ai, p, Pairing::Registered, s, aside ? registered_status[ai] : status[ai],
                     aside ? &registered_corr[ai] : nullptr);
    });
  }
};

RecordsComparison::RecordsComparison(int width, int height, const DataMetricsOptions& o)
    : s_(std::make_unique<State>()) {
  if (width < 0 || height < 0)
    throw Error(ErrorKind::Internal, "RecordsComparison: a negative size " + std::to_string(width) + "x" +
                                         std::to_string(height));
  if (o.alphas.empty()) throw Error(ErrorKind::Usage, "no alpha threshold given");
  for (const double al : o.alphas) check_alpha(al);
  State& st = *s_;
  st.o = o;
  DataComparison& d = st.d;
  d.width = width;
  d.height = height;
  d.requested = o.pairing;
  d.corr = o.corr;
  const std::size_t n = std::size_t(width) * std::size_t(height), na = o.alphas.size();
  st.n = n;
  st.na = na;
  d.records_a.assign(n, 0);
  d.records_b.assign(n, 0);
  d.cells_a.assign(n, 0);
  d.cells_b.assign(n, 0);
  d.alphas.resize(na);
  st.matched.resize(na);
  st.status.resize(na);
  for (std::size_t ai = 0; ai < na; ++ai) {
    auto& ac = d.alphas[ai];
    ac.alpha = o.alphas[ai];
    init_maps(ac.a, ac.alpha, n);
    init_maps(ac.b, ac.alpha, n);
    ac.nsd.assign(n, kNsdUndefined);
    for (auto& ch : ac.corr) ch.map.assign(n, kNaN);
    st.matched[ai].assign(n, 0);
    st.status[ai].assign(n, std::uint8_t(CorrStatus::NotReached));
  }
}

RecordsComparison::~RecordsComparison() = default;
RecordsComparison::RecordsComparison(RecordsComparison&&) noexcept = default;
RecordsComparison& RecordsComparison::operator=(RecordsComparison&&) noexcept = default;

void RecordsComparison::add(const SampleRecords& a, const SampleRecords& b, std::size_t p0, std::size_t p1) {
  State& st = *s_;
  DataComparison& d = st.d;
  if (st.finished) throw Error(ErrorKind::Internal, "RecordsComparison::add after finish()");
  check_same_size(a, b);
  if (a.width() != d.width || a.height() != d.height || p0 > p1 || p1 > st.n)
    throw Error(ErrorKind::Internal, "RecordsComparison::add: pixels [" + std::to_string(p0) + ", " +
                                         std::to_string(p1) + ") of " + std::to_string(a.width()) + "x" +
                                         std::to_string(a.height()) + " records, for a comparison of " +
                                         std::to_string(d.width) + "x" + std::to_string(d.height));
  const DataMetricsOptions& o = st.o;
  const std::size_t na = st.na;
  const bool mismatch_before = st.mismatch;

  // One pass over the records of every pixel (they stay in cache): counts, cells, threshold
  // maps, NSD, whether the depths match, and Corr under the requested pairing (for auto,
  // index pairing until a pixel's depths differ; a second pass then registers them all).
  std::atomic<bool> mismatch{st.mismatch};
  parallel_pixels(p1 - p0, o.threads, [&](std::size_t q) {
    const std::size_t p = p0 + q;
    auto& s = st.scratch.local();
    const auto ra = a.pixel(p), rb = b.pixel(p);
    d.records_a[p] = std::int32_t(ra.size());
    d.records_b[p] = std::int32_t(rb.size());
    d.cells_a[p] = distinct_sources(ra, s.sources);
    d.cells_b[p] = distinct_sources(rb, s.sources);
    for (std::size_t ai = 0; ai < na; ++ai) {
      auto& ac = d.alphas[ai];
      threshold_pixel(ac.a, p, ra, ac.alpha, s.sources);
      threshold_pixel(ac.b, p, rb, ac.alpha, s.sources);
      const std::int32_t ka = ac.a.ns[p], kb = ac.b.ns[p];
      if (ka < 0 || kb < 0) continue;
      ac.nsd[p] = ka - kb;
      const bool same = same_depths(ra, rb, std::size_t(std::max(ka, kb)), o.depth_tolerance);
      st.matched[ai][p] = same;
      if (!same && o.pairing == Pairing::Auto) mismatch.store(true, std::memory_order_relaxed);
      if (o.pairing != Pairing::Auto)
        st.corr_pixel(a, b, ai, p, o.pairing, s, st.status[ai], nullptr);
      else if (!mismatch.load(std::memory_order_relaxed))
        st.corr_pixel(a, b, ai, p, Pairing::Index, s, st.status[ai], nullptr);
    }
  });
  st.mismatch = mismatch.load();
  if (o.pairing != Pairing::Auto) return;
  if (st.mismatch) {
    // Registered from now on: this band, and the bands before it from what was kept aside.
    st.register_band(a, b, p0, p1, false);
    if (!mismatch_before) {
      for (const auto [q0, q1] : st.registered_bands)
        for (std::size_t ai = 0; ai < na; ++ai) {
          std::copy(st.registered_status[ai].begin() + std::ptrdiff_t(q0),
                    st.registered_status[ai].begin() + std::ptrdiff_t(q1), st.status[ai].begin() + std::ptrdiff_t(q0));
          for (std::size_t c = 0; c < kChannelCount; ++c)
            std::copy(st.registered_corr[ai][c].begin() + std::ptrdiff_t(q0),
                      st.registered_corr[ai][c].begin() + std::ptrdiff_t(q1),
                      d.alphas[ai].corr[c].map.begin() + std::ptrdiff_t(q0));
        }
      st.registered_bands.clear();
      st.registered_status.clear();
      st.registered_corr.clear();
    }
  } else if (p1 - p0 < st.n) {
    // Part of the image, all on the same depths so far: the registered Corr too, aside.
    if (st.registered_status.empty()) {
      st.registered_status.assign(na, std::vector<std::uint8_t>(st.n, std::uint8_t(CorrStatus::NotReached)));
      st.registered_corr.resize(na);
      for (auto& m : st.registered_corr)
        for (auto& ch : m) ch.assign(st.n, kNaN);
    }
    st.register_band(a, b, p0, p1, true);
    st.registered_bands.push_back({p0, p1});
  }
}

DataComparison RecordsComparison::finish() {
  State& st = *s_;
  if (st.finished) throw Error(ErrorKind::Internal, "RecordsComparison::finish called twice");
  st.finished = true;
  DataComparison& d = st.d;
  const DataMetricsOptions& o = st.o;
  const std::size_t n = st.n, na = st.na;
  std::size_t first_mismatch = n, compared = 0, matched_all = 0;
  double first_mismatch_alpha = 0;
  for (std::size_t ai = 0; ai < na; ++ai) {
    auto& ac = d.alphas[ai];
    for (std::size_t p = 0; p < n; ++p) {
      const bool ra = ac.a.ns[p] >= 0, rb = ac.b.ns[p] >= 0;
      ac.reached_a += ra;
      ac.reached_b += rb;
      ac.reached_both += ra && rb;
      ac.depth_matched += st.matched[ai][p];
      if (ra && rb && !st.matched[ai][p] && p < first_mismatch) {
        first_mismatch = p;
        first_mismatch_alpha = ac.alpha;
      }
    }
    ac.a.reached = ac.reached_a;
    ac.b.reached = ac.reached_b;
    for (std::size_t p = 0; p < n; ++p) {
      ac.a.with_records += d.records_a[p] > 0;
      ac.b.with_records += d.records_b[p] > 0;
    }
    ac.nsd_summary = summarize_nsd(ac.nsd);
    compared += ac.reached_both;
    matched_all += ac.depth_matched;
  }

  // The pairing, one for the whole comparison (add() registered every band once a pixel's
  // depths differed).
  auto where = [&](std::size_t p) {
    return "pixel (" + std::to_string(p % std::size_t(d.width)) + ", " +
           std::to_string(p / std::size_t(d.width)) + ")";
  };
  if (o.pairing == Pairing::Auto) {
    if (first_mismatch == n) {
      d.pairing = Pairing::Index;
      d.pairing_reason = compared ? "index by index: at every pixel where both reach alpha, the "
                                    "records of both renderings lie on the same depth intervals"
                                  : "index by index: no pixel reaches alpha in both renderings";
    } else {
      d.pairing = Pairing::Registered;
      d.pairing_reason = "registered onto common depths: the records of the two renderings lie on different "
                         "depth intervals (" + std::to_string(compared - matched_all) + " of " +
                         std::to_string(compared) + " pixel comparisons differ, the first at " +
                         where(first_mismatch) + " for alpha " + alpha_string(first_mismatch_alpha) + ")";
    }
  } else {
    d.pairing = o.pairing;
    d.pairing_reason = std::string(o.pairing == Pairing::Index ? "index by index" :
                                                                 "registered onto common depths") +
                       ", as requested (" + std::to_string(matched_all) + " of " +
                       std::to_string(compared) +
                       " pixel comparisons have records on the same depth intervals)";
  }

  for (std::size_t ai = 0; ai < na; ++ai) {
    auto& ac = d.alphas[ai];
    for (std::size_t p = 0; p < n; ++p) {
      const auto s = st.status[ai][p];
      if (s == std::uint8_t(CorrStatus::RecordsCut)) ++ac.records_cut;
      if (s == std::uint8_t(CorrStatus::NotReached) || s == std::uint8_t(CorrStatus::RecordsCut)) continue;
      for (auto& ch : ac.corr)
        if (std::isnan(ch.map[p])) ++ch.zero_variance;
    }
    for (auto& ch : ac.corr) ch.summary = summarize(ch.map);
  }
  return std::move(d);
}

DataComparison compare_records(const SampleRecords& a, const SampleRecords& b,
                               const DataMetricsOptions& o) {
  check_same_size(a, b);
  RecordsComparison c(a.width(), a.height(), o);
  c.add(a, b, 0, a.pixel_count());
  return c.finish();
}

}  // namespace dvrdiff::metrics
