// dvrdiff study accuracy, end to end on tiny renders (one row per combination, zero error
// against itself, INTEG approaching PREINT, errors naming the key), and the Pareto front on
// a hand-made point set.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "workflow/accuracy.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kCli = DVRDIFF_CLI_PATH;

// A fresh folder for one test (tests/support/temp_dir.hpp).
struct TempDir : test::TempDir {
  explicit TempDir(const std::string& name) : test::TempDir("dvrdiff-accuracy-test", name) {}
};

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return std::size_t(it - header.begin());
}

// 16 x 16 renders of the ramp along the view: quick, and INTEG has an exact answer.
const char* kSpec = R"({"image": {"width": 16, "height": 16},
  "scene": {"volume": {"generator": "ramp", "n": 5, "axis": "z"}},
  "reconstruction": {"sampling": {"step": 0.5}},
  "color_lighting": {"opacity_precision": "float64"}})";

TEST(StudyAccuracy, OneRowPerCombinationZeroAgainstItselfAndThePlot) {
  TempDir d("rows");
  const std::string spec = d.write("spec.json", kSpec);
  const auto r = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.step=0.5,1,2" +
                             " --vary color_lighting.integration=INTEG,DISC --reference " + spec +
                             " --repeats 1 -o '" + (d.path() / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_csv(d.path() / "out" / "accuracy.csv");
  ASSERT_EQ(rows.size(), 1u + 3 * 2);
  const auto& h = rows[0];
  const std::size_t step = column(h, "reconstruction.sampling.step"), rmse = column(h, "rmse_grey"),
                    rmse_a = column(h, "rmse_A"), max = column(h, "max_abs_grey"),
                    nsd = column(h, "nsd_mean_abs_0.75"), pareto = column(h, "pareto");
  int on_front = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), h.size()) << i;
    on_front += rows[i][pareto] == "1";
    if (rows[i][step] == "0.5" && rows[i][column(h, "color_lighting.integration")] == "INTEG") {
      EXPECT_EQ(std::stod(rows[i][rmse]), 0.0);
      EXPECT_EQ(std::stod(rows[i][rmse_a]), 0.0);
      EXPECT_EQ(std::stod(rows[i][max]), 0.0);
      EXPECT_EQ(std::stod(rows[i][nsd]), 0.0);
      EXPECT_EQ(rows[i][pareto], "1");  // no error: nothing slower-or-equal beats it
    } else {
      EXPECT_GT(std::stod(rows[i][rmse]), 0.0) << i;
    }
  }
  EXPECT_GE(on_front, 1);
  std::ifstream svg(d.path() / "out" / "accuracy.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<polyline"), std::string::npos);
  EXPECT_NE(text.str().find("0.5 INTEG"), std::string::npos);  // points are labelled
  EXPECT_NE(r.out.find("RMSE grey"), std::string::npos);
}

TEST(StudyAccuracy, IntegErrorAgainstPreintFallsAsTheStepShrinks) {
  TempDir d("converge");
  const std::string spec = d.write("spec.json", kSpec);
  const auto r = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.step=2,1,0.5,0.25,0.125" +
                             " --reference " + spec + " --set color_lighting.integration=PREINT --repeats 1 --format json");
  // --set applies to both, so the study spec is made INTEG by the varied item instead.
  ASSERT_EQ(r.code, 0) << r.out;
  const auto again = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.step=2,1,0.5,0.25,0.125" +
                                 " --vary color_lighting.integration=INTEG --reference " +
                                 d.write("ref.json", R"({"image": {"width": 16, "height": 16},
  "scene": {"volume": {"generator": "ramp", "n": 5, "axis": "z"}},
  "color_lighting": {"integration": "PREINT", "opacity_precision": "float64"}})") + " --repeats 1 --format json");
  ASSERT_EQ(again.code, 0) << again.out;
  const auto j = nlohmann::json::parse(again.out);
  ASSERT_EQ(j["rows"].size(), 5u);
  double previous = INFINITY;
  for (const auto& row : j["rows"]) {
    const double e = row["rmse"]["grey"].get<double>();
    EXPECT_LT(e, previous) << row["label"];
    if (std::isfinite(previous)) {
      EXPECT_NEAR(e / previous, 0.5, 0.25) << row["label"];  // first order in the step
    }
    EXPECT_GT(e, 0.0);
    previous = e;
  }
  EXPECT_LT(previous, 0.02);
  // PREINT against itself at every step: the ramp is exact at any step.
  const auto preint = nlohmann::json::parse(r.out);
  for (const auto& row : preint["rows"]) EXPECT_LT(row["rmse"]["grey"].get<double>(), 1e-6);
}

