// Output folders (compare -o, study run -o, study accuracy -o) appear whole or not at all:
// interrupted at any moment, on a full disk or below a read-only folder, the command leaves
// either the complete new folder or exactly the earlier one, and never a temporary sibling.
// A folder dvrdiff did not write is refused before anything is rendered. Rows of
// docs/robustness.md.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <thread>

#include "tests/robustness/robustness_util.hpp"

namespace dvrdiff::robustness {
namespace {

// Every file and folder below `root`, relative, with each file's bytes ("" for a folder,
// whose name ends in '/'). Equal snapshots: nothing below root changed.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = fs::relative(it->path(), root).string();
    out[it->is_directory() ? name + "/" : name] = it->is_directory() ? "" : read_file(it->path().string());
  }
  return out;
}

// The relative names below `root`, without the bytes: what a complete output holds.
std::vector<std::string> listing(const fs::path& root) {
  std::vector<std::string> names;
  for (const auto& [name, bytes] : snapshot(root)) names.push_back(name);
  return names;
}

// The temporary folder of an output folder named `name` in `parent`, if there is one now.
std::optional<fs::path> temporary_of(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(parent, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    if (it->path().filename().string().rfind(name + ".tmp-", 0) == 0) return it->path();
  return std::nullopt;
}

// How many files and folders are below `root` (0 when it is gone).
std::size_t entries_below(const fs::path& root) {
  std::size_t n = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    ++n;
  return n;
}

// A moment to interrupt at, seen in the temporary folder as the command fills it.
struct Moment {
  std::string what;
  std::function<bool(const fs::path& temporary)> reached;
};

Moment when_entries(std::size_t n) {
  return {std::to_string(n) + " entries written",
          [n](const fs::path& t) { return entries_below(t) >= n; }};
}

Moment when_named(const std::string& prefix) {
  return {prefix + " being written", [prefix](const fs::path& t) {
            std::error_code ec;
            for (auto it = fs::directory_iterator(t, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
              if (it->path().filename().string().rfind(prefix, 0) == 0) return true;
            return false;
          }};
}

// Runs `args` writing to `dir` and sends SIGINT once `moment` is reached in its temporary
// folder (at once if the command finishes first). Returns the exit code.
int interrupt_at(const Scratch& s, const std::vector<std::string>& args, const fs::path& dir, const Moment& moment) {
  Child child(s, args);
  const auto start = std::chrono::steady_clock::now();
  while (child.running() && std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    const auto t = temporary_of(dir.parent_path(), dir.filename().string());
    if (t && moment.reached(*t)) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  child.signal(SIGINT);
  return child.wait();
}

// After a run into `dir`: either exactly `earlier`, or a complete new output (the listing of
// a complete run, and `mark`, which only the new run writes, in `page`). Nothing beside it.
void expect_earlier_or_complete(const Scratch& s, const fs::path& dir, int code,
                                const std::map<std::string, std::string>& earlier,
                                const std::vector<std::string>& complete, const std::string& page,
                                const std::string& mark, const std::string& when) {
  const auto now = snapshot(dir);
  const bool old = now == earlier;
  const bool whole = listing(dir) == complete && read_file((dir / page).string()).find(mark) != std::string::npos;
  if (code == 0) {
    EXPECT_TRUE(whole) << when << ": the command finished, but its folder is not complete: " << joined(listing(dir));
  } else {
    EXPECT_EQ(code, 130) << when;
    EXPECT_TRUE(old || whole) << when << ": neither the earlier folder nor the complete new one, but "
                              << joined(listing(dir));
  }
  EXPECT_EQ(s.left_in_out(), std::vector<std::string>{dir.filename().string()})
      << when << ": a temporary is left beside the folder";
}

const std::vector<std::string> kSmall = {"--set", "image.width=24", "--set", "image.height=24"};

std::vector<std::string> compare_args(const std::string& a, const std::string& b, const fs::path& dir) {
  std::vector<std::string> args = {"compare", a, b};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  args.insert(args.end(), {"-o", dir.string()});
  return args;
}

// The rerun of the paper's example: `compare levoy splatting -o mix`, then `compare levoy
// coherent-projection -o mix` interrupted early, midway and late (while report.html, the
// last file, is written). Each run leaves the earlier folder or the new one, never a mix.
TEST(Interrupt, CompareLeavesTheEarlierFolderOrTheWholeNewOne) {
  Scratch s;
  const fs::path dir = s.out("mix"), complete = s.root() / "complete";
  ASSERT_EQ(dvrdiff_cli(s, "compare levoy coherent-projection --set image.width=24 --set image.height=24 -o " +
                               quoted(complete.string()))
                .code,
            0);
  const std::vector<std::string> names = listing(complete);
  for (const Moment& moment : {when_entries(0), when_entries(5), when_entries(25), when_named("metrics.json"),
                               when_named("report.html")}) {
    if (read_file((dir / "report.html").string()).find("splatting") == std::string::npos) {
      const CliResult earlier = dvrdiff_cli(s, "compare levoy splatting --set image.width=24 --set image.height=24 -o " +
                                                   quoted(dir.string()));
      ASSERT_EQ(earlier.code, 0) << earlier.err;
    }
    const auto earlier = snapshot(dir);
    const int code = interrupt_at(s, compare_args("levoy", "coherent-projection", dir), dir, moment);
    expect_earlier_or_complete(s, dir, code, earlier, names, "report.html", "coherent-projection", moment.what);
  }
}

// A study small enough to run in a second: two comparisons and a map set, 24 x 24.
std::string quick_study(const std::string& title) {
  return R"({"name": "quick", "title": ")" + title + R"(",
    "base": {"image": {"width": 24, "height": 24}},
    "images": [{"id": "A"}, {"id": "B", "spec": {"reconstruction": {"sampling": {"step": 0.25}}}},
               {"id": "C", "spec": {"reconstruction": {"sampling": {"step": 1}}}}],
    "comparisons": [{"name": "A-B", "inputs": ["A", "B"]}, {"name": "A-C", "inputs": ["A", "C"]}],
    "maps": [{"name": "NS", "images": ["A"], "alphas": [0.5]}]})";
}

TEST(Interrupt, StudyRunLeavesTheEarlierFolderOrTheWholeNewOne) {
  Scratch s;
  write_file(s.in("first.json"), quick_study("the first study"));
  write_file(s.in("second.json"), quick_study("the second study"));
  const fs::path dir = s.out("study"), complete = s.root() / "complete";
  ASSERT_EQ(dvrdiff_cli(s, "study run " + quoted(s.in("second.json")) + " -o " + quoted(complete.string())).code, 0);
  const std::vector<std::string> names = listing(complete);
  for (const Moment& moment : {when_entries(0), when_named("A-B"), when_named("A-C"), when_named("NS"),
                               when_named("index.html")}) {
    if (read_file((dir / "index.html").string()).find("the first study") == std::string::npos) {
      const CliResult earlier = dvrdiff_cli(s, "study run " + quoted(s.in("first.json")) + " -o " + quoted(dir.string()));
      ASSERT_EQ(earlier.code, 0) << earlier.err;
    }
    const auto earlier = snapshot(dir);
    const int code = interrupt_at(s, {"study", "run", s.in("second.json"), "-o", dir.string()}, dir, moment);
    expect_earlier_or_complete(s, dir, code, earlier, names, "index.html", "the second study", moment.what);
  }
}

// A full disk without root: RLIMIT_FSIZE makes the first file larger than the limit fail with
// EFBIG (8 KiB, less than a 24 x 24 map; 1 KiB for accuracy.svg). Exit 3 with one line naming the file as it would be in the folder; an earlier
// folder is left byte for byte, a new one not made at all.
TEST(Output, FolderOnAFullDiskLeavesTheEarlierFolder) {
  Scratch s;
  write_file(s.in("study.json"), quick_study("a study"));
  const fs::path dir = s.out("dir");
  ASSERT_EQ(dvrdiff_cli(s, "compare levoy splatting --set image.width=24 --set image.height=24 -o " +
                               quoted(dir.string()))
                .code,
            0);
  const auto earlier = snapshot(dir);
  struct Run {
    std::string command;
    std::vector<std::string> args;
    long limit;
  };
  const std::vector<Run> runs = {
      {"compare", compare_args("levoy", "coherent-projection", dir), 8 * 1024},
      {"study run", {"study", "run", s.in("study.json"), "-o", dir.string()}, 8 * 1024},
      {"study accuracy", {"study", "accuracy", "levoy", "--set", "image.width=16", "--set", "image.height=16",
                          "--vary", "reconstruction.sampling.step=0.5,1", "--reference", "levoy",
                          "--repeats", "1", "-o", dir.string()}, 1024}};
  for (const auto& [command, args, limit] : runs) {
    for (const bool fresh : {false, true}) {
      const fs::path target = fresh ? fs::path(s.out("new")) : dir;
      std::vector<std::string> a = args;
      a.back() = target.string();
      Child child(s, a, limit);
      EXPECT_EQ(child.wait(), 3) << command;
      // The last line (study accuracy prints its progress before it).
      std::string err = child.stderr_text();
      err = err.substr(err.rfind('\n', err.size() - 2) == std::string::npos ? 0 : err.rfind('\n', err.size() - 2) + 1);
      EXPECT_EQ(err.rfind("dvrdiff " + command + ": " + target.string() + "/", 0), 0u) << err;
      EXPECT_NE(err.find("File too large"), std::string::npos) << err;
      EXPECT_EQ(err.find(".tmp-"), std::string::npos) << "names the file, not a temporary: " << err;
      EXPECT_EQ(snapshot(dir), earlier) << command;
      EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"dir"}) << command << ": " << joined(s.left_in_out());
    }
  }
}

