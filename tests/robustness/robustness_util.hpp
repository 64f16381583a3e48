// Helpers of the robustness tests: a scratch folder per test (the folder outputs go to is
// kept apart from the one the command's own stdout and stderr are captured in, so "nothing
// left behind" is a plain emptiness check), running the dvrdiff command with its stderr
// captured (or in a child process to signal), and writing the bad input files the tests make.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff::robustness {

namespace fs = std::filesystem;

class Scratch {
 public:
  Scratch() : root_(dir_.path()) {
    fs::create_directories(root_ / "in");
    fs::create_directories(root_ / "out");
    fs::create_directories(root_ / "log");
  }
  ~Scratch() {  // a test may have made out/ read-only; dir_ then removes everything
    std::error_code ignored;
    fs::permissions(root_ / "out", fs::perms::owner_all, fs::perm_options::add, ignored);
  }
  // Input files the test makes.
  std::string in(const std::string& name) const { return (root_ / "in" / name).string(); }
  // Where the command writes; must be empty after a failed or interrupted run.
  std::string out(const std::string& name = "") const {
    return name.empty() ? (root_ / "out").string() : (root_ / "out" / name).string();
  }
  std::string log(const std::string& name) const { return (root_ / "log" / name).string(); }
  const fs::path& root() const { return root_; }

  // The names in out/ (sorted), to show what was left behind.
  std::vector<std::string> left_in_out() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(root_ / "out"))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  dvrdiff::test::TempDir dir_{"dvrdiff-robustness"};  // tests/support/temp_dir.hpp
  fs::path root_;
};

inline std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(nothing)" : out;
}

struct CliResult {
  int code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Shell-quotes one argument.
inline std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// `dvrdiff ARGS` (ARGS already quoted where needed), stdout and stderr captured apart.
inline CliResult dvrdiff_cli(const Scratch& s, const std::string& args) {
  static std::atomic<int> n{0};
  const std::string tag = std::to_string(n++);
  const std::string out = s.log("stdout-" + tag), err = s.log("stderr-" + tag);
  const auto r = dvrdiff::test::run_command(std::string(DVRDIFF_CLI_PATH) + " " + args + " >" +
                                            quoted(out) + " 2>" + quoted(err));
  return {r.code, read_file(out), read_file(err)};
}

// A tmpfs mounted over a folder (root only). Unmounted when the test ends.
class Mounted {
 public:
  Mounted(const std::string& dir, const std::string& options) : dir_(dir) {
    if (::geteuid() != 0) {
      reason_ = "mounting a tmpfs needs root (running as uid " + std::to_string(::geteuid()) + ")";
      return;
    }
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      reason_ = "mount -t tmpfs -o " + options + " failed: " + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~Mounted() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool ok() const { return mounted_; }
  const std::string& reason() const { return reason_; }
  void remount(const std::string& options) {
    ASSERT_EQ(::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | (options == "ro" ? MS_RDONLY : 0),
                      options.c_str()), 0)
        << std::strerror(errno);
  }

 private:
  std::string dir_, reason_;
  bool mounted_ = false;
};

// dvrdiff running in a child process, to be signalled or waited for.
class Child {
 public:
  // Runs dvrdiff with `args` (no shell), stdout and stderr to log files. A `file_size_limit`
  // >= 0 is set as RLIMIT_FSIZE with SIGXFSZ ignored, so that a write past it fails with
  // EFBIG as on a full disk.
  Child(const Scratch& s, const std::vector<std::string>& args, long file_size_limit = -1) {
    std::vector<std::string> argv = {DVRDIFF_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    err_ = s.log("child-stderr");
    const std::string out = s.log("child-stdout");
    pid_ = ::fork();
    if (pid_ == 0) {
      std::freopen(out.c_str(), "w", stdout);
      std::freopen(err_.c_str(), "w", stderr);
      if (file_size_limit >= 0) {
        const rlimit limit{rlim_t(file_size_limit), rlim_t(file_size_limit)};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        ::signal(SIGXFSZ, SIG_IGN);  // an ignored signal stays ignored across exec
      }
      std::vector<char*> c;
      for (auto& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() {
    if (reaped_) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // Whether the child has installed a handler for `sig` (its SigCgt mask in
  // /proc/PID/status): before that, under a loaded machine or a sanitizer's slow start, a
  // signal kills it by the default action instead of reaching dvrdiff's cleanup.
  bool handles(int sig) const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1u;
    return false;
  }
  // Waits (at most `limit`) until handles(sig) or the child ended; whether it handles it.
  bool wait_until_handling(int sig, std::chrono::seconds limit = std::chrono::seconds(60)) {
    const auto start = std::chrono::steady_clock::now();
    while (running() && std::chrono::steady_clock::now() - start < limit) {
      if (handles(sig)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  // The exit code, or 128 + the signal that killed it.
  int wait() {
    if (!reaped_) {
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  std::string stderr_text() const { return read_file(err_); }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::string err_;
};

inline std::string gzip_bytes(const std::string& data, int level = 9) {
  z_stream zs{};
  deflateInit2(&zs, level, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, static_cast<uLong>(data.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

// A NRRD0004 header with the given fields (one "name: value" a line) and its blank line.
inline std::string nrrd_header(const std::string& fields) { return "NRRD0004\n" + fields + "\n"; }

// The largest resident set of the commands this process has waited for, in MiB.
inline double children_max_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace dvrdiff::robustness
