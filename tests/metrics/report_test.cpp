// Reports: base64, the spec table, bound metrics, text and JSON tables, the HTML file, the
// spec items that change what the numbers mean, and the line for an alpha no pixel reaches.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "metrics/colormap.hpp"
#include "metrics/report.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/enum_table_check.hpp"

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
  EXPECT_NE(text.find("none reached by both"), std::string::npos) << "NSD at 0.95";
  const Json j = to_json({f.pair}, {0.9, 0.95});
  const std::string dumped = j.dump();
  EXPECT_EQ(dumped.find("NaN"), std::string::npos);
  EXPECT_EQ(dumped.find("nan"), std::string::npos);
  EXPECT_EQ(j["pairs"][0]["data"]["pairing"], "index");
  EXPECT_TRUE(j["pairs"][0]["data"]["alphas"][1]["nsd"]["mean"].is_null());
  EXPECT_NEAR(j["pairs"][0]["data"]["alphas"][0]["corr"]["R"]["mean"].get<double>(), -1.0, 1e-6);
  EXPECT_TRUE(j["pairs"][0]["image"]["channels"]["G"]["psnr_db"].is_null());
}

// A resolved spec reduced to the items that change what the numbers mean.
std::string spec_text(const char* optical, const char* domain, const char* integration, const char* equation,
                      const char* correction) {
  return std::string(R"({"optical_model": ")") + optical + R"(", "classification": {"color_domain": ")" + domain +
         R"("}, "color_lighting": {"integration": ")" + integration + R"(", "equation": ")" + equation +
         R"(", "opacity_correction": )" + correction + "}}";
}
constexpr const char* kPower = R"({"convention": "power", "unit": 1.0})";
constexpr const char* kNone = R"({"convention": "none"})";

TEST(Meaning, DifferingColorDomainAndOpticalModelComeFirstInTextAndJson) {
  Fixture f;
  f.ia.spec_json = spec_text("emission_absorption", "NAS", "INTEG", "AS", kPower);
  f.ib.spec_json = spec_text("mip", "AS", "INTEG", "AS", kPower);
  const std::string text = format_text({f.pair}, {0.9, 0.95});
  const std::string first = "A - B: what the numbers mean differs: optical_model emission_absorption vs mip (";
  const std::string second = "A - B: what the numbers mean differs: classification.color_domain NAS vs AS (";
  EXPECT_EQ(text.rfind(first, 0), 0u) << text;
  const std::size_t line2 = text.find('\n') + 1;
  EXPECT_EQ(text.compare(line2, second.size(), second), 0) << text;
  EXPECT_EQ(text.find("what the numbers mean", text.find("Image level")), std::string::npos) << "only at the top";
  EXPECT_LT(text.find(second), text.find("Image level"));
  const Json j = to_json({f.pair}, {0.9, 0.95});
  const Json& m = j["pairs"][0]["meaning_differs"];
  ASSERT_EQ(m.size(), 2u) << m.dump();
  EXPECT_EQ(m[0]["key"], "optical_model");
  EXPECT_EQ(m[0]["test"], "emission_absorption");
  EXPECT_EQ(m[0]["reference"], "mip");
  EXPECT_EQ(m[1]["key"], "classification.color_domain");
  EXPECT_EQ(m[1]["test"], "NAS");
  EXPECT_EQ(m[1]["reference"], "AS");
  EXPECT_NE(m[1]["why"].get<std::string>().find("opacity-weighted"), std::string::npos);
}

TEST(Meaning, IdenticalSpecsAndOtherItemsSayNothing) {
  Fixture f;
  f.ia.spec_json = spec_text("emission_absorption", "NAS", "INTEG", "AS", kPower);
  f.ib.spec_json = f.ia.spec_json;
  EXPECT_EQ(format_text({f.pair}, {0.9}).rfind("Image level", 0), 0u);
  EXPECT_TRUE(to_json({f.pair}, {0.9})["pairs"][0]["meaning_differs"].empty());
  EXPECT_TRUE(to_json({f.pair}, {0.9})["pairs"][0]["meaning_differs"].is_array());
  // The fixture's own specs differ only in an item that is not in the table.
  const Fixture g;
  EXPECT_TRUE(meaning_differences(g.pair).empty());
}

