// Outputs that cannot be written, and renders that do not finish: an unwritable path, a
// read-only file system, a full disk, a render that fails after its first output, SIGINT
// and SIGTERM during the render and during the writing. The user sees exit code 3 (or 130)
// and one line; the output folder holds no partial and no temporary file. Rows of
// docs/robustness.md.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "tests/robustness/robustness_util.hpp"

namespace dvrdiff::robustness {
namespace {

const std::string kSmall = " --set image.width=16 --set image.height=16";

std::string render_args(const std::string& output, const std::string& extra = "") {
  return "render levoy" + kSmall + " -o " + quoted(output) + extra;
}

// Output files are written to "<target>.tmp-<pid>-<n>" and renamed into place.
bool has_temporary(const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (n.find(".tmp-") != std::string::npos) return true;
  return false;
}

TEST(Output, UnwritablePaths) {
  Scratch s;
  write_file(s.out("file"), "a regular file");
  // Below a regular file.
  const CliResult below = dvrdiff_cli(s, render_args(s.out("file/x.exr")));
  EXPECT_EQ(below.code, 3);
  EXPECT_EQ(below.err, "dvrdiff render: " + s.out("file/x.exr") + ": cannot create file: Not a directory\n");
  // Onto an existing directory.
  fs::create_directories(s.out("dir.exr"));
  const CliResult dir = dvrdiff_cli(s, render_args(s.out("dir.exr")));
  EXPECT_EQ(dir.code, 3);
  EXPECT_EQ(dir.err.substr(0, ("dvrdiff render: " + s.out("dir.exr") + ": cannot rename ").size()),
            "dvrdiff render: " + s.out("dir.exr") + ": cannot rename ")
      << dir.err;
  EXPECT_NE(dir.err.find(" into place: Is a directory"), std::string::npos) << dir.err;
  // A volume file written by `dvrdiff data` the same way.
  const CliResult data = dvrdiff_cli(s, "data checkerboard -o " + quoted(s.out("file/cb.nrrd")));
  EXPECT_EQ(data.code, 3);
  EXPECT_EQ(data.err, "dvrdiff data checkerboard: " + s.out("file/cb.nrrd") +
                          ": cannot create file: Not a directory\n");
  EXPECT_EQ(s.left_in_out(), (std::vector<std::string>{"dir.exr", "file"}));
  EXPECT_TRUE(fs::is_empty(s.out("dir.exr")));
  EXPECT_EQ(read_file(s.out("file")), "a regular file");
}

TEST(Output, ReadOnlyFileSystem) {
  Scratch s;
  Mounted m(s.out(), "size=1m,mode=0755");
  if (!m.ok()) GTEST_SKIP() << m.reason();
  write_file(s.out("old.exr"), "the previous image");
  m.remount("ro");
  const CliResult r = dvrdiff_cli(s, render_args(s.out("x.exr")));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "dvrdiff render: " + s.out("x.exr") + ": cannot create file: Read-only file system\n");
  const CliResult over = dvrdiff_cli(s, render_args(s.out("old.exr")));
  EXPECT_EQ(over.code, 3);
  EXPECT_EQ(read_file(s.out("old.exr")), "the previous image");
  EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"old.exr"});
}

// Fills the file system holding `path` with one file until a write fails (ENOSPC).
std::size_t fill_up(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::setvbuf(f, nullptr, _IONBF, 0);
  const std::string block(4096, 'x');
  std::size_t written = 0;
  while (true) {
    const std::size_t n = std::fwrite(block.data(), 1, block.size(), f);
    written += n;
    if (n < block.size()) break;
  }
  std::fclose(f);
  return written;
}

