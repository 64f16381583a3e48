// End to end: dvrdiff study list / show / run on the built-in studies, study files with
// errors, and every built-in study at reduced size against what the paper says of its
// figures (and what our notes say where the paper is silent).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pipeline/camera.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"
#include "io/png.hpp"
#include "render/render.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kCli = DVRDIFF_CLI_PATH;

// A fresh folder for one test (tests/support/temp_dir.hpp).
struct StudyDir : test::TempDir {
  explicit StudyDir(const std::string& name) : test::TempDir("dvrdiff-study-test", name) {}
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
    EXPECT_GT(s["comparisons"].get<int>() + s["maps"].get<int>(), 0);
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
  const auto r = run_command(kCli + " study run fig11 --scale 0.125 -o '" + d.path().string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* id : {"A", "B", "C", "D"}) {
    const fs::path spec = d.path() / "specs" / (std::string(id) + ".json");
    ASSERT_TRUE(fs::exists(spec)) << spec;
    // A resolved spec renders on its own, at the scaled size.
    const auto j = nlohmann::json::parse(read(spec));
    EXPECT_EQ(j["image"]["width"], 32);
    EXPECT_EQ(j["scene"]["volume"]["generator"], "ramp");
    EXPECT_EQ(run_command(kCli + " spec check '" + spec.string() + "'").code, 0);
  }
  EXPECT_EQ(nlohmann::json::parse(read(d.path() / "specs/B.json"))["pipeline_order"], "COLOR");
  for (const char* c : {"A-B", "C-D"}) {
    EXPECT_TRUE(fs::exists(d.path() / c / "report.html")) << c;
    const auto m = nlohmann::json::parse(read(d.path() / c / "metrics.json"));
    EXPECT_FALSE(m.empty());
  }
  const std::string tables = read(d.path() / "tables.txt");
  EXPECT_NE(tables.find("== A-B"), std::string::npos);
  EXPECT_NE(tables.find("== C-D"), std::string::npos);
  EXPECT_NE(tables.find("NSD a=0.95"), std::string::npos);
  const std::string index = read(d.path() / "index.html");
  EXPECT_NE(index.find("A-B/report.html"), std::string::npos);
  // The index shows each comparison's renderings, difference image and NSD maps, every
  // picture it names being in the folder; the tables link nothing ("wrote ..." is the
  // command's line, not the study's).
  std::size_t shown = 0;
  for (std::size_t at = index.find("src=\""); at != std::string::npos; at = index.find("src=\"", at + 1)) {
    const std::size_t end = index.find('"', at + 5);
    const std::string src = index.substr(at + 5, end - at - 5);
    EXPECT_TRUE(fs::exists(d.path() / src)) << src;
    ++shown;
  }
  for (const char* pic : {"A-B/A.png", "A-B/B.png", "A-B/diff_rgb_scaled.png", "A-B/nsd_0.95_rainbow.png"})
    EXPECT_NE(index.find(std::string("src=\"") + pic + "\""), std::string::npos) << pic;
  EXPECT_GE(shown, 10u);
  EXPECT_EQ(tables.find("wrote "), std::string::npos);
  // Binary surfaces at 127 and the RB transition 126..127 differ somewhere, and identical
  // inputs would not: the image tables carry a non-zero MAE for A - B.
  EXPECT_NE(tables.find("A - B"), std::string::npos);
}

TEST(Study, BadStudiesNameTheKeyAndExit2) {
  StudyDir d("bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d.path() / name) << text;
    return (d.path() / name).string();
  };
  const auto unknown = run_command(kCli + " study run nosuchstudy -o '" + d.path().string() + "/o' 2>&1");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("fig6"), std::string::npos) << unknown.out;
  const std::string f1 = write("s1.json", R"({"name": "s", "title": "t", "images": [{"id": "A"}, {"id": "B"}],
      "comparisons": [{"name": "x", "inputs": ["A", "Z"]}]})");
  const auto r1 = run_command(kCli + " study run '" + f1 + "' -o '" + d.path().string() + "/o1' 2>&1");
  EXPECT_EQ(r1.code, 2);
  EXPECT_NE(r1.out.find("comparisons[0].inputs"), std::string::npos) << r1.out;
  const std::string f2 = write("s2.json", R"({"name": "s", "title": "t",
      "images": [{"id": "A", "spec": {"reconstruction": {"sampling": {"step": -1}}}}, {"id": "B"}],
      "comparisons": [{"name": "x", "inputs": ["A", "B"]}]})");
  const auto r2 = run_command(kCli + " study run '" + f2 + "' -o '" + d.path().string() + "/o2' 2>&1");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("image A"), std::string::npos) << r2.out;
  EXPECT_NE(r2.out.find("step"), std::string::npos) << r2.out;
  const std::string f3 = write("s3.json", R"({"name": "s", "title": "t", "colour": 1,
      "images": [{"id": "A"}], "comparisons": []})");
  const auto r3 = run_command(kCli + " study run '" + f3 + "' -o '" + d.path().string() + "/o3' 2>&1");
  EXPECT_EQ(r3.code, 2);
  EXPECT_NE(r3.out.find("unknown key \"colour\""), std::string::npos) << r3.out;
}

