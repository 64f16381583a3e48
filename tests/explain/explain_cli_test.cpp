// End to end: dvrdiff explain's text and JSON, its output folder, and its exit codes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kCli = DVRDIFF_CLI_PATH;
const std::string kSmall = " --set image.width=24 --set image.height=24 --set scene.volume.n=9 --set scene.volume.d=2";
const std::string kPair = kCli + " explain levoy levoy --set-b reconstruction.sampling.step=0.5 --set-b pipeline_order=DATA" + kSmall;

TEST(ExplainCli, TextNamesTheMetricsGroupsInteractionAndRenders) {
  const auto r = run_command(kPair + " --metric grey.mae,nsd.0.5");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* s : {"grey.mae", "nsd.0.5", "reconstruction.sampling.step", "pipeline_order", "Shapley",
                        "share", "interaction", "total", "renders: 4"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(ExplainCli, JsonHasEachMetricWithItsGroupsAndTheRenders) {
  const auto r = run_command(kPair + " --metric grey.mae,grey.rmse --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["renders"], 4);
  EXPECT_TRUE(j["merged"].is_array());
  for (const char* name : {"grey.mae", "grey.rmse"}) {
    const auto& m = j["metrics"][name];
    ASSERT_TRUE(m.is_object()) << name;
    EXPECT_GT(m["total"].get<double>(), 0);
    EXPECT_TRUE(m["interaction"].is_number());
    EXPECT_TRUE(m["carry_90"].is_array() || m["carry_90"].is_null());
    ASSERT_EQ(m["groups"].size(), 2u);
    double sum = 0;
    for (const auto& g : m["groups"]) {
      for (const char* key : {"items", "alone_from_a", "alone_from_b", "shapley", "share"})
        EXPECT_TRUE(g.contains(key)) << key;
      EXPECT_FALSE(g.contains("error"));  // exact
      sum += g["shapley"].get<double>();
    }
    EXPECT_NEAR(sum, m["total"].get<double>(), 1e-9 * m["total"].get<double>());
  }
}

TEST(ExplainCli, OutputFolderHasTheJsonTheTextAndThePictures) {
  const test::TempDir temp("dvrdiff-explain-test");  // tests/support/temp_dir.hpp
  const fs::path dir = temp / "out";  // explain -o makes it
  const auto r = run_command(kPair + " --metric grey.mae -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"explain.json", "explain.txt", "explain.html", "A.png", "B.png", "path-1.png", ".dvrdiff-output"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream in(dir / "explain.txt");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("grey.mae"), std::string::npos);
  // The page: one bar per group and metric, and every picture of the path, each one on disk.
  std::ifstream page_in(dir / "explain.html");
  std::stringstream page;
  page << page_in.rdbuf();
  const std::string html = page.str();
  const auto j = nlohmann::json::parse(std::ifstream(dir / "explain.json"));
  std::size_t bars = 0, at = 0;
  while ((at = html.find("<rect class=\"bar\"", at)) != std::string::npos) ++bars, ++at;
  EXPECT_EQ(bars, j["metrics"]["grey.mae"]["groups"].size());
  std::size_t images = 0;
  for (const auto& step : j["path"])
    if (step.contains("png")) {
      ++images;
      const std::string png = step["png"].get<std::string>();
      EXPECT_NE(html.find("<img src=\"" + png + "\""), std::string::npos) << png;
      EXPECT_TRUE(fs::exists(dir / png)) << png;
    }
  EXPECT_EQ(images, j["path"].size()) << "A, every step and B";
  fs::remove_all(dir);
}

TEST(ExplainCli, AnUnknownMetricIsExitTwoNamingIt) {
  const auto r = run_command(kPair + " --metric grey.mae,grey.mad 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("grey.mad"), std::string::npos) << r.out;
}

TEST(ExplainCli, AMissingSpecFileIsExitThree) {
  const auto r = run_command(kCli + " explain levoy /nonexistent/spec.json 2>&1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/spec.json"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// --fit-tf fits both inputs' classifications to their volumes before anything is explained
// (a checkerboard of 0 .. 100: the transfer function's 0 .. 255 onto it), and A as rendered
// carries the fitted spec; a bad mode is exit 2.
TEST(ExplainCli, FitTfFitsBothInputs) {
  const test::TempDir temp("dvrdiff-explain-fit");  // tests/support/temp_dir.hpp
  const fs::path dir = temp / "out";  // explain -o makes it
  const std::string cmd = kCli + " explain levoy levoy --set-b pipeline_order=DATA --set scene.volume.high=100" +
                          " --set image.width=16 --set image.height=16 --metric grey.mae";
  const auto r = run_command(cmd + " --fit-tf range -o " + dir.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* who : {"dvrdiff explain: A (levoy): classification values 0 .. 255 mapped onto 0 .. 100",
                          "dvrdiff explain: B (levoy): classification values 0 .. 255 mapped onto 0 .. 100"})
    EXPECT_NE(r.out.find(who), std::string::npos) << r.out;
  const auto shown = run_command(kCli + " spec show " + (dir / "A.png").string());
  ASSERT_EQ(shown.code, 0) << shown.out;
  EXPECT_EQ(nlohmann::json::parse(shown.out)["classification"]["opacity"][1][0], 100.0);
  fs::remove_all(dir);
  EXPECT_EQ(run_command(cmd + " --fit-tf median 2>&1").code, 2);
}

}  // namespace
}  // namespace dvrdiff