// A 256 KiB tmpfs, filled up: every output fails with ENOSPC (the image, the PNG, the sample
// records, a volume), the temporary is removed, and a previous file of the same name is left
// as it was.
TEST(Output, FullDisk) {
  Scratch s;
  Mounted m(s.out(), "size=256k,mode=0755");
  if (!m.ok()) GTEST_SKIP() << m.reason();
  write_file(s.out("old.exr"), "the previous image");
  // A first render that does not fit: the disk fills while the image is written.
  const std::string big = " --set image.width=512 --set image.height=512";
  const CliResult partial = dvrdiff_cli(s, "render levoy" + big + " -o " + quoted(s.out("big.exr")));
  EXPECT_EQ(partial.code, 3);
  EXPECT_NE(partial.err.find("dvrdiff render: " + s.out("big.exr") + ": "), std::string::npos) << partial.err;
  EXPECT_NE(partial.err.find("No space left on device"), std::string::npos) << partial.err;
  EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"old.exr"});
  EXPECT_GT(fill_up(s.out("filler")), 0u);
  const CliResult exr = dvrdiff_cli(s, render_args(s.out("x.exr")));
  EXPECT_EQ(exr.code, 3);
  EXPECT_NE(exr.err.find("dvrdiff render: " + s.out("x.exr") + ": "), std::string::npos) << exr.err;
  EXPECT_NE(exr.err.find("No space left on device"), std::string::npos) << exr.err;
  const CliResult over = dvrdiff_cli(s, render_args(s.out("old.exr")));
  EXPECT_EQ(over.code, 3);
  EXPECT_NE(over.err.find("No space left on device"), std::string::npos) << over.err;
  EXPECT_EQ(read_file(s.out("old.exr")), "the previous image");
  const CliResult png = dvrdiff_cli(s, render_args(s.log("x.exr"), " --png " + quoted(s.out("x.png"))));
  EXPECT_EQ(png.code, 3);
  EXPECT_NE(png.err.find("dvrdiff render: " + s.out("x.png") + ": "), std::string::npos) << png.err;
  EXPECT_NE(png.err.find("No space left on device"), std::string::npos) << png.err;
  const CliResult records = dvrdiff_cli(s, render_args(s.log("y.exr"), " --records " + quoted(s.out("r.exr"))));
  EXPECT_EQ(records.code, 3);
  EXPECT_NE(records.err.find("dvrdiff render: " + s.out("r.exr") + ": "), std::string::npos) << records.err;
  const CliResult nrrd = dvrdiff_cli(s, "data checkerboard -o " + quoted(s.out("cb.nrrd")));
  EXPECT_EQ(nrrd.code, 3);
  EXPECT_EQ(nrrd.err, "dvrdiff data checkerboard: " + s.out("cb.nrrd") +
                          ": write failed: No space left on device\n");
  EXPECT_EQ(s.left_in_out(), (std::vector<std::string>{"filler", "old.exr"}));
}

// A render whose image is written but whose sample records (or PNG) cannot be: exit 3, and
// neither a partial nor a temporary file is left.
TEST(Output, FailingRenderLeavesNoPartialFile) {
  Scratch s;
  write_file(s.in("file"), "a regular file");
  const CliResult r = dvrdiff_cli(s, render_args(s.out("x.exr"), " --png " + quoted(s.out("x.png")) +
                                                               " --records " +
                                                               quoted(s.in("file/r.exr"))));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("dvrdiff render: " + s.in("file/r.exr") + ": "), std::string::npos)
      << r.err;
  EXPECT_FALSE(has_temporary(s.left_in_out())) << joined(s.left_in_out());
  const CliResult png = dvrdiff_cli(s, render_args(s.out("y.exr"), " --png " + quoted(s.in("file/y.png"))));
  EXPECT_EQ(png.code, 3);
  EXPECT_FALSE(has_temporary(s.left_in_out())) << joined(s.left_in_out());
}

// The same run must leave nothing at all: a failed command should not leave the outputs it
// wrote before the failure.
TEST(Output, FailingRenderLeavesNothing) {
  Scratch s;
  write_file(s.in("file"), "a regular file");
  const CliResult r = dvrdiff_cli(s, render_args(s.out("x.exr"), " --png " + quoted(s.out("x.png")) +
                                                               " --records " +
                                                               quoted(s.in("file/r.exr"))));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(s.left_in_out().empty()) << "left behind: " << joined(s.left_in_out());
}

// --- records beyond --max-memory ---------------------------------------------------------