// ---- The built-in studies at reduced size, against what the paper says in words ----------

const std::string kBrain = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
bool have_brain() { return fs::exists(kBrain); }

// Sanitizer builds run ten times slower: there the studies run at half the size again,
// and the head's splats (minutes under AddressSanitizer, whatever the image size) are left
// out. The studies with the most renderings (fig1, fig9, fig15, ray-vs-splat) run at kSmall.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kScale = 0.125, kSmall = 0.0625;
constexpr bool kSanitized = true;
#else
constexpr double kScale = 0.25, kSmall = 0.125;
constexpr bool kSanitized = false;
#endif

// Runs a built-in study at reduced size (only the given comparisons or map sets, when any).
void run_study(const std::string& name, const fs::path& out, const std::vector<std::string>& only = {},
               double scale = kScale) {
  std::ostringstream cmd;
  cmd << kCli << " study run " << name << " --scale " << scale << " -o '" << out.string() << "'";
  for (const auto& o : only) cmd << " --only " << o;
  const auto r = run_command(cmd.str() + " 2>&1");
  ASSERT_EQ(r.code, 0) << cmd.str() << "\n" << r.out;
}

nlohmann::json metrics_of(const fs::path& dir) { return nlohmann::json::parse(read(dir / "metrics.json")); }

// The pair `test - reference` of a comparison's metrics.json.
nlohmann::json pair_of(const nlohmann::json& m, const std::string& test, const std::string& reference) {
  for (const auto& p : m["pairs"])
    if (p["test"]["label"] == test && p["reference"]["label"] == reference) return p;
  ADD_FAILURE() << "no pair " << test << " - " << reference;
  return nlohmann::json::object();
}

nlohmann::json alpha_of(const nlohmann::json& pair, double alpha) {
  for (const auto& a : pair["data"]["alphas"])
    if (std::fabs(a["alpha"].get<double>() - alpha) < 1e-9) return a;
  ADD_FAILURE() << "no alpha " << alpha;
  return nlohmann::json::object();
}

struct Rgb8 {
  int r, g, b;
};
Rgb8 pixel(const io::PngImage& p, int x, int y) {
  const std::size_t i = 3 * (std::size_t(y) * p.width + x);
  return {p.rgb[i], p.rgb[i + 1], p.rgb[i + 2]};
}
int colour_distance(Rgb8 a, Rgb8 b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }
std::size_t distinct_colours(const io::PngImage& p) {
  std::set<int> colours;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const Rgb8 c = pixel(p, x, y);
      colours.insert((c.r << 16) | (c.g << 8) | c.b);
    }
  return colours.size();
}

// Fig. 6: "Image D, produced by Coherent Projection, appears as a homogeneous block because
// ... the volume cells are projected into four abutting square polygons" whose colours are
// homogeneous; E, with COLOR, shows "the blending of only two materials - either red or
// white".
TEST(Study, Fig6CoherentProjectionIsOneHomogeneousBlockAndLevoyBlendsTwoMaterials) {
  StudyDir d("fig6");
  run_study("fig6", d.path(), {"F-I"});
  const io::PngImage D = io::read_png(d.path() / "F-I" / "D.png");
  const int w = D.width, h = D.height;
  ASSERT_GE(w, 16);
  // Every vertex ray crosses one low and one high sample per cell, so every polygon vertex
  // gets the same front-back average: the four squares are one homogeneous block (to 8-bit
  // rounding), a blend of the two materials, neither white nor red.
  const Rgb8 c0 = pixel(D, w / 2, h / 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_LE(colour_distance(pixel(D, x, y), c0), 1) << "D at " << x << "," << y;
  EXPECT_GT(c0.r, c0.g + 10);
  EXPECT_GT(c0.g, 10);
  EXPECT_LE(distinct_colours(D), 4u);
  // E: every pixel a blend of white (1, 1, 1) and red (1, 0, 0) over black: G = B <= R.
  const io::PngImage E = io::read_png(d.path() / "F-I" / "E.png");
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgb8 c = pixel(E, x, y);
      ASSERT_LE(std::abs(c.g - c.b), 1) << "E at " << x << "," << y;
      ASSERT_GE(c.r + 1, c.g) << "E at " << x << "," << y;
    }
  EXPECT_GT(distinct_colours(E), 8u);  // not blocks: the blend varies across the image
}

