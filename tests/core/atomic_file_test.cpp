// AtomicFileSet: outputs appear together or not at all, and errors name the target.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;

struct Folder {
  fs::path path = fs::temp_directory_path() / ("dvrdiff-atomic-test-" + std::to_string(::getpid()));
  Folder() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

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

}  // namespace
}  // namespace dvrdiff
