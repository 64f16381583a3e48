// The ray viewer's data: entries per pixel, inline JSON (single file) or side files per
// band of rows (folder).
#include "metrics/report_rays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "base/atomic_file.hpp"
#include "base/error.hpp"

namespace dvrdiff::metrics {

std::vector<RayEntry> ray_entries(std::span<const SampleRecord> records, std::size_t max_groups) {
  const std::uint64_t n = records.size();
  const std::uint64_t m = max_groups == 0 ? n : std::min<std::uint64_t>(n, max_groups);
  std::vector<RayEntry> out;
  out.reserve(m);
  for (std::uint64_t g = 0; g < m; ++g) {
    const std::size_t begin = g * n / m, end = (g + 1) * n / m;
    RayEntry e;
    e.t0 = records[begin].t0;
    e.t1 = records[begin].t1;
    double r = 0, gr = 0, b = 0, a = 0;  // "over", front to back
    for (std::size_t i = begin; i < end; ++i) {
      const SampleRecord& s = records[i];
      e.t0 = std::min(e.t0, s.t0);
      e.t1 = std::max(e.t1, s.t1);
      const double through = 1 - a;
      r += through * s.r;
      gr += through * s.g;
      b += through * s.b;
      a += through * s.alpha;
    }
    e.r = float(r);
    e.g = float(gr);
    e.b = float(b);
    e.alpha = float(a);
    e.accumulated_alpha = records[end - 1].accumulated_alpha;
    e.count = std::uint32_t(end - begin);
    out.push_back(e);
  }
  return out;
}

std::size_t append_entry_records(std::span<const SampleRecord> records, std::size_t max_groups,
                                 std::vector<SampleRecord>& out) {
  const auto entries = ray_entries(records, max_groups);
  for (const RayEntry& e : entries) {
    SampleRecord r;
    r.t0 = e.t0, r.t1 = e.t1, r.r = e.r, r.g = e.g, r.b = e.b, r.alpha = e.alpha;
    r.accumulated_alpha = e.accumulated_alpha;
    out.push_back(r);
  }
  return entries.size();
}

std::string base64_decode(std::string_view text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned bits = 0;
  int have = 0;
  for (const char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw Error(ErrorKind::Input, std::string("base64: unexpected character '") + c + "'");
    bits = (bits << 6) | unsigned(v);
    have += 6;
    if (have >= 8) {
      have -= 8;
      out += char((bits >> have) & 0xff);
    }
  }
  return out;
}

namespace detail {
namespace {

// The pixels' shared size, from the first input with records (0 x 0 without).
std::pair<int, int> record_size(const std::vector<ReportInput>& inputs) {
  for (const auto& in : inputs)
    if (in.records) return {in.records->width(), in.records->height()};
    else if (in.entries) return {in.entries->width(), in.entries->height()};
  return {0, 0};
}

// The viewer's entries of pixel p: from its records, or as kept (ReportInput::entries).
std::vector<RayEntry> viewer_entries(const ReportInput& in, std::size_t p, const ReportOptions& options) {
  if (in.records) return ray_entries(in.records->pixel(p), options.ray_groups);
  std::vector<RayEntry> out;
  if (!in.entries) return out;
  const auto kept = in.entries->pixel(p);
  const std::size_t n = in.entry_counts[p];
  out.reserve(kept.size());
  for (std::size_t g = 0; g < kept.size(); ++g) {
    const SampleRecord& r = kept[g];
    const std::size_t m = kept.size();
    out.push_back({r.t0, r.t1, r.r, r.g, r.b, r.alpha, r.accumulated_alpha,
                   std::uint32_t((g + 1) * n / m - g * n / m)});
  }
  return out;
}

// Text output with the number formats of the viewer's data.
struct Writer {
  std::string out;
  void num(double v, const char* format = "%.6g") {
    if (!std::isfinite(v)) {
      out += "null";
      return;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, format, v);
    out += buf;
  }
  void key(std::size_t pixel) {  // "123":[  (appended piecewise: GCC 12 warns on "x" + string)
    out += '"';
    out += std::to_string(pixel);
    out += "\":[";
  }
  void str(std::string_view s) {  // labels are short names; quote and escape them
    out += '"';
    for (const char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      if (c == '<') {
        out += "\\u003c";
        continue;
      }
      out += c;
    }
    out += '"';
  }
};

// Numbers as little-endian bytes (on any host), then base64: what the viewer reads into a
// Float32Array or Uint16Array.
struct Pack {
  std::string bytes;
  void u16(std::uint32_t v) {
    bytes += char(v & 0xff);
    bytes += char((v >> 8) & 0xff);
  }
  void f32(double v) {
    const float f = std::isfinite(v) ? float(v) : std::numeric_limits<float>::quiet_NaN();
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int k = 0; k < 4; ++k) bytes += char((u >> (8 * k)) & 0xff);
  }
  // IEEE half precision, rounded to nearest even (about 3.3 significant digits).
  void f16(float f) {
    std::uint32_t x;
    std::memcpy(&x, &f, 4);
    const std::uint32_t sign = (x >> 16) & 0x8000;
    x &= 0x7fffffff;
    if (x >= 0x7f800000) return u16(sign | (x > 0x7f800000 ? 0x7e00 : 0x7c00));  // inf, NaN
    if (x >= 0x477ff000) return u16(sign | 0x7c00);                              // >= 65520
    if (x < 0x38800000) return u16(sign | std::uint32_t(std::lrint(std::fabs(f) * 16777216.0f)));  // < 2^-14
    std::uint32_t h = (x - 0x38000000) >> 13;  // exponent 127 -> 15 bias, 23 -> 10 mantissa bits
    const std::uint32_t rest = x & 0x1fff;
    if (rest > 0x1000 || (rest == 0x1000 && (h & 1))) ++h;
    u16(sign | h);
  }
  std::string text() const { return base64(bytes); }
};

// The nine numbers per alpha the viewer's table shows for pixel p: NS of each, depth of
// each, Corr of R, G, B, A, grey; NaN where undefined.
template <class Out>
void pixel_metrics(const PairResult& pr, std::size_t p, Out&& out) {
  for (const auto& ac : pr.data.alphas) {
    out(ac.a.ns[p] >= 0 ? double(ac.a.ns[p]) : NAN);
    out(ac.b.ns[p] >= 0 ? double(ac.b.ns[p]) : NAN);
    out(ac.a.depth[p]);
    out(ac.b.depth[p]);
    for (const Channel c : kChannels) out(ac[c].map[p]);
  }
}

// A pixel for the page's self-test to click: the first candidate where both reach the first
// alpha, else where both have records, else where either has; -1 when none has any.
long long probe_pixel(const PairResult& pr, const std::vector<std::size_t>& candidates) {
  auto count = [&](const ReportInput* in, std::size_t p) { return in->record_count(p); };
  if (pr.has_data && !pr.data.alphas.empty())
    for (const std::size_t p : candidates)
      if (pr.data.alphas[0].a.ns[p] >= 0 && pr.data.alphas[0].b.ns[p] >= 0) return (long long)p;
  for (const std::size_t p : candidates)
    if (count(pr.test, p) && count(pr.reference, p)) return (long long)p;
  for (const std::size_t p : candidates)
    if (count(pr.test, p) || count(pr.reference, p)) return (long long)p;
  return -1;
}

// What both forms start with: size, cell, alphas, groups.
void head(Writer& w, const char* form, int width, int height, int cell, const ReportOptions& options) {
  w.out += "{\"form\":\"" + std::string(form) + "\",\"w\":" + std::to_string(width) + ",\"h\":" +
           std::to_string(height) + ",\"cell\":" + std::to_string(cell) + ",\"groups\":" +
           std::to_string(options.ray_groups) + ",\"alphas\":[";
  for (std::size_t i = 0; i < options.alphas.size(); ++i) {
    if (i) w.out += ",";
    w.num(options.alphas[i]);
  }
  w.out += "]";
}

void pair_head(Writer& w, const PairResult& pr, long long probe) {
  w.out += "{\"test\":";
  w.str(pr.test->label);
  w.out += ",\"ref\":";
  w.str(pr.reference->label);
  w.out += ",\"pairing\":\"" + std::string(pr.has_data ? pairing_name(pr.data.pairing) : "none") +
           "\",\"probe\":" + std::to_string(probe) + ",\"data\":" + (pr.has_data ? "true" : "false");
}

// The single-file form: the centre pixels of the cells of the smallest grid within budget.
RayViewerData single_data(const std::vector<ReportInput>& inputs, const std::vector<PairResult>& pairs,
                          const ReportOptions& options, int w, int h) {
  auto centres = [&](int s) {
    std::vector<std::size_t> out;
    for (int cy = 0; cy * s < h; ++cy)
      for (int cx = 0; cx * s < w; ++cx)
        out.push_back(std::size_t(std::min(h - 1, cy * s + s / 2)) * std::size_t(w) +
                      std::size_t(std::min(w - 1, cx * s + s / 2)));
    return out;
  };
  auto cost = [&](int s) {
    std::size_t total = 0;
    for (const std::size_t p : centres(s))
      for (const auto& in : inputs) total += in.record_count(p);
    return total;
  };
  std::size_t all = 0;
  for (const auto& in : inputs) all += in.record_total();
  const double budget = double(std::max<std::size_t>(options.ray_record_budget, 1));
  int s = std::max(1, int(std::floor(std::sqrt(double(all) / budget))));
  while (s < std::max(w, h) && cost(s) > options.ray_record_budget) ++s;
  std::vector<std::size_t> chosen;
  for (const std::size_t p : centres(s)) {
    bool any = false;
    for (const auto& in : inputs)
      if (in.record_count(p) > 0) any = true;
    if (any) chosen.push_back(p);
  }
  Writer wr;
  wr.out.reserve(1 << 20);
  head(wr, "single", w, h, s, options);
  std::string totals;
  wr.out += ",\"inputs\":{";
  bool first_in = true;
  for (const auto& in : inputs) {
    if (!in.has_records()) continue;
    if (!first_in) wr.out += ",";
    first_in = false;
    wr.str(in.label);
    wr.out += ":{";
    std::string grouped;
    bool first_p = true;
    for (const std::size_t p : chosen) {
      const std::size_t n = in.record_count(p);
      if (n == 0) continue;
      if (!first_p) wr.out += ",";
      first_p = false;
      wr.key(p);
      bool first_v = true;
      for (const RayEntry& e : viewer_entries(in, p, options))
        for (const float v : {e.t0, e.t1, e.r, e.g, e.b, e.alpha, e.accumulated_alpha}) {
          if (!first_v) wr.out += ",";
          first_v = false;
          wr.num(v);
        }
      wr.out += "]";
      if (options.ray_groups && n > options.ray_groups) {
        grouped += grouped.empty() ? "\"" : ",\"";
        grouped += std::to_string(p);
        grouped += "\":";
        grouped += std::to_string(n);
      }
    }
    wr.out += "}";
    Writer label;
    label.str(in.label);
    totals += (totals.empty() ? "" : ",") + label.out + ":{" + grouped + "}";
  }
  wr.out += "},\"totals\":{" + totals + "},\"pairs\":[";
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& pr = pairs[k];
    if (k) wr.out += ",";
    pair_head(wr, pr, probe_pixel(pr, chosen));
    wr.out += ",\"px\":{";
    if (pr.has_data) {
      bool first_p = true;
      for (const std::size_t p : chosen) {
        if (!first_p) wr.out += ",";
        first_p = false;
        wr.key(p);
        std::size_t i = 0;
        pixel_metrics(pr, p, [&](double v) {
          wr.out += i == 0 ? "[" : (i % 9 == 0 ? "],[" : ",");
          wr.num(v);
          ++i;
        });
        wr.out += i ? "]]" : "]";
      }
    }
    wr.out += "}}";
  }
  wr.out += "]}";
  return {std::move(wr.out), s};
}

// One side file: every pixel of rows [y0, y0 + rows) of every input with records, and the
// pairs' metrics at the pixels where either of the pair has records. Per input: "count",
// each pixel's number of records; "range", Float32 [t_min, t_max] of each pixel with
// records; "t", Uint16 t0, t1 of each entry as 65535 steps of its pixel's range; "rgba",
// half-precision r, g, b, alpha of each entry; "acc", Float32 accumulated opacity of each
// entry (exact). Per pair: "f", Float32 pixel_metrics of each such pixel (exact).
std::string band_file(int band, int y0, int rows, int w, const std::vector<ReportInput>& inputs,
                      const std::vector<PairResult>& pairs, const ReportOptions& options) {
  const std::size_t p0 = std::size_t(y0) * std::size_t(w), p1 = p0 + std::size_t(rows) * std::size_t(w);
  Writer wr;
  wr.out += "dvrdiffRays(" + std::to_string(band) + ",{\"y0\":" + std::to_string(y0) + ",\"rows\":" +
            std::to_string(rows) + ",\"inputs\":{";
  bool first_in = true;
  for (const auto& in : inputs) {
    if (!in.has_records()) continue;
    if (!first_in) wr.out += ",";
    first_in = false;
    wr.str(in.label);
    wr.out += ":{\"count\":[";
    Pack range, t, colour, acc;
    for (std::size_t p = p0; p < p1; ++p) {
      if (p > p0) wr.out += ",";
      wr.out += std::to_string(in.record_count(p));
      const auto entries = viewer_entries(in, p, options);
      if (entries.empty()) continue;
      float t_min = entries[0].t0, t_max = entries[0].t1;
      for (const RayEntry& e : entries) {
        t_min = std::min(t_min, e.t0);
        t_max = std::max(t_max, e.t1);
      }
      range.f32(t_min);
      range.f32(t_max);
      const double scale = t_max > t_min ? 65535.0 / (double(t_max) - double(t_min)) : 0.0;
      for (const RayEntry& e : entries) {
        t.u16(std::uint32_t(std::lround((double(e.t0) - t_min) * scale)));
        t.u16(std::uint32_t(std::lround((double(e.t1) - t_min) * scale)));
        for (const float v : {e.r, e.g, e.b, e.alpha}) colour.f16(v);
        acc.f32(e.accumulated_alpha);
      }
    }
    wr.out += "],\"range\":\"" + range.text() + "\",\"t\":\"" + t.text() + "\",\"rgba\":\"" + colour.text() +
              "\",\"acc\":\"" + acc.text() + "\"}";
  }
  wr.out += "},\"pairs\":[";
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& pr = pairs[k];
    if (k) wr.out += ",";
    if (!pr.has_data) {
      wr.out += "null";
      continue;
    }
    Pack metrics;
    for (std::size_t p = p0; p < p1; ++p)
      if (pr.test->record_count(p) || pr.reference->record_count(p))
        pixel_metrics(pr, p, [&](double v) { metrics.f32(v); });
    wr.out += "{\"f\":\"" + metrics.text() + "\"}";
  }
  wr.out += "]});\n";
  return wr.out;
}