// Fig. 11: "Binary classification (A) requires a uniform NS value for half of all the
// pixels in the image, where there is surface material."
TEST(Study, Fig11BinaryClassificationHasUniformNsOverTheMaterialHalf) {
  StudyDir d("fig11-ns");
  run_study("fig11", d.path(), {"A-B"});
  const auto pair = pair_of(metrics_of(d.path() / "A-B"), "A", "B");
  const auto a = alpha_of(pair, 0.75);
  const double pixels = pair["image"]["pixels"].get<double>();
  EXPECT_EQ(a["ns_test"]["min"], a["ns_test"]["max"]) << a.dump();
  EXPECT_GT(a["reached_test"].get<double>(), 0.4 * pixels);
  EXPECT_LT(a["reached_test"].get<double>(), 0.6 * pixels);
  // The region-boundary surface is not uniform there: B's NS varies.
  EXPECT_LT(a["ns_reference"]["min"], a["ns_reference"]["max"]) << a.dump();
}

// Fig. 9: the perspective view changes the image of algorithm A.
TEST(Study, Fig9PerspectiveDiffersFromParallel) {
  StudyDir d("fig9");
  run_study("fig9", d.path(), {}, kSmall);
  const auto ap = pair_of(metrics_of(d.path() / "A-P"), "A", "P");
  EXPECT_GT(ap["image"]["channels"]["grey"]["mae255"].get<double>(), 1.0) << ap["image"].dump();
  EXPECT_GT(ap["image"]["differing_percent"].get<double>(), 50.0);
  const auto fi = metrics_of(d.path() / "F-I");
  for (const char* id : {"B", "C", "E"})
    EXPECT_GT(pair_of(fi, id, "A")["image"]["channels"]["grey"]["mae255"].get<double>(), 0.0) << id;
  // E (one sample per voxel, DISC) stays the farthest from A, as in Fig. 6.
  EXPECT_GT(pair_of(fi, "E", "A")["image"]["channels"]["grey"]["mae255"].get<double>(),
            pair_of(fi, "C", "A")["image"]["channels"]["grey"]["mae255"].get<double>());
}

// Fig. 10: coherent projection in an oblique view "shows more material content because
// each volume cell is projected into more than one polygon": no longer four squares, and
// unlike cell-face ray casting of the same intervals, since it interpolates the vertex
// values linearly across each polygon. On a Ramp linear in space that interpolation is
// exact, and the two agree within the tolerance of tests/splat/ray_comparison_test.cpp.
TEST(Study, Fig10ObliqueCoherentProjectionAgainstCellFaceRayCasting) {
  StudyDir d("fig10");
  run_study("fig10", d.path());
  const auto ramp = pair_of(metrics_of(d.path() / "ramp-D-CF"), "ramp-D", "ramp-CF");
  for (const char* c : {"R", "G", "B", "A"})
    EXPECT_LT(ramp["image"]["channels"][c]["max_abs"].get<double>(), 1e-6) << c;
  for (const double alpha : {0.3, 0.5}) {
    const auto a = alpha_of(ramp, alpha);
    EXPECT_GT(a["reached_both"].get<double>(), 0) << alpha;
    EXPECT_EQ(a["nsd"]["min"], 0) << alpha;
    EXPECT_EQ(a["nsd"]["max"], 0) << alpha;
  }
  EXPECT_GT(ramp["image"]["nonblack_percent"].get<double>(), 30.0);
  // The checkerboard: same intervals (NSD within one sample), different values inside them.
  const auto ck = pair_of(metrics_of(d.path() / "D-CF"), "D", "CF");
  EXPECT_GT(ck["image"]["channels"]["A"]["mae255"].get<double>(), 1.0);
  EXPECT_EQ(ck["data"]["pairing"], "index");
  const io::PngImage D = io::read_png(d.path() / "A-D" / "D.png");
  EXPECT_GT(distinct_colours(D), 50u);
  const auto ad = pair_of(metrics_of(d.path() / "A-D"), "A", "D");
  EXPECT_GT(ad["image"]["channels"]["grey"]["mae255"].get<double>(), 0.5);
}

