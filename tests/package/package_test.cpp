// The installed package as its users see it: `cmake --install` of this build tree into a
// temporary prefix, then the examples and a consumer project configured and built out of
// tree against that prefix with find_package(dvrdiff), and run. Each test installs into a
// prefix of its own, so ctest may run them in parallel.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "base/json_reader.hpp"
#include "base/version.hpp"
#include "tests/support/process.hpp"

namespace fs = std::filesystem;
using dvrdiff::test::run_command;

namespace {

std::string quoted(const fs::path& p) {
  std::string q = "'";
  q += p.string();
  q += "'";
  return q;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory under the system's temporary directory, removed at the end unless
// DVRDIFF_KEEP_PACKAGE_TEST is set (then its path is printed, for a look after a failure).
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "dvrdiff-package-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    if (std::getenv("DVRDIFF_KEEP_PACKAGE_TEST")) {
      std::printf("kept %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const noexcept { return path_; }

 private:
  fs::path path_;
};

class Package : public ::testing::Test {
 protected:
  void SetUp() override {
    prefix_ = dir_.path() / "prefix";
    const auto r = run_command(std::string(DVRDIFF_CMAKE_COMMAND) + " --install " +
                               quoted(DVRDIFF_BINARY_DIR) + " --prefix " + quoted(prefix_) +
                               " 2>&1");
    ASSERT_EQ(r.code, 0) << r.out;
  }

  // Configures and builds the CMake project in `source` against the installed package;
  // returns the build directory.
  fs::path build(const fs::path& source, const std::string& name,
                 const std::string& extra_args = "") {
    const fs::path dir = dir_.path() / name;
    const std::string configure =
        std::string(DVRDIFF_CMAKE_COMMAND) + " -S " + quoted(source) + " -B " + quoted(dir) +
        " -G " + quoted(DVRDIFF_CMAKE_GENERATOR) + " -DCMAKE_BUILD_TYPE=" DVRDIFF_BUILD_TYPE
        " -DCMAKE_CXX_COMPILER=" + quoted(DVRDIFF_CXX_COMPILER) +
        " -DCMAKE_PREFIX_PATH=" + quoted(prefix_) + " " + extra_args + " 2>&1";
    const auto c = run_command(configure);
    EXPECT_EQ(c.code, 0) << configure << "\n" << c.out;
    const auto b = run_command(std::string(DVRDIFF_CMAKE_COMMAND) + " --build " + quoted(dir) +
                               " 2>&1");
    EXPECT_EQ(b.code, 0) << b.out;
    return dir;
  }

  static fs::path example(const char* name) {
    return fs::path(DVRDIFF_SOURCE_DIR) / "examples" / name;
  }

  TempDir dir_;
  fs::path prefix_;
};

TEST_F(Package, InstallsHeadersLibrariesCommandAndPackageFiles) {
  for (const char* f :
       {"include/dvrdiff/specs/spec.hpp", "include/dvrdiff/base/version.hpp",
        "include/dvrdiff/footprints/table.hpp", "include/dvrdiff/render/render.hpp",
        "include/dvrdiff/metrics/metrics.hpp", "lib/cmake/dvrdiff/dvrdiffConfig.cmake",
        "lib/cmake/dvrdiff/dvrdiffConfigVersion.cmake", "lib/cmake/dvrdiff/dvrdiffTargets.cmake",
        "bin/dvrdiff", "share/doc/dvrdiff/spec-reference.md", "share/doc/dvrdiff/CHANGELOG.md"})
    EXPECT_TRUE(fs::exists(prefix_ / f)) << f;
  for (const char* module : {"base", "model", "specs", "filters", "pipeline", "data", "io", "footprints", "raycast", "splat", "render"})
    EXPECT_TRUE(fs::exists(prefix_ / "lib" / ("libdvrdiff_" + std::string(module) + ".a")))
        << module;
  // Internal headers stay internal.
  EXPECT_FALSE(fs::exists(prefix_ / "include/dvrdiff/io/exr_impl.hpp"));
  EXPECT_FALSE(fs::exists(prefix_ / "include/dvrdiff/data/samples_impl.hpp"));

  // The export carries neither the private warning flags nor paths into this tree.
  for (const auto& entry : fs::directory_iterator(prefix_ / "lib/cmake/dvrdiff")) {
    const std::string text = read_file(entry.path());
    EXPECT_EQ(text.find("dvrdiff_warnings"), std::string::npos) << entry.path();
    EXPECT_EQ(text.find("-Wpedantic"), std::string::npos) << entry.path();
    EXPECT_EQ(text.find(DVRDIFF_SOURCE_DIR), std::string::npos) << entry.path();
    EXPECT_EQ(text.find(DVRDIFF_BINARY_DIR), std::string::npos) << entry.path();
  }
  const std::string targets = read_file(prefix_ / "lib/cmake/dvrdiff/dvrdiffTargets.cmake");
  for (const char* t : {"dvrdiff::base", "dvrdiff::model", "dvrdiff::specs", "dvrdiff::filters", "dvrdiff::pipeline", "dvrdiff::data", "dvrdiff::io", "dvrdiff::footprints",
                        "dvrdiff::raycast", "dvrdiff::splat", "dvrdiff::render",
                        "dvrdiff::metrics", "dvrdiff::dvrdiff"})
    EXPECT_NE(targets.find(std::string("add_library(") + t + " "), std::string::npos) << t;

  const auto v = run_command(quoted(prefix_ / "bin/dvrdiff") + " --version");
  EXPECT_EQ(v.code, 0);
  std::string expected = "dvrdiff ";
  expected += dvrdiff::kVersion;
  expected += "\n";
  EXPECT_EQ(v.out, expected);
  std::string literal = "\"";
  literal += dvrdiff::kVersion;
  literal += "\"";
  EXPECT_NE(read_file(prefix_ / "include/dvrdiff/base/version.hpp").find(literal), std::string::npos);
}

TEST_F(Package, ConsumerSeesEveryTargetHeaderAndVersionRule) {
  const fs::path dir = build(fs::path(DVRDIFF_SOURCE_DIR) / "tests/package/consumer", "consumer",
                             "-DEXPECTED_VERSION=" + std::string(dvrdiff::kVersion));
  const auto r = run_command(quoted(dir / "consumer") + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dvrdiff " + std::string(dvrdiff::kVersion) + " (writer " +
                       dvrdiff::kVersion + ")"),
            std::string::npos)
      << r.out;
}

TEST_F(Package, FootprintStudyErrorsFallAsTablesGrow) {
  const fs::path dir = build(example("footprint-study"), "footprint-study");
  const auto r = run_command(quoted(dir / "footprint-study") +
                             " --format csv --repeats 3 --lookups 20000 --radii 2,3");
  ASSERT_EQ(r.code, 0) << r.out;
  // radius,kind,size,max_error,max_at,rms_error,kib,table_ns,exact_ns
  struct Row {
    int size;
    double max, rms, table_ns, exact_ns;
  };
  std::map<std::string, std::vector<Row>> series;  // by "radius kind"
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "radius,kind,size,max_error,max_at,rms_error,kib,table_ns,exact_ns");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 9u) << line;
    series[f[0] + " " + f[1]].push_back(
        {std::stoi(f[2]), std::stod(f[3]), std::stod(f[5]), std::stod(f[7]), std::stod(f[8])});
  }
  ASSERT_EQ(series.size(), 4u) << r.out;  // radii 2 and 3, radial and 2-D tables
  for (auto& [name, rows] : series) {
    ASSERT_GE(rows.size(), 3u) << name;
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.size < b.size; });
    for (std::size_t i = 1; i < rows.size(); ++i) {
      EXPECT_LT(rows[i].max, rows[i - 1].max) << name << " size " << rows[i].size;
      EXPECT_LT(rows[i].rms, rows[i - 1].rms) << name << " size " << rows[i].size;
    }
    for (const Row& row : rows) {
      EXPECT_GT(row.table_ns, 0) << name;
      EXPECT_GT(row.exact_ns, 0) << name;
      EXPECT_LE(row.rms, row.max) << name;
    }
    // The largest table is accurate to well under a percent of the peak (docs/footprints.md:
    // 4.3e-4 at 512 entries, radial).
    EXPECT_LT(rows.back().max, 1e-2) << name;
  }
}

