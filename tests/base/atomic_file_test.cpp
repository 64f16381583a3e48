// AtomicFileSet: outputs appear together or not at all, and errors name the target.
// AtomicFolder: an output folder appears whole or not at all, replaces only a folder dvrdiff
// wrote (or an empty one), and leaves no temporary sibling.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;

struct Folder {
  test::TempDir dir{"dvrdiff-atomic-test"};  // tests/support/temp_dir.hpp
  fs::path path = dir.path();
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AtomicFileSet, AllAppearOnlyAtCommit) {
  Folder f;
  AtomicFileSet set;
  set.add(f.path / "a.txt", [](const fs::path& p) { write_text(p, "a"); });
  set.add(f.path / "b.txt", [](const fs::path& p) { write_text(p, "b"); });
  EXPECT_FALSE(fs::exists(f.path / "a.txt"));
  EXPECT_FALSE(fs::exists(f.path / "b.txt"));
  set.commit();
  EXPECT_TRUE(fs::exists(f.path / "a.txt"));
  EXPECT_TRUE(fs::exists(f.path / "b.txt"));
  EXPECT_EQ(f.entries(), 2u);  // no temporary left
}

TEST(AtomicFileSet, AFailingWriteLeavesNothingAndNamesTheTarget) {
  Folder f;
  const fs::path b = f.path / "b.txt";
  std::string message;
  {
    AtomicFileSet set;
    set.add(f.path / "a.txt", [](const fs::path& p) { write_text(p, "a"); });
    try {
      set.add(b, [](const fs::path& p) {
        write_text(p, "half");
        throw Error(ErrorKind::Output, p.string() + ": write failed");
      });
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Output);
      message = e.what();
    }
  }
  EXPECT_EQ(message, b.string() + ": write failed");
  EXPECT_EQ(f.entries(), 0u) << "neither a.txt, b.txt nor a temporary may stay";
}

// A special file is written into, never replaced by a regular file: `-o /dev/null` must
// leave /dev/null a character device, and a FIFO receives the bytes and stays a FIFO.
TEST(AtomicFile, SpecialTargetsAreWrittenIntoNotReplaced) {
  write_file_atomically("/dev/null", "discarded");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  Folder f;
  const fs::path fifo = f.path / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo);
    received.assign(std::istreambuf_iterator<char>(in), {});
  });
  write_file_atomically(fifo, "through the pipe");
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
  EXPECT_EQ(f.entries(), 1u);  // no temporary beside it
}

// Every file and folder below `root`, relative, with the bytes of each file ("" for folders,
// whose names end in '/'): two snapshots are equal when nothing below root changed.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(e.path(), root).string();
    if (e.is_directory()) {
      out[name + "/"] = "";
    } else {
      std::ifstream in(e.path(), std::ios::binary);
      out[name].assign(std::istreambuf_iterator<char>(in), {});
    }
  }
  return out;
}

// The names in `folder` (not below it), sorted.
std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// An output folder as a command writes it: its files in the temporary, then commit().
void write_output_folder(const fs::path& target, const std::map<std::string, std::string>& files,
                         AtomicFolder::Replacement how = AtomicFolder::Replacement::Exchange) {
  AtomicFolder folder(target, "test");
  folder.build([&](const fs::path& dir) {
    for (const auto& [name, bytes] : files) {
      fs::create_directories((dir / name).parent_path());
      write_file_atomically(dir / name, bytes);
    }
  });
  folder.commit(how);
}

TEST(AtomicFolder, AppearsWholeInANewFolderAtCommit) {
  Folder f;
  const fs::path out = f.path / "out";
  {
    AtomicFolder folder(out, "compare");
    EXPECT_EQ(folder.temporary().parent_path(), out.parent_path()) << "a sibling, so the rename is atomic";
    EXPECT_NE(folder.temporary().filename().string().find("out.tmp-" + std::to_string(::getpid()) + "-"),
              std::string::npos)
        << folder.temporary();
    write_file_atomically(folder.temporary() / "a.txt", "a");
    fs::create_directories(folder.temporary() / "pair");
    write_file_atomically(folder.temporary() / "pair" / "b.txt", "b");
    EXPECT_FALSE(fs::exists(out)) << "nothing at the target before commit()";
    folder.commit();
  }
  EXPECT_EQ(names_in(f.path), std::vector<std::string>{"out"}) << "no temporary sibling";
  EXPECT_TRUE(is_dvrdiff_output_folder(out));
  auto now = snapshot(out);
  EXPECT_EQ(now[kOutputFolderMarker].substr(0, 16), "dvrdiff compare\n") << "the marker names the command";
  now.erase(kOutputFolderMarker);
  EXPECT_EQ(now, (std::map<std::string, std::string>{{"a.txt", "a"}, {"pair/", ""}, {"pair/b.txt", "b"}}));
}