// Fig. 12 A: "the gradient magnitude will always be zero because data values alternate ...
// Figure 12A shows the rendering of ambient colors only." Every sample of A inside the
// volume's interior cells (the only place the clamped CENTDIFF is zero; the study's notes)
// must equal the ambient-only rendering A0's, sample for sample, while INTERDIFF's (B) do
// not, and A is lit in the cells touching the volume's faces.
TEST(Study, Fig12CentralDifferencesLeaveAmbientLightOnlyInside) {
  StudyDir d("fig12");
  run_study("fig12", d.path(), {"A-B", "A-A0"});
  RenderOptions o;
  o.records = true;
  const Spec a = load_spec((d.path() / "specs/A.json").string());
  const Spec a0 = load_spec((d.path() / "specs/A0.json").string());
  const Spec b = load_spec((d.path() / "specs/B.json").string());
  const Frame fa = render(a, o), fa0 = render(a0, o), fb = render(b, o);
  const Volume v = data::make_volume(a.scene.volume);
  const Box box = grid_box(v);
  const Camera camera(a.view, box, a.image.width, a.image.height);
  std::size_t inside = 0;
  double worst_a = 0, worst_b = 0, boundary_a = 0;
  for (int y = 0; y < a.image.height; ++y)
    for (int x = 0; x < a.image.width; ++x) {
      const Ray r = camera.ray(x + 0.5, y + 0.5);
      const auto ra = fa.records->pixel(x, y), ra0 = fa0.records->pixel(x, y), rb = fb.records->pixel(x, y);
      ASSERT_EQ(ra.size(), ra0.size());
      for (std::size_t q = 0; q < ra.size(); ++q) {
        const double t = 0.5 * (ra[q].t0 + ra[q].t1);
        bool interior = true;
        for (int k = 0; k < 3; ++k) {
          const double p = r.origin[k] + t * r.direction[k];
          interior = interior && p > box.lo[k] + 1 && p < box.hi[k] - 1;
        }
        const double da = std::max({std::fabs(ra[q].r - ra0[q].r), std::fabs(ra[q].g - ra0[q].g),
                                    std::fabs(ra[q].b - ra0[q].b), std::fabs(ra[q].alpha - ra0[q].alpha)});
        if (interior) {
          ++inside;
          worst_a = std::max(worst_a, da);
          if (q < rb.size())
            worst_b = std::max({worst_b, double(std::fabs(rb[q].g - ra0[q].g)), double(std::fabs(rb[q].alpha - ra0[q].alpha))});
        } else {
          boundary_a = std::max(boundary_a, da);
        }
      }
    }
  EXPECT_GT(inside, std::size_t(a.image.width * a.image.height));
  EXPECT_LT(worst_a, 1e-6) << "CENTDIFF's interior samples are more than ambient-lit";
  EXPECT_GT(worst_b, 1e-3) << "INTERDIFF's interior samples should not be ambient only";
  EXPECT_GT(boundary_a, 1e-3) << "the clamped CENTDIFF lights the boundary cells";
  // The study's own tables: |A - B| is not zero, and the Corr at 0.1 is defined.
  const auto ab = pair_of(metrics_of(d.path() / "A-B"), "A", "B");
  EXPECT_GT(ab["image"]["channels"]["G"]["mae255"].get<double>(), 0.5);
  EXPECT_GT(alpha_of(ab, 0.1)["corr"]["G"]["count"].get<double>(), 0);
}

// Fig. 15: a binary surface's opacity does not depend on the gradient, so the derivative
// filters change only its shading (A, B: alpha identical, colour not); a region boundary
// surface's opacity is scaled by the gradient magnitude, so there they change it (C, D).
TEST(Study, Fig15FiltersChangeOnlyShadingUnderBinaryClassification) {
  StudyDir d("fig15");
  run_study("fig15", d.path(), {}, kSmall);
  const std::pair<const char*, std::pair<const char*, const char*>> cases[] = {
      {"A", {"BIN-2", "BIN-c"}}, {"B", {"BIN-4", "BIN-c"}}, {"C", {"RB-2", "RB-c"}}, {"D", {"RB-4", "RB-c"}}};
  for (const auto& [name, ids] : cases) {
    const auto p = pair_of(metrics_of(d.path() / name), ids.first, ids.second);
    const double alpha_diff = p["image"]["channels"]["A"]["max_abs"].get<double>();
    EXPECT_GT(p["image"]["channels"]["grey"]["mae255"].get<double>(), 0.05) << name;
    if (name[0] == 'A' || name[0] == 'B')
      EXPECT_EQ(alpha_diff, 0.0) << name;
    else
      EXPECT_GT(alpha_diff, 1e-3) << name;
  }
}

