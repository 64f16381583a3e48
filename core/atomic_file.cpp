#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace dvrdiff {
namespace {

// Live temporary paths, readable from a signal handler: fixed slots of C strings.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
std::array<char[kPathMax], kSlots> g_paths;
std::array<std::atomic<bool>, kSlots> g_used{};
std::atomic<unsigned> g_counter{0};

int register_path(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_used[i].compare_exchange_strong(expected, true)) {
      // Slot reserved but not yet visible to the handler until the string is complete.
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;
}

void unregister_path(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

extern "C" void on_interrupt(int) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load()) ::unlink(g_paths[i]);
  ::_exit(static_cast<int>(ExitCode::Interrupted));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const unsigned n = g_counter.fetch_add(1);
  // A target that exists and is neither a regular file nor a directory (/dev/null, a FIFO,
  // /dev/stdout) is written into, not replaced: a rename would put a regular file in its
  // place. Its temporary then lives in the temporary directory, not beside it in /dev.
  std::error_code ec;
  const auto status = std::filesystem::status(target_, ec);
  stream_ = !ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
            !std::filesystem::is_directory(status);
  if (stream_) {
    temporary_ = std::filesystem::temp_directory_path(ec);
    if (ec) temporary_ = "/tmp";
    temporary_ /= "dvrdiff-" + target_.filename().string();
  } else {
    temporary_ = target_;
  }
  temporary_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(n);
  slot_ = register_path(temporary_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
  unregister_path(slot_);
}

void AtomicFile::commit() {
  // Flush the data to disk before the rename makes it visible under the real name.
  const int fd = ::open(temporary_.c_str(), O_RDONLY);
  if (fd < 0)
    throw Error(ErrorKind::Output, target_.string() + ": the temporary file " +
                                       temporary_.string() + " is missing");
  if (stream_) {
    copy_into_target(fd);
    ::close(fd);
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    committed_ = true;
    return;
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec)
    throw Error(ErrorKind::Output, target_.string() + ": cannot rename " + temporary_.string() +
                                       " into place: " + ec.message());
  committed_ = true;
}

void AtomicFile::copy_into_target(int from) {
  const int to = ::open(target_.c_str(), O_WRONLY);
  if (to < 0) {
    const std::string why = std::strerror(errno);
    ::close(from);
    throw Error(ErrorKind::Output, target_.string() + ": cannot open for writing: " + why);
  }
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(from, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    for (ssize_t done = 0; done < got;) {
      const ssize_t n = ::write(to, buffer + done, std::size_t(got - done));
      if (n < 0) {
        if (errno == EINTR) continue;
        const std::string why = std::strerror(errno);
        ::close(to);
        ::close(from);
        throw Error(ErrorKind::Output, target_.string() + ": write failed: " + why);
      }
      done += n;
    }
  }
  ::close(to);
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  AtomicFile file(target);
  try {
    write(file.temporary());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Output, target.string() + ": " + e.what());
  }
  file.commit();
}

void AtomicFileSet::add(const std::filesystem::path& target,
                        const std::function<void(const std::filesystem::path&)>& write) {
  files_.push_back(std::make_unique<AtomicFile>(target));
  const AtomicFile& file = *files_.back();
  const std::string temporary = file.temporary().string();
  auto named = [&](std::string message) {  // the target's name where a writer named the temporary
    for (auto at = message.find(temporary); at != std::string::npos; at = message.find(temporary, at))
      message.replace(at, temporary.size(), target.string());
    return message;
  };
  try {
    write(file.temporary());
  } catch (const Error& e) {
    throw Error(e.kind(), named(e.what()));
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Output, target.string() + ": " + named(e.what()));
  }
}

void AtomicFileSet::commit() {
  for (auto& f : files_) f->commit();
}

void write_file_atomically(const std::filesystem::path& target, const std::string& bytes) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
      throw Error(ErrorKind::Output, target.string() + ": cannot create file: " +
                                         std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw Error(ErrorKind::Output, target.string() + ": write failed: " + why);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0)
      throw Error(ErrorKind::Output, target.string() + ": close failed: " + std::strerror(errno));
  });
}

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace dvrdiff
