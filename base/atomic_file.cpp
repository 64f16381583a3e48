#include "base/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc 2.28+, _GNU_SOURCE)
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "base/error.hpp"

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

// Live temporary folders, readable from a signal handler. `phase` says what the handler
// must do: remove `temporary` (Staging); also move `aside` back to `place`, or remove it when
// the new folder is already there (Aside); also remove `aside`, the old folder (Replaced).
enum FolderPhase : int { kFree, kFilling, kStaging, kAside, kReplaced };
struct FolderSlot {
  char temporary[kPathMax];
  char place[kPathMax];
  char aside[kPathMax];
  std::atomic<int> phase{kFree};
};
constexpr int kFolderSlots = 8;
std::array<FolderSlot, kFolderSlots> g_folders;

int register_folder(const std::string& temporary, const std::string& place, const std::string& aside) {
  if (temporary.size() >= kPathMax || place.size() >= kPathMax || aside.size() >= kPathMax) return -1;
  for (int i = 0; i < kFolderSlots; ++i) {
    int expected = kFree;
    if (g_folders[i].phase.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_folders[i].temporary, temporary.c_str(), temporary.size() + 1);
      std::memcpy(g_folders[i].place, place.c_str(), place.size() + 1);
      std::memcpy(g_folders[i].aside, aside.c_str(), aside.size() + 1);
      g_folders[i].phase.store(kStaging);
      return i;
    }
  }
  return -1;
}

void set_folder_phase(int slot, FolderPhase phase) {
  if (slot >= 0) g_folders[slot].phase.store(phase);
}

// Removes `name` (relative to the folder `at`) and, when it is a folder, everything in it,
// with system calls only, so that a signal handler may call it. Another thread may still be
// writing into the folder, so a folder that is not empty after its entries were removed is
// read again (a bounded number of times). Gives up below kTreeDepth levels.
constexpr int kTreeDepth = 16;
void remove_tree(int at, const char* name, int depth) {
  if (::unlinkat(at, name, 0) == 0 || (errno != EISDIR && errno != EPERM) || depth >= kTreeDepth) return;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::openat(at, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buffer[2048];
    for (ssize_t n; (n = ::getdents64(fd, buffer, sizeof buffer)) > 0;)
      for (ssize_t offset = 0; offset < n;) {
        const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + offset);
        offset += entry->d_reclen;
        const char* e = entry->d_name;
        if (!(e[0] == '.' && (e[1] == '\0' || (e[1] == '.' && e[2] == '\0')))) remove_tree(fd, e, depth + 1);
      }
    ::close(fd);
    if (::unlinkat(at, name, AT_REMOVEDIR) == 0 || errno != ENOTEMPTY) return;
  }
}

void remove_tree(const char* path) { remove_tree(AT_FDCWD, path, 0); }

extern "C" void on_interrupt(int) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load()) ::unlink(g_paths[i]);
  for (FolderSlot& f : g_folders) {
    const int phase = f.phase.load();
    // Aside: the old folder goes back, unless the new one is already in its place.
    if (phase == kAside && ::rename(f.aside, f.place) != 0 && (errno == ENOTEMPTY || errno == EEXIST))
      remove_tree(f.aside);
    if (phase == kReplaced) remove_tree(f.aside);
    if (phase >= kStaging) remove_tree(f.temporary);
  }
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

namespace {

namespace fs = std::filesystem;

std::string temporary_suffix(const char* kind) {
  return kind + std::to_string(::getpid()) + "-" + std::to_string(g_counter.fetch_add(1));
}

// Where `target` is: absolute and normalized without a trailing slash ("out/." is "out"),
// a final symbolic link followed, so that the sibling temporary shares the real parent.
fs::path resolve_place(const fs::path& target) {
  std::error_code ec;
  fs::path place = fs::absolute(target, ec).lexically_normal();
  if (!place.has_filename() && place.has_relative_path()) place = place.parent_path();
  if (fs::is_symlink(place, ec)) {
    const fs::path followed = fs::canonical(place, ec);
    if (!ec) place = followed;
  }
  return place;
}

// Throws an Output error when `place` holds something an output folder may not replace.
void check_replaceable(const fs::path& place, const fs::path& target) {
  const std::string expected = " (expected a new folder, an empty one, or one dvrdiff wrote)";
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(place, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status))
    throw Error(ErrorKind::Output, target.string() + ": exists and is not a folder" + expected);
  const bool empty = fs::is_empty(place, ec);
  if (ec)
    throw Error(ErrorKind::Output, target.string() + ": cannot read the folder: " + ec.message());
  if (!empty && !is_dvrdiff_output_folder(place))
    throw Error(ErrorKind::Output, target.string() + ": the folder holds files dvrdiff did not write (it has no " +
                                       kOutputFolderMarker + " file), so it is not replaced" + expected);
}

// Makes the rename of a folder entry durable.
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