// Fig. 5: NS at a higher threshold counts at least the samples of a lower one, pixel by
// pixel, and no pixel reaches a higher threshold without reaching the lower ones.
void expect_ns_monotone(const fs::path& dir, const std::string& id) {
  const io::ExrImage e = io::read_exr(dir / "ns.exr");
  const double alphas[] = {0.1, 0.15, 0.2, 0.3};
  const char* names[] = {"0.1", "0.15", "0.2", "0.3"};
  std::vector<const std::vector<float>*> maps;
  for (const char* a : names) {
    const auto* c = e.image.find_channel("NS_" + id + "_" + a);
    ASSERT_NE(c, nullptr) << id << " " << a;
    maps.push_back(&c->values);
  }
  std::size_t reached_last = 0;
  for (std::size_t p = 0; p < maps[0]->size(); ++p) {
    for (std::size_t k = 1; k < maps.size(); ++k) {
      const float lo = (*maps[k - 1])[p], hi = (*maps[k])[p];
      if (std::isnan(hi)) continue;
      ASSERT_FALSE(std::isnan(lo)) << id << " pixel " << p << " reaches " << alphas[k] << " but not " << alphas[k - 1];
      ASSERT_LE(lo, hi) << id << " pixel " << p << " alpha " << alphas[k];
    }
    reached_last += !std::isnan((*maps.back())[p]);
  }
  EXPECT_GT(reached_last, maps[0]->size() / 20) << id;  // the maps are not empty
  const auto j = nlohmann::json::parse(read(dir / "maps.json"));
  const auto& per = j["images"][0]["alphas"];
  ASSERT_EQ(per.size(), 4u);
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_LE(per[k]["reached"].get<double>(), per[k - 1]["reached"].get<double>());
    EXPECT_GE(per[k]["ns"]["mean"].get<double>(), per[k - 1]["ns"]["mean"].get<double>() - 1e-9);
  }
}

TEST(Study, Fig5NsIsMonotoneInTheThreshold) {
  StudyDir d("fig5");
  run_study("fig5", d.path(), {"marschner-lobb"});
  expect_ns_monotone(d.path() / "marschner-lobb", "ml");
  EXPECT_TRUE(fs::exists(d.path() / "marschner-lobb" / "ns_ml_0.15_rainbow.png"));
  EXPECT_NE(read(d.path() / "tables.txt").find("== marschner-lobb"), std::string::npos);
  // The index shows the map set's rendering and its NS maps, each picture on disk.
  const std::string index = read(d.path() / "index.html");
  for (const char* pic : {"marschner-lobb/ml.png", "marschner-lobb/ns_ml_0.15_rainbow.png"})
    EXPECT_NE(index.find(std::string("src=\"") + pic + "\""), std::string::npos) << pic;
  for (std::size_t at = index.find("src=\""); at != std::string::npos; at = index.find("src=\"", at + 1)) {
    const std::size_t end = index.find('"', at + 5);
    EXPECT_TRUE(fs::exists(d.path() / index.substr(at + 5, end - at - 5))) << index.substr(at + 5, end - at - 5);
  }
  if (!have_brain()) GTEST_SKIP() << kBrain << " is absent (Debian's libvolpack1-dev): the MRI head was not checked";
  run_study("fig5", d.path() / "head", {"brainsmall"});
  expect_ns_monotone(d.path() / "head" / "brainsmall", "head");
}

// Fig. 1: every variant differs from A on every volume, and the checkerboard shows the
// differences more clearly than the smooth Marschner-Lobb data ([KWP] Sec. 7.1: "Our test
// data more clearly indicates differences amongst the variations"): Levoy's E, the variant
// farthest from A, moves the pixels that show the volume further on the checkerboard
// (measured at full size: 16.9 against 11.2 on the 0-255 scale; docs/reproduction.md).
TEST(Study, Fig1CheckerboardShowsTheVariantsMoreClearly) {
  // The head's row is left out to keep the suite short: the head is rendered by the fig5
  // and ray-vs-splat tests, and fig1 runs it at full size (docs/reproduction.md).
  StudyDir d("fig1");
  const std::vector<std::string> rows = {"ck", "ml"};
  run_study("fig1", d.path(), rows, kSmall);
  std::map<std::string, double> levoy;
  for (const auto& row : rows) {
    const auto m = metrics_of(d.path() / row);
    for (const char* v : {"B", "C", "D", "E"}) {
      const auto grey = pair_of(m, row + "-" + v, row + "-A")["image"]["channels"]["grey"];
      EXPECT_GT(grey["mae255"].get<double>(), 0.0) << row << " " << v;
      if (v[0] == 'E') levoy[row] = grey["mae_nonblack255"].get<double>();
    }
  }
  EXPECT_GT(levoy["ck"], levoy["ml"]);
}

