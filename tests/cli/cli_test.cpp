// End-to-end tests of the dvrdiff command: exit codes, messages, files written.
#include <gtest/gtest.h>

#include <iterator>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "data/nrrd.hpp"
#include "io/exr.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using Result = dvrdiff::test::CommandResult;

// dvrdiff with `args`; stdout and stderr together.
Result run(const std::string& args) {
  return dvrdiff::test::run_command(std::string(DVRDIFF_CLI_PATH) + " " + args + " 2>&1");
}

dvrdiff::FileParams file_params(const std::string& path) {
  dvrdiff::FileParams p;
  p.path = path;
  return p;
}

class Cli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  dvrdiff::test::TempDir temp_{"dvrdiff-cli-test"};  // tests/support/temp_dir.hpp
  fs::path dir_ = temp_.path();
};

TEST_F(Cli, VersionAndHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, "dvrdiff 0.1.0\n");
  const Result h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("Exit codes:"), std::string::npos);
  EXPECT_NE(h.out.find("info"), std::string::npos);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST_F(Cli, DataWritesAVolumeThatReadsBack) {
  const std::string f = path("cb.nrrd");
  const Result r = run("data checkerboard --n 4 --d 2 --low 10 --high 200 -o " + f);
  ASSERT_EQ(r.code, 0) << r.out;
  const dvrdiff::Volume v = dvrdiff::data::read_nrrd(file_params(f));
  ASSERT_EQ(v.dims()[0], 4);
  // (1,2,3): floor(1/2)+floor(2/2)+floor(3/2) = 0+1+1 = 2, even -> H.
  EXPECT_EQ(v.at(1, 2, 3), 200.0f);
  // (2,0,0): 1 -> odd -> L.
  EXPECT_EQ(v.at(2, 0, 0), 10.0f);
  const Result info = run("info " + f);
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("dims 4x4x4"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("range: 10 .. 200"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("distinct values: 2 (10 x32, 200 x32)"), std::string::npos) << info.out;
}

TEST_F(Cli, EachGeneratorRuns) {
  EXPECT_EQ(run("data ramp --n 5 --axis xyz -o " + path("r.nrrd")).code, 0);
  EXPECT_EQ(run("data marschner-lobb --n 9 -o " + path("ml.nrrd")).code, 0);
  EXPECT_EQ(run("data vfcheckerboard --encoding gzip -o " + path("vf.nrrd")).code, 0);
  const dvrdiff::Volume vf = dvrdiff::data::read_nrrd(file_params(path("vf.nrrd")));
  EXPECT_EQ(vf.dims()[0], 27);
  EXPECT_EQ(vf.dims()[2], 9);
}

TEST_F(Cli, BadGeneratorParameterIsASpecError) {
  const Result r = run("data ramp --n 1 -o " + path("r.nrrd"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("dvrdiff data ramp: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scene.volume.n: 1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("r.nrrd")));
}

TEST_F(Cli, UnwritableOutputLeavesNothing) {
  std::ofstream(path("file")) << "a regular file";
  const Result r = run("data checkerboard -o " + path("file/dir/cb.nrrd"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(r.out, "dvrdiff data checkerboard: " + path("file/dir/cb.nrrd") + ": cannot create its folder " +
                       path("file/dir") + ": Not a directory\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// Missing folders above an output are created, by render and data as by compare -o; only
// once the frame is made, so a render that fails creates none.
TEST_F(Cli, MissingOutputFoldersAreCreated) {
  const std::string small = " --set image.width=8 --set image.height=8";
  EXPECT_EQ(run("render levoy --set image.width=-3 -o " + path("a/b/x.exr")).code, 2);
  EXPECT_FALSE(fs::exists(path("a")));
  const Result r = run("render levoy" + small + " -o " + path("a/b/x.exr") + " --png " + path("p/x.png") +
                       " --records " + path("a/r/records.exr"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(path("a/b/x.exr")));
  EXPECT_TRUE(fs::is_regular_file(path("p/x.png")));
  EXPECT_TRUE(fs::is_regular_file(path("a/r/records.exr")));
  EXPECT_EQ(run("data ramp -o " + path("v/w/ramp.nrrd")).code, 0);
  EXPECT_TRUE(fs::is_regular_file(path("v/w/ramp.nrrd")));
  EXPECT_EQ(run("compare levoy splatting" + small + " -o " + path("c/d/cmp")).code, 0);
  EXPECT_TRUE(fs::is_directory(path("c/d/cmp")));
}

TEST_F(Cli, MissingInputIsAnInputError) {
  const Result r = run("info " + path("nothing.nrrd"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(path("nothing.nrrd")), std::string::npos) << r.out;
}

TEST_F(Cli, SpecShowPrintsTheResolvedSpecThatParsesBack) {
  const Result r = run("spec show voltx --set image.width=64");
  ASSERT_EQ(r.code, 0) << r.out;
  dvrdiff::Spec expected = dvrdiff::preset_spec("voltx");
  expected.image.width = 64;
  EXPECT_EQ(dvrdiff::spec_from_json(dvrdiff::Json::parse(r.out)), expected);
}

// An image dvrdiff rendered carries its spec: spec show and spec check read it from the EXR
// and the PNG (what `info` shows), with --set on top; an image without one is exit 3.
TEST_F(Cli, SpecShowReadsTheSpecOfARenderedImage) {
  const Result r = run("render voltx --set image.width=20 --set image.height=16 -o " + path("v.exr") + " --png " +
                       path("v.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  dvrdiff::Spec expected = dvrdiff::preset_spec("voltx");
  expected.image.width = 20;
  expected.image.height = 16;
  for (const char* f : {"v.exr", "v.png"}) {
    const Result shown = run(std::string("spec show ") + path(f));
    ASSERT_EQ(shown.code, 0) << shown.out;
    EXPECT_EQ(dvrdiff::spec_from_json(dvrdiff::Json::parse(shown.out)), expected) << f;
  }
  const Result wider = run("spec show " + path("v.exr") + " --set image.width=64");
  ASSERT_EQ(wider.code, 0) << wider.out;
  EXPECT_EQ(dvrdiff::spec_from_json(dvrdiff::Json::parse(wider.out)).image.width, 64);
  EXPECT_EQ(run("spec check " + path("v.png")).code, 0);
  const Result bad = run("spec check " + path("v.exr") + " --set image.width=-1");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("image.width"), std::string::npos) << bad.out;
  ASSERT_EQ(run("compare " + path("v.exr") + " " + path("v.exr") + " -o " + path("cmp")).code, 0);
  const Result none = run("spec show " + path("cmp/metrics.exr"));
  EXPECT_EQ(none.code, 3) << none.out;
  EXPECT_NE(none.out.find("without an embedded spec"), std::string::npos) << none.out;
}

TEST_F(Cli, SpecCheckReportsErrorsWithKeyPaths) {
  const std::string good = path("good.json");
  const std::string bad = path("bad.json");
  std::ofstream(good) << R"({"algorithm": {"preset": "splatting"}})";
  std::ofstream(bad) << R"({"algorithm": {"preset": "splatting"}, "color_lighting": {"equaton": "AS"}})";
  const Result ok = run("spec check " + good);
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(ok.out, good + ": valid (preset splatting, engine splat)\n");
  const Result ko = run("spec check " + bad);
  EXPECT_EQ(ko.code, 2);
  EXPECT_EQ(ko.out, "dvrdiff spec check: " + bad +
                        ": color_lighting: unknown key \"equaton\"; did you mean \"equation\"? "
                        "expected one of composite_color, direction, equation, integration, "
                        "lighting, opacity_correction, opacity_precision\n");
}

TEST_F(Cli, PresetsListsEveryPresetInBothTables) {
  const Result r = run("presets");
  ASSERT_EQ(r.code, 0);
  for (const auto& info : dvrdiff::preset_infos()) EXPECT_NE(r.out.find(info.name), std::string::npos);
  EXPECT_NE(r.out.find("Table 3"), std::string::npos);
  EXPECT_NE(r.out.find("Table 4"), std::string::npos);
  const Result j = run("presets --format json");
  ASSERT_EQ(j.code, 0);
  const auto json = dvrdiff::Json::parse(j.out);
  EXPECT_EQ(json.size(), dvrdiff::preset_infos().size());
}

}  // namespace

namespace {

TEST_F(Cli, RenderWritesImagePngAndRecords) {
  const std::string exr = path("l.exr"), png = path("l.png"), rec = path("r.exr");
  const Result r = run("render levoy --set image.width=32 --set image.height=16 -o " + exr +
                       " --png " + png + " --records " + rec + " --stats --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto stats = dvrdiff::Json::parse(r.out);
  EXPECT_EQ(stats["rays"], 32 * 16);
  EXPECT_GT(stats["render_ms"].get<double>(), 0.0);
  EXPECT_EQ(stats["gradient_evaluations"], 0);  // levoy's gradients are at grid points
  EXPECT_TRUE(fs::exists(exr) && fs::exists(png) && fs::exists(rec));
  const Result info = run("info " + rec);
  EXPECT_NE(info.out.find("size: 32 x 16"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("\"preset\": \"levoy\""), std::string::npos) << info.out;
}

// Started by mpirun or srun as one of several processes, a command that does not run
// distributed refuses to run N copies of itself (exit 2, naming the variable); one process
// runs. (render, study run and study accuracy do run distributed: tests/mpi.)
TEST_F(Cli, SeveralProcessesOfAParallelLaunchAreRefused) {
  const std::string plan = " " + std::string(DVRDIFF_CLI_PATH) + " plan levoy 2>&1";
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    const Result r = dvrdiff::test::run_command(std::string("env ") + variable + "=4" + plan);
    EXPECT_EQ(r.code, 2) << variable << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("started as one of 4 processes (") + variable +
                         "=4), but plan does not run distributed (render, study run and study accuracy do, in a "
                         "build with MPI)"),
              std::string::npos)
        << r.out;
  }
  const Result one = dvrdiff::test::run_command("env OMPI_COMM_WORLD_SIZE=1 PMI_SIZE=1" + plan);
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_NE(one.out.find("engine: raycast"), std::string::npos) << one.out;
}

// --brick-termination takes one of its two modes; anything else is a usage error that
// names the flag and writes nothing (what the modes do: tests/mpi/render_ranks.sh).
TEST_F(Cli, BrickTerminationTakesItsModes) {
  const Result bad = run("render levoy --set image.width=8 --set image.height=8 --brick-termination sideways -o " +
                         path("b.exr"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--brick-termination: sideways not in {independent,across}"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(path("b.exr")));
}

TEST_F(Cli, RadixIsAtLeastTwo) {
  const Result bad = run("render levoy --set image.width=8 --set image.height=8 --radix 1 -o " + path("r.exr"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--radix"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(path("r.exr")));
}

TEST_F(Cli, RenderSplatting) {
  // The stats on stdout; stderr has the preset's warning (its AS colour above its opacity).
  const std::string args = "render splatting --set image.width=16 --set image.height=16 -o " + path("sp.exr");
  const Result r = dvrdiff::test::run_command(std::string(DVRDIFF_CLI_PATH) + " " + args + " --stats 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto stats = dvrdiff::Json::parse(r.out);
  EXPECT_GT(stats["intervals_composited"].get<int>(), 0);
  // The per-pixel loop in SIMD lanes: the widest this CPU runs, or as many as asked for,
  // the same image either way.
  EXPECT_EQ(stats["kernel"].get<std::string>().rfind("every_splat/parallel/integ_power/as/over_float32/lanes", 0), 0u)
      << stats["kernel"];
  const std::string one = "render splatting --set image.width=16 --set image.height=16 --simd-lanes 1 -o " + path("sp1.exr");
  const Result r1 = dvrdiff::test::run_command(std::string(DVRDIFF_CLI_PATH) + " " + one + " --stats 2>/dev/null");
  ASSERT_EQ(r1.code, 0) << r1.out;
  EXPECT_EQ(dvrdiff::Json::parse(r1.out)["kernel"], "every_splat/parallel/integ_power/as/over_float32/lanes1_baseline");
  const dvrdiff::Image a = dvrdiff::io::read_exr(path("sp.exr")).image, b = dvrdiff::io::read_exr(path("sp1.exr")).image;
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  EXPECT_EQ(std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(dvrdiff::Rgba)), 0);
  const Result three = run(args + " --simd-lanes 3");
  EXPECT_EQ(three.code, 2);
  EXPECT_NE(three.out.find("--simd-lanes"), std::string::npos) << three.out;
  const Result warned = run(args);
  EXPECT_NE(warned.out.find("warning: classification.color: an associated (AS) colour 1 above its opacity 0.1"),
            std::string::npos)
      << warned.out;
}

TEST_F(Cli, RenderCoherentProjection) {
  const Result r = run("render coherent-projection --set image.width=16 --set image.height=16 -o " +
                       path("cp.exr") + " --records " + path("cp-rec.exr"));
  ASSERT_EQ(r.code, 0) << r.out;
  const Result info = run("info " + path("cp-rec.exr"));
  // 2 cells deep in the 3^3 checkerboard: 2 records per pixel.
  EXPECT_NE(info.out.find("min 2, max 2"), std::string::npos) << info.out;
}

TEST_F(Cli, PlanSaysWhatIsComputed) {
  const Result plain = run("plan levoy --set classification.surface.type=none");
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_NE(plain.out.find("gradients: none"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("sample records: not kept"), std::string::npos) << plain.out;
  const Result lit = run("plan levoy --set color_lighting.lighting.model=phong --records");
  EXPECT_NE(lit.out.find("gradients: at grid points"), std::string::npos) << lit.out;
  EXPECT_NE(lit.out.find("sample records: kept"), std::string::npos) << lit.out;
}

TEST_F(Cli, RenderFlagsAreChecked) {
  const Result alpha = run("render levoy --records-alpha 0 -o " + path("a.exr"));
  EXPECT_EQ(alpha.code, 2) << alpha.out;
  EXPECT_NE(alpha.out.find("--records-alpha 0"), std::string::npos) << alpha.out;
  EXPECT_NE(alpha.out.find("expected an opacity in (0, 1]"), std::string::npos) << alpha.out;
  const Result threads = run("render levoy --threads -2 -o " + path("t.exr"));
  EXPECT_EQ(threads.code, 2) << threads.out;
  EXPECT_NE(threads.out.find("--threads"), std::string::npos) << threads.out;
  for (const char* n : {"0", "-1", "x"}) {
    const Result repeat = run(std::string("render levoy --repeat ") + n + " -o " + path("r.exr"));
    EXPECT_EQ(repeat.code, 2) << repeat.out;
    EXPECT_NE(repeat.out.find("--repeat"), std::string::npos) << repeat.out;
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

// --repeat N renders N frames through one Renderer: one time per frame in the stats, and
// the kept (last) frame is the image a single render writes, byte for byte.
TEST_F(Cli, RenderRepeatKeepsTheLastOfIdenticalFrames) {
  const std::string sets = " --set image.width=24 --set image.height=24";
  const Result r = run("render levoy" + sets + " --repeat 3 --stats -o " + path("rep.exr"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto stats = dvrdiff::Json::parse(r.out);
  ASSERT_EQ(stats["repeat_render_ms"].size(), 3u);
  EXPECT_EQ(stats["voxels_classified"], 0) << "the last frame reuses the first one's classification";
  ASSERT_EQ(run("render levoy" + sets + " -o " + path("one.exr")).code, 0);
  std::ifstream a(path("rep.exr"), std::ios::binary), b(path("one.exr"), std::ios::binary);
  const std::string da((std::istreambuf_iterator<char>(a)), {}), db((std::istreambuf_iterator<char>(b)), {});
  EXPECT_FALSE(da.empty());
  EXPECT_EQ(da, db);
}

TEST_F(Cli, RenderErrorsLeaveNoFiles) {
  const Result splat = run("render splatting --set optical_model=mip -o " + path("s.exr"));
  EXPECT_EQ(splat.code, 2) << splat.out;
  EXPECT_NE(splat.out.find("optical_model: mip"), std::string::npos) << splat.out;
  const Result bad = run("render levoy --set image.width=-3 -o " + path("b.exr"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("image.width: -3"), std::string::npos) << bad.out;
  std::ofstream(path("file")) << "a regular file";
  const Result unwritable = run("render levoy --set image.width=8 --set image.height=8 -o " +
                                path("file/x.exr"));
  EXPECT_EQ(unwritable.code, 3) << unwritable.out;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace

// Output names say what is written to them: -o and --records end in .exr, --png in .png,
// `data -o` in .nrrd (any case); anything else is a usage error that writes nothing. An
// existing special file takes whatever is written.
TEST_F(Cli, OutputNamesSayTheFormat) {
  const std::string small = " --set image.width=8 --set image.height=8";
  const struct {
    std::string args, message;
  } refused[] = {
      {"render levoy" + small + " -o " + path("x.png"),
       "dvrdiff render: -o " + path("x.png") +
           ": the image is written as OpenEXR; --png writes an 8-bit PNG (expected a name ending in .exr)\n"},
      {"render levoy" + small + " -o " + path("x.exr") + " --png " + path("x.exr.tmp"),
       "dvrdiff render: --png " + path("x.exr.tmp") + ": an 8-bit PNG is written there (expected a name ending in .png)\n"},
      {"render levoy" + small + " -o " + path("x.exr") + " --records " + path("r.png"),
       "dvrdiff render: --records " + path("r.png") +
           ": the records are written as a deep OpenEXR file (expected a name ending in .exr)\n"},
      {"render levoy" + small + " -o " + path("noext"),
       "dvrdiff render: -o " + path("noext") +
           ": the image is written as OpenEXR; --png writes an 8-bit PNG (expected a name ending in .exr)\n"},
      {"data checkerboard -o " + path("cb.exr"),
       "dvrdiff data checkerboard: -o " + path("cb.exr") +
           ": the volume is written as a NRRD file (expected a name ending in .nrrd)\n"},
  };
  for (const auto& r : refused) {
    const Result res = run(r.args);
    EXPECT_EQ(res.code, 2) << r.args;
    EXPECT_EQ(res.out, r.message) << r.args;
  }
  EXPECT_TRUE(fs::is_empty(dir_));
  EXPECT_EQ(run("render levoy" + small + " -o " + path("X.EXR") + " --png " + path("X.PNG")).code, 0);
  EXPECT_EQ(run("render levoy" + small + " -o /dev/null").code, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_EQ(run("data ramp -o " + path("R.NRRD")).code, 0);
}

// A PNG (8 bits over the background, no opacity) is not an input of compare.
TEST_F(Cli, ComparePngIsRefusedWithTheReason) {
  ASSERT_EQ(run("render levoy --set image.width=8 --set image.height=8 -o " + path("a.exr") + " --png " +
                path("a.png"))
                .code,
            0);
  const Result r = run("compare " + path("a.png") + " " + path("a.exr"));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "dvrdiff compare: " + path("a.png") +
                       ": a PNG image (8 bits, composited over the background) is not compared: its opacity is gone "
                       "(expected the OpenEXR image or the spec it was rendered from)\n");
}

// Choices print as plain lists and take names only; every command's help ends with examples.
TEST_F(Cli, HelpListsChoicesAndExamples) {
  const Result h = run("data checkerboard --help");
  EXPECT_NE(h.out.find("--type {uint8,uint16,int16,float32}=float32"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("--encoding {raw,gzip}=raw"), std::string::npos) << h.out;
  EXPECT_EQ(h.out.find("ENUM"), std::string::npos) << h.out;
  const Result numeric = run("data checkerboard --type 3 -o " + path("cb.nrrd"));
  EXPECT_EQ(numeric.code, 2);
  EXPECT_EQ(numeric.out, "dvrdiff: --type: '3' (expected one of uint8, uint16, int16, float32) (see dvrdiff --help)\n");
  for (const char* command :
       {"render", "plan", "compare", "info", "presets", "spec", "spec show", "spec check", "spec reference", "study",
        "study list", "study show", "study run", "study accuracy", "data", "data checkerboard", "data ramp",
        "data marschner-lobb", "data vfcheckerboard"}) {
    const Result c = run(std::string(command) + " --help");
    EXPECT_EQ(c.code, 0) << command;
    EXPECT_NE(c.out.find("Examples:\n  dvrdiff "), std::string::npos) << command << ":\n" << c.out;
    EXPECT_NE(c.out.find("Exit codes:"), std::string::npos) << command;
  }
}

// --fit-tf and the warnings about a classification that shows nothing of the volume.
TEST_F(Cli, RenderWarnsOfAnInvisibleClassificationAndFitsIt) {
  const std::string vol = path("cb.nrrd");
  ASSERT_EQ(run("data checkerboard --n 8 --d 2 --low 10 --high 200 -o " + vol).code, 0);
  const std::string common = "render coherent-projection --set scene.volume.file=" + vol +
                             " --set image.width=16 --set image.height=16"
                             " --set 'classification.opacity=[[0,0],[220,0],[255,1]]' -o " + path("a.exr");
  Result r = run(common);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dvrdiff render: warning: classification.opacity: the transfer function's opacity is 0 at "
                       "every sample of the volume (range 10 .. 200, p1 10, p50 10, p99 200); --fit-tf percentiles"),
            std::string::npos)
      << r.out;
  r = run(common + " --fit-tf range");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dvrdiff render: classification values 0 .. 255 mapped onto 10 .. 200 (the volume's min .. max)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  // The spec stored with the image is the fitted one.
  r = run("info " + path("a.exr"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("[173.921568627451, 0.0]"), std::string::npos) << r.out;  // 10 + 220 (190 / 255)
  r = run(common + " --fit-tf p5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--fit-tf"), std::string::npos) << r.out;
}

// compare fits and advises each spec input, its lines prefixed with the input; a volume of
// one value has nothing to fit onto (exit 3, nothing written).
TEST_F(Cli, CompareFitsEachInputAndRefusesAFlatVolume) {
  const std::string vol = path("cb.nrrd");
  ASSERT_EQ(run("data checkerboard --n 8 --d 2 --low 10 --high 200 -o " + vol).code, 0);
  const std::string sets = " --set scene.volume.file=" + vol +
                           " --set image.width=16 --set image.height=16"
                           " --set 'classification.opacity=[[0,0],[220,0],[255,1]]'";
  Result r = run("compare coherent-projection coherent-projection" + sets +
                 " --set-b color_lighting.opacity_correction.convention=exponential");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dvrdiff compare: A (coherent-projection): warning: classification.opacity: the transfer "
                       "function's opacity is 0 at every sample"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("dvrdiff compare: B (coherent-projection): warning: classification.opacity"), std::string::npos)
      << r.out;
  r = run("compare coherent-projection coherent-projection" + sets +
          " --set-b color_lighting.opacity_correction.convention=exponential --fit-tf range");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dvrdiff compare: A (coherent-projection): classification values 0 .. 255 mapped onto 10 .. 200"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  const std::string flat = path("flat.nrrd");
  ASSERT_EQ(run("data checkerboard --n 4 --d 2 --low 7 --high 7 -o " + flat).code, 0);
  r = run("render coherent-projection --set scene.volume.file=" + flat + " --fit-tf percentiles -o " +
          path("flat.exr"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("--fit-tf: the volume's p1 .. p99 is one value (range 7 .. 7"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("flat.exr")));
}