TEST(Meaning, EmptyOrGarbageSpecSaysNothingAndDoesNotThrow) {
  Fixture f;
  f.ib.spec_json = spec_text("mip", "AS", "DISC", "NAS", kNone);
  for (const char* bad : {"", "{not json", "[1, 2]", "\"text\"", "{\"optical_model\": ", "null"}) {
    f.ia.spec_json = bad;
    EXPECT_NO_THROW({
      EXPECT_TRUE(meaning_differences(f.pair).empty()) << bad;
      EXPECT_EQ(format_text({f.pair}, {0.9}).rfind("Image level", 0), 0u) << bad;
      EXPECT_TRUE(to_json({f.pair}, {0.9})["pairs"][0]["meaning_differs"].empty()) << bad;
    }) << bad;
  }
  // An item missing from one spec (an older or foreign spec) is not compared.
  EXPECT_TRUE(
      meaning_differences(R"({"classification": {}})", R"({"classification": {"color_domain": "AS"}})").empty());
}

TEST(Meaning, TheEquationCountsOnlyUnderDiscAndTheOpacityUnitAsUsed) {
  // Levoy's DISC + Eq. 4 against an INTEG renderer: the equation is not used by INTEG, and
  // DISC takes the opacity per sample whatever its correction says.
  const auto d = meaning_differences(spec_text("emission_absorption", "NAS", "DISC", "NAS", kPower),
                                     spec_text("emission_absorption", "NAS", "INTEG", "AS", kPower));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "color_lighting.opacity_correction");
  EXPECT_EQ(d[0].test, "per sample (DISC)");
  EXPECT_EQ(d[0].reference, R"({"convention":"power","unit":1.0})");
  // Per sample either way: INTEG with no correction is DISC's unit.
  EXPECT_TRUE(meaning_differences(spec_text("emission_absorption", "NAS", "DISC", "NAS", kNone),
                                  spec_text("emission_absorption", "NAS", "INTEG", "NAS", kNone))
                  .empty());
  // Another unit is another meaning.
  const auto u = meaning_differences(spec_text("emission_absorption", "NAS", "INTEG", "AS", kPower),
                                     spec_text("emission_absorption", "NAS", "INTEG", "AS",
                                               R"({"convention": "power", "unit": 0.5})"));
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].reference, R"({"convention":"power","unit":0.5})");
  const auto e = meaning_differences(spec_text("emission_absorption", "NAS", "DISC", "NAS", kNone),
                                     spec_text("emission_absorption", "NAS", "CONST", "AS", kNone));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "color_lighting.equation");
  EXPECT_EQ(e[0].test, "NAS");
  EXPECT_EQ(e[0].reference, "AS");
}

TEST(Meaning, HtmlShowsTheBoxAtTheTopOfThePair) {
  Fixture f;
  f.ia.spec_json = spec_text("emission_absorption", "NAS", "INTEG", "AS", kPower);
  f.ib.spec_json = spec_text("emission_absorption", "AS", "INTEG", "AS", kPower);
  const test::TempDir temp("dvrdiff-meaning-test");  // tests/support/temp_dir.hpp
  const auto dir = temp.path();
  ReportOptions o;
  o.alphas = {0.9, 0.95};
  write_report(dir / "r.html", {f.ia, f.ib}, {f.pair}, o);
  std::ifstream in(dir / "r.html");
  std::stringstream s;
  s << in.rdbuf();
  const std::string html = s.str();
  std::filesystem::remove_all(dir);
  const std::size_t section = html.find("<section class=\"pair\"");
  const std::size_t box = html.find("<div class=\"warn meaning\">");
  ASSERT_NE(box, std::string::npos);
  EXPECT_GT(box, section);
  EXPECT_LT(box, html.find("<table class=\"metrics\">", section)) << "before the tables";
  EXPECT_NE(html.find("<code>classification.color_domain</code>: A <code>NAS</code>, B <code>AS</code>", box),
            std::string::npos);
}