// Ray against splat: coherent projection and cell-face ray casting have the same
// intervals, so on the checkerboard and the Ramp they agree to rounding and need the same
// number of samples; Gaussian splatting does not share them, and differs.
TEST(Study, RayVsSplatCoherentProjectionMatchesCellFaceRayCasting) {
  StudyDir d("ray-vs-splat");
  std::vector<std::string> only = {"ck-CF", "ramp-CF"};
  const bool head = have_brain() && !kSanitized;
  if (head) only.push_back("br-CF");
  run_study("ray-vs-splat", d.path(), only, kSmall);
  for (const std::string v : {"ck", "ramp"}) {
    const auto m = metrics_of(d.path() / (v + "-CF"));
    const auto cp = pair_of(m, v + "-CP", v + "-CF");
    for (const char* c : {"R", "G", "B", "A"})
      EXPECT_LT(cp["image"]["channels"][c]["max_abs"].get<double>(), 1e-5) << v << " " << c;
    for (const double alpha : {0.3, 0.5}) {
      const auto a = alpha_of(cp, alpha);
      if (a["reached_both"].get<double>() == 0) continue;
      EXPECT_EQ(a["nsd"]["min"], 0) << v << " " << alpha;
      EXPECT_EQ(a["nsd"]["max"], 0) << v << " " << alpha;
    }
    const auto gs = pair_of(m, v + "-GS", v + "-CF");
    EXPECT_GT(gs["image"]["channels"]["grey"]["mae255"].get<double>(), 0.1) << v;
    EXPECT_FALSE(gs["data"].is_null()) << v;
  }
  if (kSanitized) return;  // the head's splats: Release only (see kSanitized)
  if (!head) GTEST_SKIP() << kBrain << " is absent: the MRI head was not run";
  // Real data is not linear inside the cells: close (the projection's linear interpolation
  // of the face values against the trilinear field), not equal.
  const auto br = pair_of(metrics_of(d.path() / "br-CF"), "br-CP", "br-CF");
  EXPECT_GT(br["image"]["channels"]["A"]["mae255"].get<double>(), 0.0);
  EXPECT_LT(br["image"]["channels"]["A"]["mae255"].get<double>(), 5.0);
}

// A study whose volume file is missing stops before rendering, with an input error (exit 3)
// naming the file.
TEST(Study, MissingVolumeFileIsAnInputErrorNamingTheFile) {
  StudyDir d("missing");
  const fs::path f = d.path() / "s.json";
  std::ofstream(f) << R"({"name": "s", "title": "t",
      "images": [{"id": "A", "spec": {"scene": {"volume": {"file": "/nonexistent/brainsmall.den"}}}},
                 {"id": "B"}],
      "comparisons": [{"name": "x", "inputs": ["A", "B"]}]})";
  const auto r = run_command(kCli + " study run '" + f.string() + "' -o '" + (d.path() / "o").string() + "' 2>&1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/brainsmall.den"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("image A"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.path() / "o" / "x"));
  // --only around it: the comparison that does not need the file runs.
  std::ofstream(f) << R"({"name": "s", "title": "t",
      "images": [{"id": "A", "spec": {"scene": {"volume": {"file": "/nonexistent/brainsmall.den"}}}},
                 {"id": "B"}, {"id": "C"}],
      "comparisons": [{"name": "x", "inputs": ["A", "B"]}, {"name": "y", "inputs": ["B", "C"]}]})";
  const auto r2 = run_command(kCli + " study run '" + f.string() + "' --scale 0.125 --only y -o '" +
                              (d.path() / "o2").string() + "' 2>&1");
  EXPECT_EQ(r2.code, 0) << r2.out;
  EXPECT_TRUE(fs::exists(d.path() / "o2" / "y" / "metrics.json"));
}

