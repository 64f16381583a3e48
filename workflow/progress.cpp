#include "workflow/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>

namespace dvrdiff::workflow {

bool progress_shown() noexcept { return ::isatty(STDERR_FILENO) == 1; }

std::function<void(std::size_t, std::size_t)> progress_bar(std::string what) {
  if (!progress_shown()) return {};
  const auto start = std::chrono::steady_clock::now();
  auto mutex = std::make_shared<std::mutex>();
  return [start, mutex, what = std::move(what)](std::size_t done, std::size_t all) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (s < 1.0 || all == 0) return;
    std::lock_guard lock(*mutex);
    // "\x1b[K" clears what a longer line before left on the right.
    std::fprintf(stderr, "\r%s %3zu%%\x1b[K", what.c_str(), done * 100 / all);
    if (done == all) std::fprintf(stderr, "\n");
  };
}

void progress_line(const std::string& what) {
  if (!progress_shown()) return;
  std::fprintf(stderr, "\r%s\x1b[K\n", what.c_str());
}

}  // namespace dvrdiff::workflow