TEST(NoneReached, OneLineWithTheCountsAndTheLargestOpacity) {
  Image a{2, 1}, b{2, 1}, c{2, 1}, d{2, 1};
  const SampleRecords ra = SampleRecords::from_lists(
      2, 1, {{rec(0, 1, 0.1f, 0.2f, 0.2f), rec(1, 2, 0.1f, 0.14f, 0.31f)}, {rec(0, 1, 0.1f, 0.1f, 0.1f)}});
  const SampleRecords rb =
      SampleRecords::from_lists(2, 1, {{rec(0, 1, 0.2f, 0.97f, 0.97f)}, {rec(0, 1, 0.2f, 0.96f, 0.96f)}});
  const SampleRecords rc = SampleRecords::from_lists(2, 1, {{rec(0, 1, 0.2f, 0.9499f, 0.9499f)}, {}});
  const SampleRecords rd =
      SampleRecords::from_lists(2, 1, {{rec(0, 1, 0.2f, 0.1f, 0.1f)}, {rec(0, 1, 0.2f, 0.99f, 0.99f)}});
  const ReportInput ia{"A", "a", "", &a, &ra, {0, 0, 0}}, ib{"B", "b", "", &b, &rb, {0, 0, 0}},
      ic{"C", "c", "", &c, &rc, {0, 0, 0}}, id{"D", "d", "", &d, &rd, {0, 0, 0}};
  DataMetricsOptions opts;
  opts.alphas = {0.25, 0.95};
  auto make = [&](const ReportInput& t, const ReportInput& r) {
    PairResult p;
    p.test = &t;
    p.reference = &r;
    p.image = compare_images(*t.image, *r.image);
    p.has_data = true;
    p.data = compare_records(*t.records, *r.records, opts);
    return p;
  };
  const PairResult ab = make(ia, ib), cb = make(ic, ib), ad = make(ia, id);
  ASSERT_EQ(ab.data.alphas[1].reached_both, 0u);
  ASSERT_EQ(ab.data.alphas[0].reached_both, 1u);

  const std::string text = format_text({ab}, opts.alphas);
  EXPECT_NE(text.find("\n  a=0.95: no pixel is reached by both: A reaches opacity 0.95 at 0 of 2 pixels (its "
                      "largest accumulated opacity is 0.31), B at 2\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  a=0.25: reached by A 1, by B 2, by both 1 of 2 pixels"), std::string::npos)
      << "the reached alpha keeps its row\n"
      << text;
  EXPECT_EQ(text.find("reached by A 0"), std::string::npos) << text;
  EXPECT_NE(text.find("none reached by both"), std::string::npos) << "the table's NSD cell at 0.95";

  EXPECT_NE(none_reached_reason(cb, cb.data.alphas[1]).find("(its largest accumulated opacity is 0.9499)"),
            std::string::npos)
      << "not rounded up to alpha: " << none_reached_reason(cb, cb.data.alphas[1]);
  EXPECT_EQ(none_reached_reason(ad, ad.data.alphas[0]),
            "no pixel is reached by both: A reaches opacity 0.25 at 1 of 2 pixels, D at 1, never at the same pixel");
  PairResult no_records = ab;
  const ReportInput bare{"A", "a", "", &a, nullptr, {0, 0, 0}};
  no_records.test = &bare;
  EXPECT_EQ(none_reached_reason(no_records, ab.data.alphas[1]),
            "no pixel is reached by both: A reaches opacity 0.95 at 0 of 2 pixels, B at 2")
      << "without records the largest opacity is left out";

  const Json j = to_json({ab}, opts.alphas);
  const Json& as = j["pairs"][0]["data"]["alphas"];
  EXPECT_TRUE(as[0]["none_reached_reason"].is_null());
  EXPECT_EQ(as[1]["none_reached_reason"], none_reached_reason(ab, ab.data.alphas[1]));
  EXPECT_EQ(as[1]["reached_both"], 0);

  const test::TempDir temp("dvrdiff-none-reached");  // tests/support/temp_dir.hpp
  const auto dir = temp.path();
  ReportOptions o;
  o.alphas = opts.alphas;
  write_report(dir / "r.html", {ia, ib}, {ab}, o);
  std::ifstream in(dir / "r.html");
  std::stringstream s;
  s << in.rdbuf();
  const std::string html = s.str();
  std::filesystem::remove_all(dir);
  const std::size_t section = html.find("<section class=\"pair\"");
  const std::string pair_html = html.substr(section, html.find("</section>", section) - section);
  EXPECT_NE(pair_html.find("<th>&alpha; = 0.25</th>"), std::string::npos);
  EXPECT_EQ(pair_html.find("<th>&alpha; = 0.95</th>"), std::string::npos) << "no column of undefined";
  EXPECT_NE(pair_html.find("<p class=\"warn none-reached\">&alpha; = 0.95: no pixel is reached by both: A reaches "
                           "opacity 0.95 at 0 of 2 pixels (its largest accumulated opacity is 0.31), B at 2.</p>"),
            std::string::npos)
      << pair_html;
}

TEST(Html, SelfContainedWithFiguresAndRayData) {
  Fixture f;
  const test::TempDir temp("dvrdiff-report-test");  // tests/support/temp_dir.hpp
  const auto dir = temp.path();
  const RgbImage pic(2, 1, {10, 20, 30});
  write_rgb_png(pic, dir / "a.png");
  f.pair.figures.push_back({"renderings", "A", dir / "a.png", {}});
  f.pair.figures.push_back({"maps", "NSD", dir / "a.png", dir / "a.png"});
  ReportOptions o;
  o.alphas = {0.9, 0.95};
  o.failed = {"A - B: mae = 3 > 2"};
  o.form = ReportForm::Single;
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

TEST(Report, FormTableRoundTrips) { dvrdiff::test::check_table<ReportForm>(kReportForms); }

}  // namespace
}  // namespace dvrdiff::metrics