// The maps of a study file are validated like its comparisons, errors naming the key.
TEST(Study, BadMapsNameTheKeyAndExit2) {
  StudyDir d("badmaps");
  auto run = [&](const std::string& maps) {
    std::ofstream(d.path() / "s.json") << R"({"name": "s", "title": "t", "images": [{"id": "A"}, {"id": "B"}],
        "maps": )" + maps + "}";
    return run_command(kCli + " study run '" + (d.path() / "s.json").string() + "' -o '" + (d.path() / "o").string() + "' 2>&1");
  };
  const auto r1 = run(R"([{"name": "m", "images": ["Z"], "alphas": [0.1]}])");
  EXPECT_EQ(r1.code, 2);
  EXPECT_NE(r1.out.find("maps[0].images"), std::string::npos) << r1.out;
  const auto r2 = run(R"([{"name": "m", "images": ["A"], "alphas": [0.1, 1.5]}])");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("maps[0].alphas"), std::string::npos) << r2.out;
  const auto r3 = run(R"([{"name": "m", "images": ["A"], "alpha": [0.1]}])");
  EXPECT_EQ(r3.code, 2);
  // The same message as a spec's unknown key: the closest key suggested, the valid ones listed.
  EXPECT_NE(r3.out.find("maps[0]: unknown key \"alpha\"; did you mean \"alphas\"? expected one of alphas, images, name, title"),
            std::string::npos) << r3.out;
  const auto r5 = run(R"([{"name": "a/b", "images": ["A"], "alphas": [0.1]}])");
  EXPECT_EQ(r5.code, 2);
  EXPECT_NE(r5.out.find("maps[0].name"), std::string::npos) << r5.out;
  // NS needs the records of single rays: a supersampled image is refused, naming the key.
  std::ofstream(d.path() / "ss.json") << R"({"name": "s", "title": "t",
      "images": [{"id": "A", "spec": {"image": {"width": 16, "height": 16, "supersampling": 2}}}],
      "maps": [{"name": "m", "images": ["A"], "alphas": [0.5]}]})";
  const auto r6 = run_command(kCli + " study run '" + (d.path() / "ss.json").string() + "' -o '" +
                              (d.path() / "o6").string() + "' 2>&1");
  EXPECT_EQ(r6.code, 2);
  EXPECT_NE(r6.out.find("image.supersampling"), std::string::npos) << r6.out;
  const auto r4 = run(R"([])");
  EXPECT_EQ(r4.code, 2);
  EXPECT_NE(r4.out.find("at least one comparison, map set or explanation"), std::string::npos) << r4.out;
}

// A comparison's Corr reading is checked when the study is read: exit 2 naming the key and
// what it takes, and nothing written.
TEST(Study, ABadCorrReadingNamesTheComparison) {
  StudyDir d("badcorr");
  std::ofstream(d.path() / "s.json") << R"({"name": "s", "title": "t", "images": [{"id": "A"}, {"id": "B"}],
      "comparisons": [{"name": "A-B", "inputs": ["A", "B"], "corr": "form=spearman"}]})";
  const auto r = run_command(kCli + " study run '" + (d.path() / "s.json").string() + "' -o '" + (d.path() / "o").string() +
                             "' 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("comparisons[0].corr: \"form=spearman\" (expected form=pearson or cosine)"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(d.path() / "o"));
}