std::string folder_data(const std::filesystem::path& report_path, const std::vector<ReportInput>& inputs,
                        const std::vector<PairResult>& pairs, const ReportOptions& options, int w, int h) {
  const int rows = std::max(1, options.ray_band_rows);
  const int bands = (h + rows - 1) / rows;
  const std::filesystem::path dir = report_path.parent_path() / "rays";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::Output, dir.string() + ": cannot create the ray viewer's folder (" + ec.message() + ")");
  for (int b = 0; b < bands; ++b)
    write_file_atomically(dir / ray_band_name(b),
                          band_file(b, b * rows, std::min(rows, h - b * rows), w, inputs, pairs, options));
  Writer wr;
  head(wr, "folder", w, h, 1, options);
  wr.out += ",\"band_rows\":" + std::to_string(rows) + ",\"bands\":" + std::to_string(bands) + ",\"labels\":[";
  bool first_in = true;
  for (const auto& in : inputs) {
    if (!in.has_records()) continue;
    if (!first_in) wr.out += ",";
    first_in = false;
    wr.str(in.label);
  }
  wr.out += "],\"pairs\":[";
  std::vector<std::size_t> every(std::size_t(w) * std::size_t(h));
  for (std::size_t p = 0; p < every.size(); ++p) every[p] = p;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (k) wr.out += ",";
    pair_head(wr, pairs[k], probe_pixel(pairs[k], every));
    wr.out += "}";
  }
  wr.out += "]}";
  return wr.out;
}

}  // namespace

std::string ray_band_name(int band) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "band-%04d.js", band);
  return buf;
}

RayViewerData ray_viewer_data(const std::filesystem::path& report_path, const std::vector<ReportInput>& inputs,
                              const std::vector<PairResult>& pairs, const ReportOptions& options) {
  const auto [w, h] = record_size(inputs);
  if (w == 0 || h == 0) return {"null", 1};
  if (options.form == ReportForm::Single) return single_data(inputs, pairs, options, w, h);
  return {folder_data(report_path, inputs, pairs, options, w, h), 1};
}

}  // namespace detail
}  // namespace dvrdiff::metrics