// The folder the output folder goes in is read-only: chmod 0555 as a user; as root, who
// writes through permissions, a read-only tmpfs mounted there instead.
TEST(Output, FolderBelowAReadOnlyFolder) {
  Scratch s;
  const fs::path dir = s.out("dir");
  ASSERT_EQ(dvrdiff_cli(s, "compare levoy splatting --set image.width=16 --set image.height=16 -o " +
                               quoted(dir.string()))
                .code,
            0);
  std::string why;
  std::optional<Mounted> mounted;
  if (::geteuid() == 0) {
    // The earlier folder is copied into the tmpfs, which is then made read-only.
    const fs::path copy = s.root() / "earlier";
    fs::copy(dir, copy, fs::copy_options::recursive);
    fs::remove_all(dir);
    mounted.emplace(s.out(), "size=1m,mode=0755");
    if (!mounted->ok())
      GTEST_SKIP() << "running as root, where chmod does not stop writes, and " << mounted->reason();
    fs::copy(copy, dir, fs::copy_options::recursive);
    mounted->remount("ro");
    why = "Read-only file system";
  } else {
    fs::permissions(s.out(), fs::perms(0555));
    why = "Permission denied";
  }
  const auto earlier = snapshot(dir);
  for (const fs::path& target : {dir, fs::path(s.out("new"))}) {
    const CliResult r = dvrdiff_cli(s, "compare levoy splatting --set image.width=16 --set image.height=16 -o " +
                                           quoted(target.string()));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "dvrdiff compare: " + target.string() + ": cannot create the output folder: " + why + "\n");
    EXPECT_EQ(snapshot(dir), earlier);
    EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"dir"});
  }
}