// A study's explanations: checked when the file is read (errors name the key, exit 2), and a
// run writes each into its folder as `explain -o` does, with the text in tables.txt and the
// path from A to B on the index.
TEST(Study, ExplanationsAreCheckedAndWrittenLikeExplainsOwn) {
  StudyDir d("explanations");
  auto write = [&](const std::string& explanations) {
    std::ofstream(d.path() / "s.json") << R"({"name": "s", "title": "t",
        "base": {"image": {"width": 16, "height": 16}, "scene": {"volume": {"n": 9, "d": 2}}},
        "images": [{"id": "A", "spec": {"algorithm": {"preset": "levoy"}}},
                   {"id": "B", "spec": {"algorithm": {"preset": "levoy"}, "color_lighting": {"integration": "INTEG"}}}],
        "explanations": )" + explanations + "}";
  };
  auto run = [&](const std::string& out) {
    return run_command(kCli + " study run '" + (d.path() / "s.json").string() + "' -o '" + (d.path() / out).string() + "' 2>&1");
  };
  write(R"([{"name": "e", "inputs": ["A"]}])");
  auto r = run("o1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("explanations[0].inputs: two images"), std::string::npos) << r.out;
  write(R"([{"name": "e", "inputs": ["A", "B"], "metrics": ["grey.median"]}])");
  r = run("o2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("explanations[0].metrics[0]"), std::string::npos) << r.out;
  write(R"([{"name": "e", "inputs": ["A", "B"], "budget": 2}])");
  r = run("o3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("explanations[0].budget: 2 (expected an integer in [4, 65536])"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.path() / "o1") || fs::exists(d.path() / "o2") || fs::exists(d.path() / "o3"));
  // DISC -> INTEG, the only difference: one group, carrying all of it.
  write(R"([{"name": "e", "inputs": ["A", "B"], "metrics": ["grey.mae"]}])");
  r = run("ok");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"e/explain.json", "e/explain.txt", "e/explain.html", "e/A.png", "e/B.png"})
    EXPECT_TRUE(fs::exists(d.path() / "ok" / f)) << f;
  const auto j = nlohmann::json::parse(read(d.path() / "ok" / "e" / "explain.json"));
  EXPECT_EQ(j["a"], "A");
  EXPECT_EQ(j["metrics"]["grey.mae"]["carry_90"], nlohmann::json::array({1}));
  const std::string tables = read(d.path() / "ok" / "tables.txt");
  EXPECT_NE(tables.find("== e\nexplain A B: "), std::string::npos) << tables;
  EXPECT_NE(tables.find("carried to 90 % by group 1 (color_lighting.integration"), std::string::npos) << tables;
  const std::string index = read(d.path() / "ok" / "index.html");
  EXPECT_NE(index.find("src=\"e/A.png\""), std::string::npos);
  EXPECT_NE(index.find("src=\"e/B.png\""), std::string::npos);
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// --fit-tf fits every rendering's classification to its volume before the specs are written:
// on a checkerboard of values 0 .. 100, the default transfer function's 0 .. 255 maps onto it
// (its last point to 100), in DIR/specs and in the spec each comparison rendered and stored.
TEST(Study, FitTfWritesTheFittedSpecs) {
  StudyDir d("fit");
  const fs::path f = d.path() / "s.json";
  std::ofstream(f) << R"({"name": "s", "title": "t",
      "base": {"scene": {"volume": {"generator": "checkerboard", "n": 3, "d": 1, "rule": "block_parity",
                                    "low": 0, "high": 100}},
               "image": {"width": 16, "height": 16}},
      "images": [{"id": "A"}, {"id": "B", "spec": {"reconstruction": {"sampling": {"pattern": "CF"}}}}],
      "comparisons": [{"name": "x", "inputs": ["A", "B"]}]})";
  auto last_point = [](const std::string& spec) {
    return nlohmann::json::parse(spec)["classification"]["opacity"][1][0].get<double>();
  };
  const auto plain = run_command(kCli + " study run '" + f.string() + "' -o '" + (d.path() / "o1").string() + "' 2>&1");
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_DOUBLE_EQ(last_point(read(d.path() / "o1/specs/A.json")), 255.0);
  const auto fit = run_command(kCli + " study run '" + f.string() + "' --fit-tf range -o '" +
                               (d.path() / "o2").string() + "' 2>&1");
  ASSERT_EQ(fit.code, 0) << fit.out;
  EXPECT_NE(fit.out.find("dvrdiff study run: image A: classification values 0 .. 255 mapped onto 0 .. 100"),
            std::string::npos)
      << fit.out;
  for (const char* id : {"A", "B"}) {
    EXPECT_DOUBLE_EQ(last_point(read(d.path() / "o2/specs" / (std::string(id) + ".json"))), 100.0) << id;
    EXPECT_DOUBLE_EQ(last_point(io::inspect_image_file(d.path() / "o2/x" / (std::string(id) + ".png")).spec_json), 100.0)
        << "the comparison rendered the fitted spec of " << id;
  }
  const auto bad = run_command(kCli + " study run '" + f.string() + "' --fit-tf median -o '" +
                               (d.path() / "o3").string() + "' 2>&1");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_FALSE(fs::exists(d.path() / "o3"));
  // --report names its forms; the default writes one file per comparison, folder its rays/.
  const auto bad_form = run_command(kCli + " study run '" + f.string() + "' --report zip -o '" +
                                    (d.path() / "o4").string() + "' 2>&1");
  EXPECT_EQ(bad_form.code, 2) << bad_form.out;
  EXPECT_NE(bad_form.out.find("--report"), std::string::npos) << bad_form.out;
  EXPECT_FALSE(fs::exists(d.path() / "o4"));
  EXPECT_FALSE(fs::exists(d.path() / "o1/x/rays"));
  const auto folder = run_command(kCli + " study run '" + f.string() + "' --report folder -o '" +
                                  (d.path() / "o5").string() + "' 2>&1");
  ASSERT_EQ(folder.code, 0) << folder.out;
  EXPECT_TRUE(fs::exists(d.path() / "o5/x/rays/band-0000.js"));
}

}  // namespace
}  // namespace dvrdiff