// The sample records of a frame may take --max-memory: past it the command stops with exit
// 3, names the spec, the limit and the flags that change it, and leaves the earlier outputs
// as they were. A bad value is a usage error (exit 2); "none" lifts the limit.
TEST(Output, RecordsBeyondTheMemoryLimit) {
  Scratch s;
  write_file(s.out("x.exr"), "earlier");
  const CliResult r = dvrdiff_cli(s, "render levoy --set image.width=64 --set image.height=64 -o " +
                                         quoted(s.out("x.exr")) + " --records " + quoted(s.out("r.exr")) +
                                         " --max-memory 64K");
  EXPECT_EQ(r.code, 3) << r.err;
  const std::string head = "dvrdiff render: levoy with --records " + s.out("r.exr") +
                           ": sample records need more than the limit of 64.0 KiB";
  EXPECT_EQ(r.err.substr(0, head.size()), head) << r.err;
  EXPECT_NE(r.err.find("; raise --max-memory (now 64.0 KiB), lower --records-alpha, or render fewer pixels\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"x.exr"});
  EXPECT_EQ(read_file(s.out("x.exr")), "earlier");
  // Without --records the limit is not consulted.
  EXPECT_EQ(dvrdiff_cli(s, render_args(s.out("y.exr"), " --max-memory 1")).code, 0);
  // Lifted, and generous: the render goes through.
  for (const std::string limit : {"none", "0", "1.5G", "4096M"}) {
    const CliResult ok = dvrdiff_cli(s, render_args(s.out("z.exr"), " --records " + quoted(s.out("r.exr")) +
                                                                    " --max-memory " + limit));
    EXPECT_EQ(ok.code, 0) << limit << ": " << ok.err;
  }
  for (const std::string bad : {"12X", "-5M", "1e400", "M", "0.5", "' 5M'", "99999999T"}) {
    const CliResult b = dvrdiff_cli(s, render_args(s.out("w.exr"), " --records " + quoted(s.out("w-r.exr")) +
                                                                   " --max-memory " + bad));
    EXPECT_EQ(b.code, 2) << bad << ": " << b.err;
    EXPECT_NE(b.err.find("--max-memory '"), std::string::npos) << bad << ": " << b.err;
    EXPECT_NE(b.err.find("(expected a byte count with an optional suffix K, M, G or T"), std::string::npos) << b.err;
  }
  EXPECT_FALSE(fs::exists(s.out("w.exr")));
}

// compare holds the records of its inputs: past the limit nothing of its folder is made.
TEST(Output, CompareBeyondTheMemoryLimitMakesNoFolder) {
  Scratch s;
  const CliResult r = dvrdiff_cli(s, "compare levoy splatting --set image.width=64 --set image.height=64 -o " +
                                         quoted(s.out("cmp")) + " --max-memory 64K");
  EXPECT_EQ(r.code, 3) << r.err;
  // After the inputs' advice lines (both are loaded before either is rendered), the error.
  EXPECT_NE(r.err.find("\ndvrdiff compare: A (levoy): sample records need more than the limit of 64.0 KiB"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(s.left_in_out().empty()) << "left behind: " << joined(s.left_in_out());
}

// --- interrupted renders -----------------------------------------------------------------

// A render that takes a while (a minute or more): Marschner-Lobb 41^3, 512 x 512, a step of
// 0.01. Its records would come to about 7 GiB; --max-memory lets the record budget allow
// them whatever the machine has free, so that the render is still running when the signal
// comes (the budget's estimate is made early, after 64 tiles).
std::vector<std::string> long_render(const Scratch& s) {
  return {"render", "levoy", "--set", "scene.volume={\"generator\": \"marschner-lobb\", \"n\": 41}",
          "--set", "classification.surface.contours=[{\"value\": 0.5, \"thickness\": 1, \"opacity\": 0.8}]",
          "--set", "classification.opacity=[[0, 0.1], [1, 0.8]]",
          "--set", "classification.color=[[0, 1, 1, 1], [1, 1, 0, 0]]",
          "--set", "image.width=512", "--set", "image.height=512",
          "--set", "reconstruction.sampling.step=0.01", "--max-memory", "16G",
          "-o", s.out("x.exr"), "--png", s.out("x.png"), "--records", s.out("r.exr")};
}

TEST(Interrupt, DuringTheRender) {
  for (int sig : {SIGINT, SIGTERM}) {
    Scratch s;
    Child child(s, long_render(s));
    // From the handler's installation (the first thing main() does): into the render.
    ASSERT_TRUE(child.wait_until_handling(sig)) << "no handler for signal " << sig << ": " << child.stderr_text();
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ASSERT_TRUE(child.running()) << "the render finished too soon to be interrupted: exit "
                                  << child.wait() << ", " << child.stderr_text();
    child.signal(sig);
    EXPECT_EQ(child.wait(), 130) << child.stderr_text();
    EXPECT_TRUE(s.left_in_out().empty()) << "left behind: " << joined(s.left_in_out());
  }
}

// Interrupted while the output's temporary file is being written: a large image that
// renders fast (an empty transfer function) and takes a while to write.
TEST(Interrupt, DuringTheWriting) {
  Scratch s;
  Child child(s, {"render", "levoy", "--set", "image.width=4096", "--set", "image.height=4096",
                  "--set", "classification.opacity=[[0, 0], [255, 0]]", "-o", s.out("x.exr")});
  const auto start = std::chrono::steady_clock::now();
  bool seen = false;
  while (child.running() && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    if (has_temporary(s.left_in_out())) {
      seen = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (!seen) GTEST_SKIP() << "the output was written before its temporary file was seen";
  child.signal(SIGINT);
  EXPECT_EQ(child.wait(), 130) << child.stderr_text();
  EXPECT_TRUE(s.left_in_out().empty()) << "left behind: " << joined(s.left_in_out());
}

}  // namespace
}  // namespace dvrdiff::robustness
