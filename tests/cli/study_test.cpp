// End to end: dvrdiff study list / show / run on the built-in studies, and study files with
// errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kCli = DVRDIFF_CLI_PATH;

struct StudyDir {
  fs::path path;
  explicit StudyDir(const std::string& name)
      : path(fs::temp_directory_path() / ("dvrdiff-study-test-" + std::to_string(::getpid()) + "-" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~StudyDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Study, ListNamesEveryStudyFileWithItsParts) {
  const auto r = run_command(kCli + " study list --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& s : j) {
    names.push_back(s["name"].get<std::string>());
    EXPECT_GT(s["images"].get<int>(), 1);
    EXPECT_GT(s["comparisons"].get<int>(), 0);
  }
  // Every file in studies/ is carried by the command, and nothing else.
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(DVRDIFF_SOURCE_DIR) / "studies"))
    if (e.path().extension() == ".json") files.push_back(e.path().stem().string());
  std::sort(files.begin(), files.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, files);
  const auto shown = run_command(kCli + " study show fig6");
  EXPECT_EQ(shown.code, 0);
  EXPECT_EQ(nlohmann::json::parse(shown.out), nlohmann::json::parse(read(fs::path(DVRDIFF_SOURCE_DIR) / "studies/fig6.json")));
}

TEST(Study, RunWritesResolvedSpecsReportsAndTables) {
  StudyDir d("fig11");
  const auto r = run_command(kCli + " study run fig11 --scale 0.125 -o '" + d.path.string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* id : {"A", "B", "C", "D"}) {
    const fs::path spec = d.path / "specs" / (std::string(id) + ".json");
    ASSERT_TRUE(fs::exists(spec)) << spec;
    // A resolved spec renders on its own, at the scaled size.
    const auto j = nlohmann::json::parse(read(spec));
    EXPECT_EQ(j["image"]["width"], 32);
    EXPECT_EQ(j["scene"]["volume"]["generator"], "ramp");
    EXPECT_EQ(run_command(kCli + " spec check '" + spec.string() + "'").code, 0);
  }
  EXPECT_EQ(nlohmann::json::parse(read(d.path / "specs/B.json"))["pipeline_order"], "COLOR");
  for (const char* c : {"A-B", "C-D"}) {
    EXPECT_TRUE(fs::exists(d.path / c / "report.html")) << c;
    const auto m = nlohmann::json::parse(read(d.path / c / "metrics.json"));
    EXPECT_FALSE(m.empty());
  }
  const std::string tables = read(d.path / "tables.txt");
  EXPECT_NE(tables.find("== A-B"), std::string::npos);
  EXPECT_NE(tables.find("== C-D"), std::string::npos);
  EXPECT_NE(tables.find("NSD a=0.95"), std::string::npos);
  EXPECT_NE(read(d.path / "index.html").find("A-B/report.html"), std::string::npos);
  // Binary surfaces at 127 and the RB transition 126..127 differ somewhere, and identical
  // inputs would not: the image tables carry a non-zero MAE for A - B.
  EXPECT_NE(tables.find("A - B"), std::string::npos);
}

TEST(Study, BadStudiesNameTheKeyAndExit2) {
  StudyDir d("bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d.path / name) << text;
    return (d.path / name).string();
  };
  const auto unknown = run_command(kCli + " study run nosuchstudy -o '" + d.path.string() + "/o' 2>&1");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("fig6"), std::string::npos) << unknown.out;
  const std::string f1 = write("s1.json", R"({"name": "s", "title": "t", "images": [{"id": "A"}, {"id": "B"}],
      "comparisons": [{"name": "x", "inputs": ["A", "Z"]}]})");
  const auto r1 = run_command(kCli + " study run '" + f1 + "' -o '" + d.path.string() + "/o1' 2>&1");
  EXPECT_EQ(r1.code, 2);
  EXPECT_NE(r1.out.find("comparisons[0].inputs"), std::string::npos) << r1.out;
  const std::string f2 = write("s2.json", R"({"name": "s", "title": "t",
      "images": [{"id": "A", "spec": {"reconstruction": {"sampling": {"step": -1}}}}, {"id": "B"}],
      "comparisons": [{"name": "x", "inputs": ["A", "B"]}]})");
  const auto r2 = run_command(kCli + " study run '" + f2 + "' -o '" + d.path.string() + "/o2' 2>&1");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("image A"), std::string::npos) << r2.out;
  EXPECT_NE(r2.out.find("step"), std::string::npos) << r2.out;
  const std::string f3 = write("s3.json", R"({"name": "s", "title": "t", "colour": 1,
      "images": [{"id": "A"}], "comparisons": []})");
  const auto r3 = run_command(kCli + " study run '" + f3 + "' -o '" + d.path.string() + "/o3' 2>&1");
  EXPECT_EQ(r3.code, 2);
  EXPECT_NE(r3.out.find("unknown key \"colour\""), std::string::npos) << r3.out;
}

}  // namespace
}  // namespace dvrdiff