// A folder dvrdiff did not write (no .dvrdiff-output in it), or a regular file, is refused
// by every folder-writing command before anything is read or rendered (the missing input
// would fail later), and left exactly as it was.
TEST(Output, AFolderDvrdiffDidNotWriteIsRefused) {
  Scratch s;
  fs::create_directories(s.out("mine"));
  write_file(s.out("mine/notes.txt"), "the user's notes");
  write_file(s.out("file"), "a regular file");
  write_file(s.in("study.json"), quick_study("a study"));
  const auto before = snapshot(s.out());
  const std::string missing = quoted(s.in("missing.exr"));
  for (const std::string& target : {s.out("mine"), s.out("file")}) {
    const std::string expected = target == s.out("file")
        ? target + ": exists and is not a folder (expected a new folder, an empty one, or one dvrdiff wrote)\n"
        : target + ": the folder holds files dvrdiff did not write (it has no .dvrdiff-output file), so it is "
                   "not replaced (expected a new folder, an empty one, or one dvrdiff wrote)\n";
    const CliResult compare = dvrdiff_cli(s, "compare levoy " + missing + " -o " + quoted(target));
    EXPECT_EQ(compare.code, 3);
    EXPECT_EQ(compare.err, "dvrdiff compare: " + expected);
    const CliResult study = dvrdiff_cli(s, "study run " + quoted(s.in("study.json")) + " -o " + quoted(target));
    EXPECT_EQ(study.code, 3);
    EXPECT_EQ(study.err, "dvrdiff study run: " + expected);
    const CliResult accuracy = dvrdiff_cli(s, "study accuracy levoy --vary reconstruction.sampling.step=1 "
                                              "--reference " + missing + " -o " + quoted(target));
    EXPECT_EQ(accuracy.code, 3);
    EXPECT_EQ(accuracy.err, "dvrdiff study accuracy: " + expected);
  }
  EXPECT_EQ(snapshot(s.out()), before) << "nothing changed, nothing added";
}

// A rerun replaces an earlier output folder whole: the per-pair folders of a comparison
// against a reference are gone after a plain pair is written to the same folder, and an
// empty folder is taken as it is.
TEST(Output, ARerunReplacesTheEarlierFolderWhole) {
  Scratch s;
  const std::string small = " --set image.width=16 --set image.height=16";
  fs::create_directories(s.out("dir"));
  const CliResult first = dvrdiff_cli(s, "compare voltx shear-warp --reference levoy" + small + " -o " +
                                             quoted(s.out("dir")));
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_TRUE(fs::is_directory(s.out("dir/A-R")));
  const CliResult second = dvrdiff_cli(s, "compare levoy splatting" + small + " -o " + quoted(s.out("dir")));
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_FALSE(fs::exists(s.out("dir/A-R"))) << "a folder of the earlier run is left";
  EXPECT_FALSE(fs::exists(s.out("dir/R.png"))) << "a file of the earlier run is left";
  EXPECT_TRUE(fs::exists(s.out("dir/diff_rgb.png")));
  EXPECT_EQ(read_file(s.out("dir/.dvrdiff-output")).rfind("dvrdiff compare\n", 0), 0u);
  EXPECT_EQ(s.left_in_out(), std::vector<std::string>{"dir"});
}

}  // namespace
}  // namespace dvrdiff::robustness
