// End to end: dvrdiff compare on presets, spec overrides and EXR files; its tables, JSON,
// output folder, report, --fail-above exit codes and errors; the report in headless Chromium.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/deep_exr.hpp"
#include "metrics/report_rays.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kCli = DVRDIFF_CLI_PATH;
// A small scene whose rays reach 0.5 and 0.75 (not 0.95) with levoy.
const std::string kSmall = " --set image.width=24 --set image.height=24 --set scene.volume.n=9 --set scene.volume.d=2";
const std::string kLow = " --alpha 0.5,0.75";

// A fresh folder for one test, removed afterwards (the process id keeps runs apart).
struct TempDir {
  test::TempDir dir;  // tests/support/temp_dir.hpp
  fs::path path;
  explicit TempDir(const std::string& name) : dir("dvrdiff-compare-test", name), path(dir.path()) {}
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json json_of(const std::string& text) {
  const auto at = text.find('{');
  return nlohmann::json::parse(text.substr(at == std::string::npos ? 0 : at));
}

TEST(Compare, ARenderingWithItself) {
  const TempDir tmp("self");
  const fs::path& dir = tmp.path;
  const auto r = run_command(kCli + " compare levoy levoy" + kSmall + kLow + " -o " + dir.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Image level (as Table 8)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Data level (as Table 9)"), std::string::npos);
  EXPECT_NE(r.out.find("A - B"), std::string::npos);
  EXPECT_NE(r.out.find("pairing index"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(0, 0) 0.000"), std::string::npos) << "NSD (min, max) mean of a rendering with itself";
  for (const char* f : {"report.html", "metrics.json", "metrics.exr", "A.png", "B.png", "diff_rgb.png",
                        "diff_grey_rainbow.png", "diff_a_viridis.png", "nsd_0.75_rainbow.png",
                        "nsd_0.5_viridis.png", "corr_grey_0.5_rainbow.png", "corr_a_0.75_viridis.png",
                        "ns_A_0.75_rainbow.png", "depth_B_0.5_viridis.png", "cells_A_0.75_rainbow.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto j = nlohmann::json::parse(read(dir / "metrics.json"));
  const auto& pair = j["pairs"][0];
  EXPECT_EQ(pair["data"]["pairing"], "index");
  for (const auto& a : pair["data"]["alphas"]) {
    EXPECT_EQ(a["nsd"]["min"], 0);
    EXPECT_EQ(a["nsd"]["max"], 0);
    EXPECT_NEAR(a["corr"]["grey"]["mean"].get<double>(), 1.0, 1e-6);
  }
  EXPECT_EQ(pair["image"]["channels"]["grey"]["mae"], 0.0);
  EXPECT_TRUE(pair["image"]["channels"]["grey"]["psnr_db"].is_null()) << "identical: infinite PSNR";
  // The folder report (the default) refers to the PNGs beside it and reads its rays from rays/.
  const std::string html = read(dir / "report.html");
  EXPECT_EQ(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("src=\"A.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"nsd_0.75_viridis.png\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("src=\"file"), std::string::npos);
  EXPECT_NE(html.find("Pairing: index"), std::string::npos);
  EXPECT_NE(html.find("id=\"raydata\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "rays" / "band-0000.js"));
  EXPECT_TRUE(fs::exists(dir / "rays" / "band-0001.js")) << "24 rows in bands of 16";
  EXPECT_FALSE(fs::exists(dir / "rays" / "band-0002.js"));
}

TEST(Compare, SingleReportIsOneSelfContainedFile) {
  const TempDir tmp("single");
  const fs::path& dir = tmp.path;
  const auto r = run_command(kCli + " compare levoy levoy" + kSmall + kLow + " --report single -o " + dir.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string html = read(dir / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(html.find("src=\"A.png\""), std::string::npos);
  EXPECT_EQ(html.find("rays/"), html.find("rays/band-")) << "the page names no side file but in its loader";
  EXPECT_FALSE(fs::exists(dir / "rays"));
  EXPECT_NE(html.find("\"form\":\"single\""), std::string::npos);
  EXPECT_NE(html.find("--report single"), std::string::npos) << "the command line at the top says so";
  EXPECT_EQ(run_command(kCli + " compare levoy levoy --report zip 2>&1").code, 2);
}

// The side files of the folder report hold every pixel of an input with records, each with
// its record count and, for a pixel of more than 32 records, 32 groups whose last
// accumulated opacity is the pixel's last record's, bit for bit.
TEST(Compare, FolderReportSideFilesHoldEveryPixel) {
  const TempDir tmp("sidefiles");
  const fs::path& dir = tmp.path;
  const std::string a = (dir / "a.exr").string(), rec = (dir / "a_rec.exr").string();
  ASSERT_EQ(run_command(kCli + " render splatting" + kSmall + " -o " + a + " --records " + rec).code, 0);
  const auto r = run_command(kCli + " compare " + a + "+" + rec + " levoy" + kSmall + " -o " + (dir / "out").string() +
                             " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const SampleRecords records = io::read_deep_exr(rec).records;
  EXPECT_LT(fs::file_size(dir / "out" / "report.html"), 200u * 1000u);
  std::size_t pixels = 0, grouped = 0, with = 0;
  for (int band = 0; band < 2; ++band) {
    std::string text = read(dir / "out" / "rays" / metrics::detail::ray_band_name(band));
    const std::string call = "dvrdiffRays(" + std::to_string(band) + ",";
    ASSERT_EQ(text.rfind(call, 0), 0u);
    const auto j = nlohmann::json::parse(text.substr(call.size(), text.rfind(");") - call.size()));
    const auto& in = j["inputs"]["A"];
    const std::string bytes = metrics::base64_decode(in["acc"].get<std::string>());
    std::vector<float> acc(bytes.size() / 4);
    std::memcpy(acc.data(), bytes.data(), acc.size() * 4);
    const std::size_t y0 = j["y0"].get<std::size_t>();
    std::size_t at = 0;
    for (std::size_t i = 0; i < in["count"].size(); ++i, ++pixels) {
      const std::size_t p = y0 * 24 + i, n = in["count"][i].get<std::size_t>();
      ASSERT_EQ(n, records.count(p)) << "pixel " << p;
      const std::size_t m = std::min<std::size_t>(n, 32);
      grouped += n > 32;
      with += n > 0;
      if (n) {
        EXPECT_EQ(acc[at + m - 1], records.pixel(p).back().accumulated_alpha) << "pixel " << p;
      }
      at += m;
    }
    EXPECT_EQ(acc.size(), at) << "one accumulated opacity per entry";
  }
  EXPECT_EQ(pixels, 24u * 24u) << "every pixel";
  EXPECT_GT(with, 100u);
  EXPECT_GT(grouped, 0u) << "splats overlap: some pixel has more than 32 records";
}

TEST(Compare, CellFaceAgainstRegularSamplingIsRegistered) {
  const auto r = run_command(kCli + " compare levoy levoy" + kSmall +
                             " --set view.eye=[1.6,1.3,2.5] --set-b reconstruction.sampling.pattern=CF --format json" + kLow);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = json_of(r.out);
  const auto& d = j["pairs"][0]["data"];
  EXPECT_EQ(d["pairing"], "registered");
  EXPECT_NE(d["pairing_reason"].get<std::string>().find("different depth intervals"), std::string::npos);
  for (const auto& a : d["alphas"]) {
    ASSERT_GT(a["reached_both"].get<int>(), 0);
    const auto& g = a["corr"]["grey"];
    ASSERT_FALSE(g["mean"].is_null());
    EXPECT_LE(g["max"].get<double>(), 1.0);
  }
  // Forcing index pairing is reported as such.
  const auto ri = run_command(kCli + " compare levoy levoy" + kSmall +
                              " --set view.eye=[1.6,1.3,2.5] --set-b reconstruction.sampling.pattern=CF --pairing index");
  ASSERT_EQ(ri.code, 0);
  EXPECT_NE(ri.out.find("pairing index: index by index, as requested"), std::string::npos) << ri.out;
}

TEST(Compare, FailAboveGatesTheExitCode) {
  const std::string base = kCli + " compare levoy voltx" + kSmall;
  const auto over = run_command(base + " --fail-above mae=0,rmse=1000 2>&1");
  EXPECT_EQ(over.code, 1) << over.out;
  EXPECT_NE(over.out.find("bound exceeded: A - B: mae"), std::string::npos) << over.out;
  const auto under = run_command(base + " --fail-above mae=1000 --fail-above nsd_abs_0.95=1000");
  EXPECT_EQ(under.code, 0) << under.out;
  const auto j = json_of(run_command(base + " --fail-above rmse=0 --format json").out);
  ASSERT_EQ(j["bounds"].size(), 1u);
  EXPECT_EQ(j["bounds"][0]["exceeded"], true);
}

TEST(Compare, UsageErrors) {
  const auto unknown = run_command(kCli + " compare levoy levoy --fail-above bogus=1 2>&1");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("unknown metric \"bogus\""), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("nsd_abs_0.95"), std::string::npos) << "lists the allowed names";
  EXPECT_NE(unknown.out.find("corr_deficit_0.75"), std::string::npos);
  EXPECT_EQ(run_command(kCli + " compare levoy levoy --fail-above mae=abc 2>&1").code, 2);
  EXPECT_EQ(run_command(kCli + " compare levoy levoy --alpha 1.5 2>&1").code, 2);
  EXPECT_EQ(run_command(kCli + " compare levoy levoy --format xml 2>&1").code, 2);
  const auto three = run_command(kCli + " compare levoy voltx shear-warp 2>&1");
  EXPECT_EQ(three.code, 2);
  EXPECT_NE(three.out.find("--reference"), std::string::npos);
  EXPECT_EQ(run_command(kCli + " compare levoy 2>&1").code, 2);
  // Repeatable options take one value each, so inputs may follow them.
  const auto sizes = run_command(kCli + " compare --set-b image.width=16 --fail-above mae=1000 levoy levoy 2>&1");
  EXPECT_EQ(sizes.code, 5) << "two sizes: the images differ in size";
  EXPECT_NE(sizes.out.find("the images differ in size: A (levoy) is 256x256, B (levoy) is 16x256"),
            std::string::npos)
      << sizes.out;
  // As dvrdiff render: neither a file nor a preset is an unreadable input.
  const auto unknown_preset = run_command(kCli + " compare levoy nosuchpreset 2>&1");
  EXPECT_EQ(unknown_preset.code, 3);
  EXPECT_NE(unknown_preset.out.find("nosuchpreset: no such spec file or preset"), std::string::npos);
}

TEST(Compare, UnreadableInputs) {
  const TempDir tmp("unreadable");
  const fs::path& dir = tmp.path;
  const auto missing = run_command(kCli + " compare " + (dir / "nothere.exr").string() + " levoy 2>&1");
  EXPECT_EQ(missing.code, 3);
  EXPECT_NE(missing.out.find("nothere.exr: no such file"), std::string::npos) << missing.out;
  std::ofstream(dir / "garbage.exr") << "not an image";
  EXPECT_EQ(run_command(kCli + " compare " + (dir / "garbage.exr").string() + " levoy 2>&1").code, 3);
  std::ofstream(dir / "truncated.exr") << "v/1\x01garbage";
  EXPECT_EQ(run_command(kCli + " compare " + (dir / "truncated.exr").string() + " levoy 2>&1").code, 3);
}

TEST(Compare, RenderedFilesAgainstSpecs) {
  const TempDir tmp("files");
  const fs::path& dir = tmp.path;
  const std::string a = (dir / "a.exr").string(), rec = (dir / "a_rec.exr").string();
  ASSERT_EQ(run_command(kCli + " render levoy" + kSmall + " -o " + a + " --records " + rec).code, 0);
  // Flat image and records together, against the same spec rendered on the fly.
  auto r = run_command(kCli + " compare " + a + "+" + rec + " levoy" + kSmall + kLow + " --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = json_of(r.out);
  EXPECT_EQ(j["pairs"][0]["image"]["channels"]["R"]["mae"], 0.0);
  EXPECT_EQ(j["pairs"][0]["data"]["alphas"][0]["nsd"]["max"], 0);
  // The deep file alone: its image is the flattened records.
  r = run_command(kCli + " compare " + rec + " " + a + " --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  j = json_of(r.out);
  EXPECT_LT(j["pairs"][0]["image"]["channels"]["grey"]["max_abs"].get<double>(), 1e-6);
  EXPECT_TRUE(j["pairs"][0]["data"].is_null()) << "the flat file has no records";
  // A flat image alone gives image-level metrics only, and says so.
  r = run_command(kCli + " compare " + a + " levoy" + kSmall);
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("no sample records"), std::string::npos) << r.out;
  // --set-a and --set-b do not apply to files (--set applies to the spec inputs only).
  EXPECT_EQ(run_command(kCli + " compare " + a + " levoy --set-a image.width=8 2>&1").code, 2);
}

TEST(Compare, EveryInputAgainstAReference) {
  const TempDir tmp("reference");
  const fs::path& dir = tmp.path;
  const auto r = run_command(kCli + " compare voltx shear-warp opacity-weighting --reference levoy" + kSmall +
                             " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* p : {"A - R", "B - R", "C - R"}) EXPECT_NE(r.out.find(p), std::string::npos) << p;
  EXPECT_TRUE(fs::exists(dir / "A-R" / "metrics.exr"));
  EXPECT_TRUE(fs::exists(dir / "C-R" / "nsd_0.75_rainbow.png"));
  const std::string html = read(dir / "report.html");
  EXPECT_NE(html.find("<svg class=\"chart\""), std::string::npos) << "the Fig. 8 bar chart";
  EXPECT_NE(html.find("as the paper's Fig. 8"), std::string::npos);
  // The reference may be one of the inputs: it is not compared with itself.
  const auto s = run_command(kCli + " compare levoy voltx --reference levoy" + kSmall);
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_NE(s.out.find("B - A"), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("A - A"), std::string::npos);
}

// The verdict of report.html's self-test (report.html#selftest...) in headless Chromium, or
// empty when no browser is installed; `dom` gets the page as the browser left it.
std::string chromium_selftest(const fs::path& dir, const std::string& hash, std::string& dom) {
  std::string browser;
  for (const char* b : {"chromium", "chromium-browser", "google-chrome"})
    if (test::have_command(b)) {
      browser = b;
      break;
    }
  if (browser.empty()) return "";
  const std::string url = "file://" + fs::absolute(dir / "report.html").string() + hash;
  dom = run_command(browser +
                    " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run"
                    " --user-data-dir=" + (dir / "profile").string() +
                    " --virtual-time-budget=15000 --dump-dom '" + url + "' 2>/dev/null")
            .out;
  const auto at = dom.find("data-selftest=\"");
  if (at == std::string::npos) return "the page's script did not run: " + dom.substr(0, 2000);
  return dom.substr(at + 15, dom.find('"', at + 15) - at - 15);
}

TEST(Compare, ReportOpensInHeadlessChromium) {
  if (!test::have_command("chromium") && !test::have_command("chromium-browser") && !test::have_command("google-chrome"))
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium): report check skipped";
  for (const char* form : {"folder", "single"}) {
    SCOPED_TRACE(form);
    const TempDir tmp(std::string("chromium-") + form);
    const fs::path& dir = tmp.path;
    ASSERT_EQ(run_command(kCli + " compare levoy levoy" + kSmall +
                          " --set view.eye=[1.6,1.3,2.5] --set-b reconstruction.sampling.pattern=CF -o " +
                          dir.string() + kLow + " --report " + form)
                  .code,
              0);
    std::string dom;
    EXPECT_EQ(chromium_selftest(dir, "#selftest", dom), "ok: 1 ray viewers");
    // The ray viewer drew its plots into the page.
    EXPECT_NE(dom.find("class=\"plot lanes\""), std::string::npos);
    EXPECT_NE(dom.find("class=\"plot acc\""), std::string::npos);
    EXPECT_NE(dom.find("accumulated opacity"), std::string::npos);
  }
}

// In the folder report a click on any pixel shows that pixel, not the centre of a cell:
// splatting against levoy, where pixels have more than 32 records, clicked at (13, 6).
TEST(Compare, FolderReportShowsTheExactPixelClicked) {
  if (!test::have_command("chromium") && !test::have_command("chromium-browser") && !test::have_command("google-chrome"))
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium): report check skipped";
  const TempDir tmp("chromium-pixel");
  const fs::path& dir = tmp.path;
  ASSERT_EQ(run_command(kCli + " compare splatting levoy" + kSmall + " -o " + dir.string()).code, 0);
  std::string dom;
  EXPECT_EQ(chromium_selftest(dir, "#selftest=13,6", dom), "ok: 1 ray viewers");
  EXPECT_NE(dom.find("data-pixel=\"13,6\""), std::string::npos);
  EXPECT_NE(dom.find("Pixel (13, 6): A has "), std::string::npos);
  EXPECT_NE(dom.find("groups of consecutive records"), std::string::npos) << "splats overlap at that pixel";
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// Each input is rendered once, its records planned from the alphas (docs/compare.md, "One
// render per input"): ray casting against splatting and against coherent projection with
// the default alphas, where the splats reach 0.95 and the rays go on past it, renders no
// input again; the Corr values are defined where both reach alpha and no records are cut.
TEST(Compare, RendersEachInputOnceWithTheRecordsTheAlphasNeed) {
  for (const char* b : {"splatting --set-b classification.color_domain=NAS", "coherent-projection"}) {
    SCOPED_TRACE(b);
    const auto r = run_command(kCli + " compare levoy " + b + kSmall + " --format json 2>&1");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("again"), std::string::npos) << r.out;
    const auto j = json_of(r.out);
    std::size_t defined = 0;
    for (const auto& a : j["pairs"][0]["data"]["alphas"]) {
      EXPECT_EQ(a["records_cut"], 0) << a.dump();
      defined += a["corr"]["grey"]["count"].get<std::size_t>();
    }
    EXPECT_GT(defined, 0u) << "some pixel reaches an alpha in both, so Corr is compared somewhere";
  }
}

// Two object-order inputs, both cut at the largest alpha: the first renders with every
// record, the second as deep as the first's crossings need, and neither is rendered again.
// The data-level metrics are those of the two renderings' complete records (rendered to deep
// EXR files and compared as files), value for value.
TEST(Compare, TwoObjectOrderInputsAreEachRenderedOnce) {
  const TempDir tmp("object-order");
  const auto r = run_command(kCli + " compare splatting coherent-projection" + kSmall +
                             " --set-a classification.color_domain=NAS --format json 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("again"), std::string::npos) << r.out;
  const fs::path& d = tmp.path;
  ASSERT_EQ(run_command(kCli + " render splatting" + kSmall + " --set classification.color_domain=NAS -o " +
                        (d / "a.exr").string() + " --records " + (d / "a-rec.exr").string() + " 2>&1").code, 0);
  ASSERT_EQ(run_command(kCli + " render coherent-projection" + kSmall + " -o " + (d / "b.exr").string() +
                        " --records " + (d / "b-rec.exr").string() + " 2>&1").code, 0);
  const auto files = run_command(kCli + " compare " + (d / "a.exr").string() + "+" + (d / "a-rec.exr").string() + " " +
                                 (d / "b.exr").string() + "+" + (d / "b-rec.exr").string() + " --format json 2>&1");
  ASSERT_EQ(files.code, 0) << files.out;
  const auto planned = json_of(r.out)["pairs"][0]["data"], complete = json_of(files.out)["pairs"][0]["data"];
  ASSERT_EQ(planned["alphas"].size(), complete["alphas"].size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < planned["alphas"].size(); ++i) {
    const auto &p = planned["alphas"][i], &c = complete["alphas"][i];
    EXPECT_EQ(p["records_cut"], 0);
    EXPECT_EQ(p["nsd"], c["nsd"]);
    EXPECT_EQ(p["corr"], c["corr"]);
    compared += p["corr"]["grey"]["count"].get<std::size_t>();
  }
  EXPECT_GT(compared, 0u) << "Corr is compared somewhere";
}

// Progress goes to a terminal only: under script(1) (a pseudo-terminal) study accuracy names
// each combination "k of n"; in a pipe it prints none of it.
TEST(Compare, ProgressOnATerminalOnly) {
  const TempDir tmp("progress");
  const std::string cmd = kCli + " study accuracy levoy --vary reconstruction.sampling.step=1,0.5 --reference levoy --repeats 1" +
                          kSmall + " -o " + (tmp.path / "acc").string();
  const auto piped = run_command(cmd + " 2>&1");
  ASSERT_EQ(piped.code, 0) << piped.out;
  EXPECT_EQ(piped.out.find("1 of 2"), std::string::npos) << piped.out;
  const auto tty = run_command("script -qec '" + cmd + "' /dev/null 2>&1");
  ASSERT_EQ(tty.code, 0) << tty.out;
  EXPECT_NE(tty.out.find("dvrdiff study accuracy: 1 of 2"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("dvrdiff study accuracy: 2 of 2"), std::string::npos) << tty.out;
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// The Ramp of Fig. 11 under a binary surface of one colour and opacity: constant sample
// vectors, so Pearson's Corr is undefined everywhere and the accumulated reading is not.
TEST(Compare, TheCorrReadingIsChosenAndStated) {
  const std::string ramp =
      " --set 'scene.volume={\"generator\":\"ramp\",\"n\":4,\"axis\":\"x\",\"low\":0,\"high\":255}'"
      " --set image.width=24 --set image.height=24 --set classification.combine=replace"
      " --set color_lighting.opacity_correction.convention=none"
      " --set reconstruction.sampling.pattern=REG --set reconstruction.sampling.step=0.1"
      " --set 'classification.surface={\"type\":\"BIN\",\"range\":[127,255],\"color\":[1,1,1],\"opacity\":0.45}'"
      " --set-b classification.surface.opacity=0.3 --alpha 0.75 --format json";
  const auto plain = run_command(kCli + " compare levoy levoy" + ramp);
  ASSERT_EQ(plain.code, 0) << plain.out;
  const auto pj = json_of(plain.out)["pairs"][0]["data"];
  EXPECT_EQ(pj["corr_reading"], "values=composited,form=pearson,leading=keep");
  EXPECT_TRUE(pj["alphas"][0]["corr"]["grey"]["mean"].is_null()) << pj.dump();
  const auto acc = run_command(kCli + " compare levoy levoy" + ramp + " --corr values=accumulated");
  ASSERT_EQ(acc.code, 0) << acc.out;
  const auto aj = json_of(acc.out)["pairs"][0]["data"];
  EXPECT_EQ(aj["corr_reading"], "values=accumulated,form=pearson,leading=keep");
  const double mean = aj["alphas"][0]["corr"]["A"]["mean"].get<double>();
  EXPECT_GT(mean, 0.5);
  EXPECT_LT(mean, 1.0);
  // The text output states the reading too.
  const auto text = run_command(kCli + " compare levoy levoy" + ramp.substr(0, ramp.find(" --format")) +
                                " --corr values=accumulated,form=cosine");
  EXPECT_NE(text.out.find("Corr reading: values=accumulated,form=cosine,leading=keep\n"), std::string::npos) << text.out;
  // A wrong reading is a usage error naming the part and what was expected.
  const auto bad = run_command(kCli + " compare levoy levoy" + ramp + " --corr values=opacity 2>&1");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--corr: \"values=opacity\" (expected values=composited, classified or accumulated)"),
            std::string::npos)
      << bad.out;
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// An object-order input compared with a ray cast is rendered band by band (16 rows first,
// then, its records being few, the other 32 rows of a 48-row image: RecordBands) and its
// records compared as each band comes: the data metrics are
// those of its whole records read from files (where nothing is banded), and metrics.json says
// how many bands each input took.
TEST(Compare, AnObjectOrderInputRendersBandByBandWithTheWholeMetrics) {
  const TempDir tmp("banded");
  const std::string size = " --set image.width=24 --set image.height=48 --set scene.volume.n=9 --set scene.volume.d=2";
  const std::string nas = " --set-b classification.color_domain=NAS";
  const auto banded = run_command(kCli + " compare levoy splatting" + size + nas + kLow + " --format json -o " +
                                  (tmp.path / "banded").string() + " 2>/dev/null");
  ASSERT_EQ(banded.code, 0) << banded.out;
  const auto jb = json_of(banded.out);
  EXPECT_EQ(jb["timing"]["render_bands_A"], 1);
  EXPECT_EQ(jb["timing"]["render_bands_B"], 2);
  const std::string image = (tmp.path / "b.exr").string(), records = (tmp.path / "b_records.exr").string();
  const auto r = run_command(kCli + " render splatting" + size + " --set classification.color_domain=NAS -o " +
                             image + " --records " + records + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto whole = run_command(kCli + " compare levoy " + image + "+" + records + size + kLow +
                                 " --format json 2>/dev/null");
  ASSERT_EQ(whole.code, 0) << whole.out;
  const auto jw = json_of(whole.out);
  EXPECT_TRUE(jw["timing"]["render_bands_B"].is_null());
  const auto& data = jb["pairs"][0]["data"];
  EXPECT_EQ(data, jw["pairs"][0]["data"]);
  EXPECT_EQ(data["pairing"], "registered");
  EXPECT_GT(data["alphas"][0]["reached_both"].get<int>(), 50);
  EXPECT_EQ(jb["pairs"][0]["image"], jw["pairs"][0]["image"]);
}

}  // namespace
}  // namespace dvrdiff