bool is_dvrdiff_output_folder(const std::filesystem::path& folder) {
  const fs::path marker = folder / kOutputFolderMarker;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  std::ifstream in(marker, std::ios::binary);
  char head[8] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::string(head, sizeof head) == "dvrdiff ";
}

AtomicFolder::AtomicFolder(std::filesystem::path target, const std::string& command)
    : target_(std::move(target)), place_(resolve_place(target_)) {
  check_replaceable(place_, target_);
  temporary_ = place_;
  temporary_ += temporary_suffix(".tmp-");
  aside_ = place_;
  aside_ += temporary_suffix(".old-");
  std::error_code ec;
  fs::create_directories(place_.parent_path(), ec);
  if (ec) throw Error(ErrorKind::Output, target_.string() + ": cannot create the output folder: " + ec.message());
  slot_ = register_folder(temporary_.string(), place_.string(), aside_.string());
  if (!fs::create_directory(temporary_, ec) || ec) {
    set_folder_phase(slot_, kFree);
    throw Error(ErrorKind::Output, target_.string() + ": cannot create the output folder: " +
                                       (ec ? ec.message() : std::string("a folder of its temporary name exists")));
  }
  try {
    write_file_atomically(temporary_ / kOutputFolderMarker,
                          "dvrdiff " + command + "\n"
                          "This folder is the output of that command. A later run that writes to this folder\n"
                          "replaces it whole; a folder without this file is never replaced.\n");
  } catch (const Error& e) {
    fs::remove_all(temporary_, ec);
    set_folder_phase(slot_, kFree);
    throw Error(e.kind(), shown(e.what()));
  }
}

AtomicFolder::~AtomicFolder() {
  // Before commit() the temporary holds the new folder, after it the old one (if commit()
  // could not remove it). The aside name is left alone: a folder there is the user's.
  std::error_code ignored;
  fs::remove_all(temporary_, ignored);
  set_folder_phase(slot_, kFree);
}

std::string AtomicFolder::shown(const std::string& text) const {
  const std::string from = temporary_.string();
  const std::string name = target_.string(), inside = (target_ / "").string();
  std::string out;
  std::size_t at = 0;
  for (std::size_t hit; (hit = text.find(from, at)) != std::string::npos;) {
    const std::size_t end = hit + from.size();
    out.append(text, at, hit - at);
    if (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) {
      out += from;  // another temporary whose counter begins with this one's
      at = end;
    } else if (end < text.size() && text[end] == '/') {
      out += inside;
      at = end + 1;
    } else {
      out += name;
      at = end;
    }
  }
  out.append(text, at, std::string::npos);
  return out;
}

void AtomicFolder::build(const std::function<void(const std::filesystem::path&)>& write) {
  try {
    write(temporary_);
  } catch (const Error& e) {
    throw Error(e.kind(), shown(e.what()));
  } catch (const fs::filesystem_error& e) {
    const std::string where = e.path1().empty() ? target_.string() : shown(e.path1().string());
    throw Error(ErrorKind::Output, where + ": " + e.code().message());
  }
}

void AtomicFolder::commit(Replacement how) {
  check_replaceable(place_, target_);
  std::error_code ec;
  const bool replacing = fs::exists(fs::symlink_status(place_, ec));
  if (!replacing) {
    if (::rename(temporary_.c_str(), place_.c_str()) != 0)
      throw Error(ErrorKind::Output, target_.string() + ": cannot rename " + temporary_.string() +
                                         " into place: " + std::strerror(errno));
  } else if (how == Replacement::Renames) {
    replace_by_renames();
  } else if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, place_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL)
      throw Error(ErrorKind::Output, target_.string() + ": cannot exchange it with " + temporary_.string() +
                                         ": " + std::strerror(errno));
    replace_by_renames();  // a file system without RENAME_EXCHANGE
  }
  // The new folder is in place; what is at the temporary name now (after an exchange) or
  // aside is the old folder, removed whole (by the interrupt handler too, from here on).
  committed_ = true;
  sync_folder(place_.parent_path());
  fs::remove_all(temporary_, ec);
  fs::remove_all(aside_, ec);
}

void AtomicFolder::replace_by_renames() {
  set_folder_phase(slot_, kAside);
  if (::rename(place_.c_str(), aside_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    set_folder_phase(slot_, kStaging);
    throw Error(ErrorKind::Output, target_.string() + ": cannot move the earlier folder aside to " +
                                       aside_.string() + ": " + why);
  }
  if (::rename(temporary_.c_str(), place_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::rename(aside_.c_str(), place_.c_str());
    set_folder_phase(slot_, kStaging);
    throw Error(ErrorKind::Output, target_.string() + ": cannot rename " + temporary_.string() +
                                       " into place: " + why);
  }
  set_folder_phase(slot_, kReplaced);
}

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace dvrdiff