TEST(StudyAccuracy, BadVaryKeysValuesAndSizesAreNamed) {
  TempDir d("bad");
  const std::string spec = d.write("spec.json", kSpec);
  const auto key = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.stpe=1,2 --reference " + spec + " 2>&1");
  EXPECT_EQ(key.code, 2);
  EXPECT_NE(key.out.find("reconstruction.sampling.stpe"), std::string::npos) << key.out;
  const auto value = run_command(kCli + " study accuracy " + spec + " --vary color_lighting.integration=INTEG,INTEGR --reference " + spec + " 2>&1");
  EXPECT_EQ(value.code, 2);
  EXPECT_NE(value.out.find("INTEGR"), std::string::npos) << value.out;
  EXPECT_NE(value.out.find("color_lighting.integration"), std::string::npos) << value.out;
  const auto malformed = run_command(kCli + " study accuracy " + spec + " --vary nothing --reference " + spec);
  EXPECT_EQ(malformed.code, 2);
  const std::string small = d.write("small.json", R"({"image": {"width": 8, "height": 8}})");
  const auto size = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.step=1 --reference " + small + " 2>&1");
  EXPECT_EQ(size.code, 3);
  EXPECT_NE(size.out.find("8x8"), std::string::npos) << size.out;
  EXPECT_NE(size.out.find("16x16"), std::string::npos) << size.out;
}

TEST(StudyAccuracy, AnImageReferenceHasNoDataLevelColumns) {
  TempDir d("exr");
  const std::string spec = d.write("spec.json", kSpec);
  const fs::path exr = d.path() / "ref.exr";
  ASSERT_EQ(run_command(kCli + " render " + spec + " -o '" + exr.string() + "'").code, 0);
  const auto r = run_command(kCli + " study accuracy " + spec + " --vary reconstruction.sampling.step=0.5,1 --reference '" +
                             exr.string() + "' --repeats 1 -o '" + (d.path() / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no NSD"), std::string::npos) << r.out;
  const auto rows = read_csv(d.path() / "out" / "accuracy.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& c : rows[0]) EXPECT_EQ(c.find("nsd"), std::string::npos) << c;
  EXPECT_EQ(std::stod(rows[1][column(rows[0], "rmse_grey")]), 0.0);
}

// Every file of studies/accuracy/ is built in and runs (8 x 8, a 9^3 volume): one row per
// combination of its values.
TEST(StudyAccuracy, EveryBuiltInStudyRunsAtATinySize) {
  TempDir d("builtin");
  int studies = 0;
  for (const auto& e : fs::directory_iterator(fs::path(DVRDIFF_SOURCE_DIR) / "studies/accuracy")) {
    if (e.path().extension() != ".json") continue;
    ++studies;
    std::ifstream in(e.path());
    const auto study = nlohmann::json::parse(in);
    std::size_t combinations = 1;
    for (const auto& v : study["vary"]) combinations *= v["values"].size();
    const std::string name = e.path().stem().string();
    const fs::path out = d.path() / name;
    const auto r = run_command(kCli + " study accuracy " + name + " --set image.width=8 --set image.height=8" +
                               " --set scene.volume.n=9 --repeats 1 -o '" + out.string() + "' 2>&1");
    ASSERT_EQ(r.code, 0) << name << ": " << r.out;
    EXPECT_EQ(read_csv(out / "accuracy.csv").size(), 1 + combinations) << name;
  }
  EXPECT_GE(studies, 5);
}

TEST(ParetoFront, HandMadePointSet) {
  using workflow::CostPoint;
  // (time, error): 0 (1, 10), 1 (2, 5), 2 (3, 6) dominated by 1, 3 (4, 1), 4 (4, 2) dominated
  // by 3, 5 (0.5, 20), 6 (2, 5) equal to 1, 7 (5, 1) dominated by 3 (same error, slower).
  const std::vector<CostPoint> p{{1, 10}, {2, 5}, {3, 6}, {4, 1}, {4, 2}, {0.5, 20}, {2, 5}, {5, 1}};
  EXPECT_EQ(workflow::pareto_front(p), (std::vector<std::size_t>{5, 0, 1, 6, 3}));
  EXPECT_TRUE(workflow::pareto_front({}).empty());
  EXPECT_EQ(workflow::pareto_front({{3, 0}}), std::vector<std::size_t>{0});
  // Brute force on a grid of points: on the front exactly when not dominated.
  std::vector<CostPoint> grid;
  for (int i = 0; i < 40; ++i) grid.push_back({double((i * 7) % 11), double((i * 5) % 13)});
  const auto front = workflow::pareto_front(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    bool dominated = false;
    for (const CostPoint& q : grid)
      dominated |= q.time <= grid[i].time && q.error <= grid[i].error && (q.time < grid[i].time || q.error < grid[i].error);
    EXPECT_EQ(std::find(front.begin(), front.end(), i) != front.end(), !dominated) << i;
  }
}

// Values split at commas outside brackets: two transfer functions give two rows.
TEST(StudyAccuracy, VaryValuesSplitOutsideBrackets) {
  TempDir d("split");
  const std::string spec = d.write("spec.json", kSpec);
  const auto r = run_command(kCli + " study accuracy " + spec +
                             " --vary 'classification.opacity=[[0,0.1],[255,0.8]],[[0,0.2],[255,0.6]]'" +
                             " --vary reconstruction.interpolation.filter=trilinear,bspline --reference " + spec +
                             " --repeats 1 --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][0]["values"][0], "[[0,0.1],[255,0.8]]");
  EXPECT_EQ(j["rows"][3]["values"][1], "bspline");
}

}  // namespace
}  // namespace dvrdiff