TEST(AtomicFolder, ReplacesAnEarlierOutputFolderWhole) {
  for (const auto how : {AtomicFolder::Replacement::Exchange, AtomicFolder::Replacement::Renames}) {
    Folder f;
    const fs::path out = f.path / "out";
    write_output_folder(out, {{"a.txt", "old a"}, {"b.txt", "old b"}, {"pair/c.txt", "old c"}});
    write_output_folder(out, {{"a.txt", "new a"}}, how);
    const auto now = snapshot(out);
    EXPECT_EQ(now.size(), 2u) << "b.txt and pair/ of the earlier run are gone";
    EXPECT_EQ(now.at("a.txt"), "new a");
    EXPECT_TRUE(now.count(kOutputFolderMarker));
    EXPECT_EQ(names_in(f.path), std::vector<std::string>{"out"}) << "no temporary or old folder beside it";
  }
}

TEST(AtomicFolder, ReplacesAnEmptyFolderAndFollowsATrailingSlash) {
  Folder f;
  fs::create_directories(f.path / "out");
  write_output_folder(f.path / "out" / "", {{"a.txt", "a"}});
  EXPECT_EQ(read_text(f.path / "out" / "a.txt"), "a");
  EXPECT_EQ(names_in(f.path), std::vector<std::string>{"out"});
}

TEST(AtomicFolder, RefusesAFolderItDidNotWriteAndARegularFile) {
  Folder f;
  const fs::path mine = f.path / "mine", file = f.path / "file";
  fs::create_directories(mine);
  write_text(mine / "notes.txt", "the user's notes");
  write_text(mine / kOutputFolderMarker, "not ours");  // a marker must begin "dvrdiff "
  write_text(file, "a regular file");
  const auto before = snapshot(f.path);
  for (const fs::path& target : {mine, file}) {
    try {
      AtomicFolder folder(target, "compare");
      ADD_FAILURE() << target << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Output);
      const std::string message = e.what();
      EXPECT_EQ(message.substr(0, target.string().size() + 2), target.string() + ": ") << message;
      EXPECT_NE(message.find(target == file ? "exists and is not a folder" : "dvrdiff did not write"),
                std::string::npos)
          << message;
      EXPECT_NE(message.find("expected a new folder, an empty one, or one dvrdiff wrote"), std::string::npos)
          << message;
    }
  }
  EXPECT_EQ(snapshot(f.path), before) << "nothing changed and nothing left";
}

TEST(AtomicFolder, AFailureLeavesTheEarlierFolderAsItWas) {
  Folder f;
  const fs::path out = f.path / "out";
  write_output_folder(out, {{"a.txt", "old a"}, {"pair/b.txt", "old b"}});
  const auto before = snapshot(f.path);
  std::string message;
  try {
    AtomicFolder folder(out, "compare");
    folder.build([&](const fs::path& dir) {
      write_file_atomically(dir / "a.txt", "new a");
      throw Error(ErrorKind::Output, (dir / "b.txt").string() + ": write failed: File too large");
    });
    folder.commit();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    message = e.what();
  }
  EXPECT_EQ(message, (out / "b.txt").string() + ": write failed: File too large") << "names the target";
  EXPECT_EQ(snapshot(f.path), before) << "the earlier folder byte for byte, and no *.tmp-* sibling";
  // A std::filesystem error from inside becomes an Output error naming the target's path.
  try {
    AtomicFolder folder(out, "compare");
    folder.build([](const fs::path& dir) {
      throw fs::filesystem_error("mkdir", dir / "x", std::make_error_code(std::errc::no_space_on_device));
    });
    ADD_FAILURE() << "build() did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    EXPECT_EQ(std::string(e.what()), (out / "x").string() + ": No space left on device");
  }
  EXPECT_EQ(snapshot(f.path), before);
}

TEST(AtomicFolder, ATargetThatChangedBeforeCommitIsNotReplaced) {
  Folder f;
  const fs::path out = f.path / "out";
  {
    AtomicFolder folder(out, "compare");
    write_file_atomically(folder.temporary() / "a.txt", "a");
    fs::create_directories(out);
    write_text(out / "theirs.txt", "written meanwhile by someone else");
    EXPECT_THROW(folder.commit(), Error);
  }
  EXPECT_EQ(read_text(out / "theirs.txt"), "written meanwhile by someone else");
  EXPECT_EQ(names_in(out), std::vector<std::string>{"theirs.txt"});
  EXPECT_EQ(names_in(f.path), std::vector<std::string>{"out"}) << "the temporary is removed";
}

TEST(AtomicFolder, ShownSpellsTheTemporaryAsTheTarget) {
  Folder f;
  const fs::path out = f.path / "out";
  AtomicFolder folder(out, "compare");
  const std::string tmp = folder.temporary().string();
  EXPECT_EQ(folder.shown(tmp + "/specs/A.json: line 1"), (out / "specs" / "A.json").string() + ": line 1");
  EXPECT_EQ(folder.shown("cannot write " + tmp), "cannot write " + out.string());
  EXPECT_EQ(folder.shown(tmp + "7/a"), tmp + "7/a") << "another temporary, not this one";
}

}  // namespace
}  // namespace dvrdiff
