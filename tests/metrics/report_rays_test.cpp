// The ray viewer's data: groups of consecutive records, and the folder report's side files
// (every pixel, exact accumulated opacity) against the single file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/json_reader.hpp"
#include "metrics/colormap.hpp"
#include "metrics/report.hpp"
#include "metrics/report_rays.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff::metrics {
namespace {

namespace fs = std::filesystem;

// n records with distinct intervals (overlapping, as splats do), colours and opacities,
// their accumulated opacity composited "over" front to back.
std::vector<SampleRecord> overlapping(int n, float t_start = 1) {
  std::vector<SampleRecord> out;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    SampleRecord r;
    r.t0 = t_start + 0.01f * float(i) - 0.02f * float(i % 3);
    r.t1 = r.t0 + 0.05f + 0.01f * float(i % 5);
    r.alpha = r.alpha_raw = 0.02f + 0.001f * float(i % 7);
    r.r = 0.5f * r.alpha;
    r.g = 0.3f * r.alpha * float(1 + i % 2);
    r.b = 0.1f * r.alpha;
    acc += (1 - acc) * r.alpha;
    r.accumulated_alpha = float(acc);
    out.push_back(r);
  }
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class T = float>
std::vector<T> numbers(const Json& b64) {
  const std::string bytes = base64_decode(b64.get<std::string>());
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}
std::vector<float> floats(const Json& b64) { return numbers<float>(b64); }

// IEEE half precision to float (normal numbers and zero suffice here).
float half(std::uint16_t h) {
  const int e = (h >> 10) & 31, m = h & 1023;
  const float v = e == 0 ? float(m) * 5.9604645e-8f : std::ldexp(1.0f + float(m) / 1024.0f, e - 15);
  return (h & 0x8000) ? -v : v;
}

// The argument object of a side file's dvrdiffRays(b, {...}) call.
Json band_json(const fs::path& p, int band) {
  std::string text = read(p);
  const std::string call = "dvrdiffRays(" + std::to_string(band) + ",";
  EXPECT_EQ(text.rfind(call, 0), 0u) << text.substr(0, 40);
  text = text.substr(call.size());
  text = text.substr(0, text.rfind(");"));
  return parse_json_text(text, p.string());
}

TEST(RayEntries, FewRecordsStayAsTheyAre) {
  const auto recs = overlapping(5);
  for (const std::size_t n : {std::size_t(5), std::size_t(32), std::size_t(0)}) {
    const auto e = ray_entries(recs, n);
    ASSERT_EQ(e.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(e[i].count, 1u);
      EXPECT_EQ(e[i].t0, recs[i].t0);
      EXPECT_EQ(e[i].t1, recs[i].t1);
      EXPECT_EQ(e[i].r, recs[i].r);
      EXPECT_EQ(e[i].alpha, recs[i].alpha);
      EXPECT_EQ(e[i].accumulated_alpha, recs[i].accumulated_alpha);
    }
  }
  EXPECT_TRUE(ray_entries({}, 32).empty());
}

TEST(RayEntries, ManyRecordsBecomeGroupsCompositedAmongThemselves) {
  const auto recs = overlapping(312);
  const auto e = ray_entries(recs, 32);
  ASSERT_EQ(e.size(), 32u) << "at most N groups";
  std::size_t begin = 0;
  for (const RayEntry& g : e) {
    ASSERT_TRUE(g.count == 9 || g.count == 10) << "312 / 32 = 9.75: sizes differ by at most one";
    const std::size_t end = begin + g.count;
    double r = 0, gr = 0, b = 0, a = 0;
    float t0 = recs[begin].t0, t1 = recs[begin].t1;
    for (std::size_t i = begin; i < end; ++i) {
      r += (1 - a) * recs[i].r;
      gr += (1 - a) * recs[i].g;
      b += (1 - a) * recs[i].b;
      a += (1 - a) * recs[i].alpha;
      t0 = std::min(t0, recs[i].t0);
      t1 = std::max(t1, recs[i].t1);
    }
    EXPECT_FLOAT_EQ(g.r, float(r));
    EXPECT_FLOAT_EQ(g.g, float(gr));
    EXPECT_FLOAT_EQ(g.b, float(b));
    EXPECT_FLOAT_EQ(g.alpha, float(a));
    EXPECT_EQ(g.t0, t0);
    EXPECT_EQ(g.t1, t1);
    EXPECT_EQ(g.accumulated_alpha, recs[end - 1].accumulated_alpha) << "exact: the group's last record's";
    begin = end;
  }
  EXPECT_EQ(begin, recs.size()) << "every record in one group, in order";
  EXPECT_EQ(e.back().accumulated_alpha, recs.back().accumulated_alpha);
  // Compositing the groups gives the pixel (up to rounding): "over" is associative.
  double a = 0;
  for (const RayEntry& g : e) a += (1 - a) * g.alpha;
  EXPECT_NEAR(a, recs.back().accumulated_alpha, 1e-5);
}

TEST(Base64, DecodeInvertsEncode) {
  for (const std::string& s : {std::string(), std::string("f"), std::string("fo"), std::string("foo"),
                              std::string("\xff\x00\x10\x80", 4)})
    EXPECT_EQ(base64_decode(base64(s)), s);
  EXPECT_THROW(base64_decode("ab$d"), Error);
}

// A 3 x 40 image: pixel (1, 0) has 100 overlapping records, every third pixel a few, the
// rest none; A has records, B is a flat image without.
struct BandFixture {
  Image a{3, 40}, b{3, 40};
  SampleRecords ra, rb;
  ReportInput ia, ib;
  PairResult pair;
  test::TempDir temp{"dvrdiff-rays-test"};  // tests/support/temp_dir.hpp
  fs::path dir = temp.path();
  BandFixture() {
    std::vector<std::vector<SampleRecord>> lists(3 * 40);
    lists[1] = overlapping(100);
    for (std::size_t p = 3; p < lists.size(); p += 3) lists[p] = overlapping(int(1 + p % 4), 2);
    ra = SampleRecords::from_lists(3, 40, lists);
    rb = ra;
    ia = {"A", "a", "", &a, &ra, {0, 0, 0}};
    ib = {"B", "b", "", &b, &rb, {0, 0, 0}};
    pair.test = &ia;
    pair.reference = &ib;
    pair.image = compare_images(a, b);
    pair.has_data = true;
    DataMetricsOptions o;
    o.alphas = {0.5};
    pair.data = compare_records(ra, rb, o);
    write_rgb_png(RgbImage(3, 40, {10, 20, 30}), dir / "A.png");
    pair.figures.push_back({"renderings", "A", dir / "A.png", {}});
    pair.figures.push_back({"maps", "NSD", dir / "A.png", dir / "A.png"});
  }
  ~BandFixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

TEST(Html, FolderFormRefersToThePngsAndHoldsEveryPixelInSideFiles) {
  BandFixture f;
  ReportOptions o;
  o.alphas = {0.5};
  o.ray_band_rows = 16;
  write_report(f.dir / "report.html", {f.ia, f.ib}, {f.pair}, o);
  const std::string html = read(f.dir / "report.html");
  EXPECT_EQ(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("src=\"A.png\""), std::string::npos);
  EXPECT_NE(html.find("\"form\":\"folder\""), std::string::npos);
  EXPECT_NE(html.find("Every pixel can be inspected"), std::string::npos);
  std::size_t pixels = 0, records = 0;
  for (int band = 0; band < 3; ++band) {
    const fs::path file = f.dir / "rays" / detail::ray_band_name(band);
    ASSERT_TRUE(fs::exists(file)) << file;
    const Json j = band_json(file, band);
    const int y0 = j["y0"].get<int>(), rows = j["rows"].get<int>();
    EXPECT_EQ(y0, band * 16);
    EXPECT_EQ(rows, band == 2 ? 8 : 16) << "40 rows in bands of 16";
    for (const char* label : {"A", "B"}) {
      const Json& in = j["inputs"][label];
      ASSERT_EQ(in["count"].size(), std::size_t(rows) * 3);
      const auto range = floats(in["range"]), acc = floats(in["acc"]);
      const auto t = numbers<std::uint16_t>(in["t"]), rgba = numbers<std::uint16_t>(in["rgba"]);
      std::size_t at = 0, q = 0;
      for (std::size_t i = 0; i < in["count"].size(); ++i) {
        const std::size_t p = std::size_t(y0) * 3 + i, n = in["count"][i].get<std::size_t>();
        ASSERT_EQ(n, f.ra.count(p)) << "pixel " << p;
        const std::size_t m = std::min<std::size_t>(n, 32);
        if (n) {
          const auto recs = f.ra.pixel(p);
          const auto entries = ray_entries(recs, 32);
          EXPECT_EQ(acc[at + m - 1], recs.back().accumulated_alpha) << "exact acc at pixel " << p;
          const float t_min = range[2 * q], t_max = range[2 * q + 1];
          EXPECT_EQ(t_min, std::min_element(entries.begin(), entries.end(), [](auto& a, auto& b) { return a.t0 < b.t0; })->t0);
          for (std::size_t g = 0; g < m; ++g) {
            const RayEntry& e = entries[g];
            EXPECT_EQ(acc[at + g], e.accumulated_alpha);
            EXPECT_NEAR(t_min + t[2 * (at + g)] / 65535.0 * (t_max - t_min), e.t0, (t_max - t_min) / 65535.0 + 1e-7);
            EXPECT_NEAR(t_min + t[2 * (at + g) + 1] / 65535.0 * (t_max - t_min), e.t1, (t_max - t_min) / 65535.0 + 1e-7);
            EXPECT_NEAR(half(rgba[4 * (at + g)]), e.r, e.r * 1e-3) << "the group's colour, half precision";
            EXPECT_NEAR(half(rgba[4 * (at + g) + 3]), e.alpha, e.alpha * 1e-3);
          }
          ++q;
        }
        at += m;
        if (label[0] == 'A') {
          ++pixels;
          records += n;
        }
      }
      EXPECT_EQ(acc.size(), at) << "one accumulated opacity per entry";
      EXPECT_EQ(t.size(), 2 * at);
      EXPECT_EQ(rgba.size(), 4 * at);
      EXPECT_EQ(range.size(), 2 * q);
    }
    // The pair's metrics at every pixel where either has records: 9 per alpha.
    std::size_t with = 0;
    for (int i = 0; i < rows * 3; ++i) with += f.ra.count(std::size_t(y0 + i / 3) * 3 + std::size_t(i % 3)) > 0;
    EXPECT_EQ(floats(j["pairs"][0]["f"]).size(), with * 9);
  }
  EXPECT_EQ(pixels, 120u) << "every pixel";
  EXPECT_EQ(records, f.ra.total());
  // Pixel (1, 0): 100 records in 32 groups; the last group's acc is the last record's.
  const Json j0 = band_json(f.dir / "rays" / detail::ray_band_name(0), 0);
  const auto acc = floats(j0["inputs"]["A"]["acc"]);
  EXPECT_EQ(j0["inputs"]["A"]["count"][1], 100);
  EXPECT_EQ(acc[32 - 1], f.ra.pixel(1).back().accumulated_alpha);
}

TEST(Html, FolderFormWithAMissingFigureOrOneOutsideWritesNothing) {
  BandFixture f;
  ReportOptions o;
  o.alphas = {0.5};
  f.pair.figures.push_back({"maps", "gone", f.dir / "missing.png", {}});
  EXPECT_THROW(write_report(f.dir / "report.html", {f.ia, f.ib}, {f.pair}, o), Error);
  EXPECT_FALSE(fs::exists(f.dir / "report.html"));
  EXPECT_FALSE(fs::exists(f.dir / "rays")) << "nothing partial";
  f.pair.figures.pop_back();
  fs::create_directories(f.dir / "sub");
  EXPECT_THROW(write_report(f.dir / "sub" / "report.html", {f.ia, f.ib}, {f.pair}, o), Error)
      << "A.png is outside sub/";
}

TEST(Html, SingleFormHoldsGroupsInlineAndSaysWhatCanBeInspected) {
  BandFixture f;
  ReportOptions o;
  o.alphas = {0.5};
  o.form = ReportForm::Single;
  write_report(f.dir / "report.html", {f.ia, f.ib}, {f.pair}, o);
  std::string html = read(f.dir / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_FALSE(fs::exists(f.dir / "rays"));
  EXPECT_NE(html.find("\"totals\":{\"A\":{\"1\":100}"), std::string::npos) << "pixel 1's 100 records in groups";
  EXPECT_NE(html.find("Every pixel can be inspected (all records are in this file)"), std::string::npos);
  o.ray_record_budget = 20;
  write_report(f.dir / "report.html", {f.ia, f.ib}, {f.pair}, o);
  html = read(f.dir / "report.html");
  EXPECT_NE(html.find("centre pixel of every"), std::string::npos);
  EXPECT_NE(html.find("--report folder</code>"), std::string::npos);
}

}  // namespace
}  // namespace dvrdiff::metrics

namespace dvrdiff::metrics {
namespace {

// An input given as its viewer entries (ReportInput::entries, what dvrdiff compare keeps of
// records it renders band by band) writes the same report, byte for byte, as the same input
// given with its records: the folder form's side files and the single form.
TEST(Html, EntriesInPlaceOfRecordsWriteTheSameReport) {
  for (const ReportForm form : {ReportForm::Folder, ReportForm::Single}) {
    SCOPED_TRACE(form == ReportForm::Folder ? "folder" : "single");
    BandFixture f;
    ReportOptions o;
    o.alphas = {0.5};
    o.ray_band_rows = 16;
    o.form = form;
    const fs::path with_records = f.dir / "records", with_entries = f.dir / "entries";
    fs::create_directories(with_records);
    fs::create_directories(with_entries);
    for (const fs::path& d : {with_records, with_entries})
      write_rgb_png(RgbImage(3, 40, {10, 20, 30}), d / "A.png");
    f.pair.figures.clear();
    write_report(with_records / "report.html", {f.ia, f.ib}, {f.pair}, o);
    std::vector<SampleRecord> kept;
    std::vector<std::uint32_t> kept_counts(f.rb.pixel_count()), counts(f.rb.pixel_count());
    for (std::size_t p = 0; p < f.rb.pixel_count(); ++p) {
      counts[p] = std::uint32_t(f.rb.count(p));
      kept_counts[p] = std::uint32_t(append_entry_records(f.rb.pixel(p), o.ray_groups, kept));
    }
    const SampleRecords entries = SampleRecords::from_counts(3, 40, kept_counts, std::move(kept));
    ASSERT_LT(entries.total(), f.rb.total()) << "pixel 1's 100 records are grouped";
    ReportInput ib = f.ib;
    ib.records = nullptr;
    ib.entries = &entries;
    ib.entry_counts = counts;
    EXPECT_EQ(ib.record_total(), f.ib.record_total());
    EXPECT_EQ(ib.largest_accumulated_alpha(), f.ib.largest_accumulated_alpha());
    PairResult pair = f.pair;
    pair.reference = &ib;
    write_report(with_entries / "report.html", {f.ia, ib}, {pair}, o);
    EXPECT_EQ(read(with_entries / "report.html"), read(with_records / "report.html"));
    if (form == ReportForm::Folder)
      for (int band = 0; band < 3; ++band) {
        const std::string name = detail::ray_band_name(band);
        EXPECT_EQ(read(with_entries / "rays" / name), read(with_records / "rays" / name)) << name;
      }
  }
}

}  // namespace
}  // namespace dvrdiff::metrics
