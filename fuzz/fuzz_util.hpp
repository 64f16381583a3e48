// Shared by the libFuzzer targets: a private scratch folder per fuzzing process (under
// $TMPDIR, removed at exit) into which each input is written, since the readers take paths.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace dvrdiff::fuzz {

class ScratchDir {
 public:
  static const std::filesystem::path& path() {
    static ScratchDir dir;
    return dir.path_;
  }

 private:
  ScratchDir() {
    const char* base = std::getenv("TMPDIR");
    path_ = std::filesystem::path(base && *base ? base : "/tmp") /
            ("dvrdiff-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
    static std::filesystem::path* self = &path_;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(*self, ignored);
    });
  }
  std::filesystem::path path_;
};

// Writes bytes to `path` (truncating); aborts when that fails, since then nothing is tested.
inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    std::perror(path.c_str());
    std::abort();
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      std::perror(path.c_str());
      std::abort();
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

// A violated invariant of the code under test: report and abort, so libFuzzer saves the input.
#define DVRDIFF_FUZZ_CHECK(cond)                                                      \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, \
                   #cond);                                                            \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

}  // namespace dvrdiff::fuzz
