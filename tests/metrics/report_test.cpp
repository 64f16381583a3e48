// Reports: base64, the spec table, bound metrics, text and JSON tables, the HTML file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "metrics/colormap.hpp"
#include "metrics/report.hpp"

namespace dvrdiff::metrics {
namespace {

SampleRecord rec(float t0, float t1, float c, float a, float acc) {
  SampleRecord r;
  r.t0 = t0;
  r.t1 = t1;
  r.r = r.g = r.b = c;
  r.alpha = r.alpha_raw = a;
  r.accumulated_alpha = acc;
  return r;
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(SpecRows, FlattenedAndDifferencesMarked) {
  const auto rows = spec_rows({R"({"a": {"b": 1, "c": [1, 2]}, "d": "x"})", R"({"a": {"b": 2, "c": [1, 2]}})", ""});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].key, "a.b");
  EXPECT_EQ(rows[0].values, (std::vector<std::string>{"1", "2", ""}));
  EXPECT_TRUE(rows[0].differs);
  EXPECT_EQ(rows[1].key, "a.c");
  EXPECT_EQ(rows[1].values[0], "[1,2]");
  EXPECT_TRUE(rows[1].differs) << "missing in the third spec";
  EXPECT_EQ(rows[2].key, "d");
  EXPECT_EQ(rows[2].values[1], "");
}

struct Fixture {
  Image a{2, 1}, b{2, 1};
  SampleRecords ra, rb;
  ReportInput ia, ib;
  PairResult pair;
  Fixture() {
    a.at(0, 0) = {0.5f, 0.5f, 0.5f, 1};
    b.at(0, 0) = {0.25f, 0.5f, 0.5f, 1};
    ra = SampleRecords::from_lists(2, 1, {{rec(0, 1, 0.1f, 0.5f, 0.5f), rec(1, 2, 0.3f, 0.8f, 0.9f)}, {}});
    rb = SampleRecords::from_lists(2, 1, {{rec(0, 1, 0.2f, 0.5f, 0.5f), rec(1, 2, 0.1f, 0.8f, 0.9f)}, {}});
    ia = {"A", "levoy", R"({"x": 1})", &a, &ra, {0, 0, 0}};
    ib = {"B", "voltx", R"({"x": 2})", &b, &rb, {0, 0, 0}};
    pair.test = &ia;
    pair.reference = &ib;
    pair.image = compare_images(a, b);
    pair.has_data = true;
    DataMetricsOptions o;
    o.alphas = {0.9, 0.95};
    pair.data = compare_records(ra, rb, o);
  }
};

TEST(Bounds, NamesAndValues) {
  const Fixture f;
  const auto names = bound_metric_names({0.9, 0.95});
  for (const char* n : {"mae", "rmse_a", "mae_grey", "nsd_abs_0.95", "corr_deficit_0.9", "corr_deficit_a_0.9"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_NEAR(*bound_metric_value(f.pair, "mae_r"), 0.25 / 2 * 255, 1e-9);
  EXPECT_NEAR(*bound_metric_value(f.pair, "mae"), 0.2126 * 0.25 / 2 * 255, 1e-4);
  EXPECT_EQ(*bound_metric_value(f.pair, "nsd_abs_0.9"), 0.0);
  EXPECT_NEAR(*bound_metric_value(f.pair, "corr_deficit_0.9"), 2.0, 1e-6) << "Corr -1";
  EXPECT_FALSE(bound_metric_value(f.pair, "nsd_abs_0.95").has_value()) << "never reached";
  EXPECT_FALSE(bound_metric_value(f.pair, "no_such_metric").has_value());
  EXPECT_EQ(alpha_text(0.95), "0.95");
  EXPECT_EQ(alpha_text(0.5), "0.5");
}

TEST(Tables, TextAndJsonSayThePairingAndHaveNoNaN) {
  const Fixture f;
  const std::string text = format_text({f.pair}, {0.9, 0.95});
  EXPECT_NE(text.find("A - B"), std::string::npos);
  EXPECT_NE(text.find("pairing index"), std::string::npos);
  EXPECT_NE(text.find("(0, 0) 0.000"), std::string::npos);
  EXPECT_NE(text.find("undefined"), std::string::npos) << "NSD at 0.95";
  const Json j = to_json({f.pair}, {0.9, 0.95});
  const std::string dumped = j.dump();
  EXPECT_EQ(dumped.find("NaN"), std::string::npos);
  EXPECT_EQ(dumped.find("nan"), std::string::npos);
  EXPECT_EQ(j["pairs"][0]["data"]["pairing"], "index");
  EXPECT_TRUE(j["pairs"][0]["data"]["alphas"][1]["nsd"]["mean"].is_null());
  EXPECT_NEAR(j["pairs"][0]["data"]["alphas"][0]["corr"]["R"]["mean"].get<double>(), -1.0, 1e-6);
  EXPECT_TRUE(j["pairs"][0]["image"]["channels"]["G"]["psnr_db"].is_null());
}

TEST(Html, SelfContainedWithFiguresAndRayData) {
  Fixture f;
  const auto dir = std::filesystem::temp_directory_path() / ("dvrdiff-report-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const RgbImage pic(2, 1, {10, 20, 30});
  write_rgb_png(pic, dir / "a.png");
  f.pair.figures.push_back({"renderings", "A", dir / "a.png", {}});
  f.pair.figures.push_back({"maps", "NSD", dir / "a.png", dir / "a.png"});
  ReportOptions o;
  o.alphas = {0.9, 0.95};
  o.failed = {"A - B: mae = 3 > 2"};
  write_report(dir / "r.html", {f.ia, f.ib}, {f.pair}, o);
  std::ifstream in(dir / "r.html");
  std::stringstream s;
  s << in.rdbuf();
  const std::string html = s.str();
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_NE(html.find("class=\"map viridis\""), std::string::npos);
  EXPECT_NE(html.find("Bounds exceeded"), std::string::npos);
  EXPECT_NE(html.find("class=\"differs\""), std::string::npos) << "x differs between the specs";
  EXPECT_NE(html.find("\"inputs\":{\"A\":{\"0\":[0,1,0.1,"), std::string::npos) << "pixel 0's records inline";
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg")) << "no network references";
  EXPECT_THROW(
      {
        f.pair.figures.push_back({"maps", "gone", dir / "missing.png", {}});
        write_report(dir / "r2.html", {f.ia, f.ib}, {f.pair}, o);
      },
      Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "r2.html")) << "nothing partial";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dvrdiff::metrics