TEST_F(Package, CompareTwoSpecsPrintsImageAndDataMetrics) {
  const fs::path dir = build(example("compare-two-specs"), "compare-two-specs");
  const std::string program = quoted(dir / "compare-two-specs");

  // A spec against itself: no difference at either level. (The default 3^3 checkerboard is
  // thin: its rays reach an accumulated opacity of 0.3 but not the paper's 0.75.)
  const auto same = run_command(program + " levoy levoy --size 24 --alphas 0.3,0.45 --format json");
  ASSERT_EQ(same.code, 0) << same.out;
  const dvrdiff::Json s = dvrdiff::Json::parse(same.out);
  EXPECT_EQ(s["width"], 24);
  EXPECT_EQ(s["differing_percent"].get<double>(), 0.0);
  for (const char* c : {"R", "G", "B", "A", "grey"}) {
    EXPECT_EQ(s["channels"][c]["mae"].get<double>(), 0.0) << c;
    EXPECT_TRUE(s["channels"][c]["psnr_db"].is_null()) << c;  // identical: infinite PSNR
  }
  ASSERT_EQ(s["alphas"].size(), 2u);
  const auto& a03 = s["alphas"][0];
  EXPECT_EQ(a03["alpha"].get<double>(), 0.3);
  EXPECT_GT(a03["reached_both"].get<int>(), 0);
  EXPECT_EQ(a03["reached_a"], a03["reached_b"]);
  ASSERT_FALSE(a03["nsd"].is_null());
  EXPECT_EQ(a03["nsd"]["count"], a03["reached_both"]);
  EXPECT_EQ(a03["nsd"]["min"].get<double>(), 0.0);
  EXPECT_EQ(a03["nsd"]["max"].get<double>(), 0.0);
  ASSERT_FALSE(a03["mean_corr"]["A"].is_null());
  EXPECT_NEAR(a03["mean_corr"]["A"]["mean"].get<double>(), 1.0, 1e-12);

  // Two algorithms: they differ, and each number is in its range.
  const auto two = run_command(program + " levoy shear-warp --size 24 --alphas 0.3 --format json");
  ASSERT_EQ(two.code, 0) << two.out;
  const dvrdiff::Json t = dvrdiff::Json::parse(two.out);
  EXPECT_GT(t["channels"]["grey"]["mae"].get<double>(), 0.0);
  EXPECT_GT(t["differing_percent"].get<double>(), 0.0);
  const auto& t03 = t["alphas"][0];
  EXPECT_GT(t03["reached_both"].get<int>(), 0);
  ASSERT_FALSE(t03["nsd"].is_null());
  EXPECT_EQ(t03["nsd"]["count"], t03["reached_both"]);
  for (const char* c : {"R", "G", "B", "A", "grey"}) {
    if (t03["mean_corr"][c].is_null()) continue;
    EXPECT_GE(t03["mean_corr"][c]["min"].get<double>(), -1.0 - 1e-12) << c;
    EXPECT_LE(t03["mean_corr"][c]["max"].get<double>(), 1.0 + 1e-12) << c;
  }

  // The text table, across the two engines.
  const auto text = run_command(program + " levoy splatting --size 24");
  ASSERT_EQ(text.code, 0) << text.out;
  for (const char* line : {"A: levoy (engine raycast", "B: splatting (engine splat",
                           "Image level, 24 x 24 pixels", "MAE 255", "Data level (pairing",
                           "NSD min/max/mean", "Corr grey"})
    EXPECT_NE(text.out.find(line), std::string::npos) << line << "\n" << text.out;

  // Bad input: the library's error in one line, and its exit code (3: an input error, for
  // a name that is neither a preset nor a file).
  const auto bad = run_command(program + " levoy no-such-preset 2>&1");
  EXPECT_EQ(bad.code, 3) << bad.out;
  EXPECT_NE(bad.out.find("no-such-preset: no such spec file or preset"), std::string::npos)
      << bad.out;
}

}  // namespace
