// Output files appear whole or not at all: data goes to a temporary file beside the
// target, which is renamed over the target only after it was written and flushed.
// Temporary files still open when SIGINT/SIGTERM arrives are removed by the handler that
// install_interrupt_cleanup() sets up, so an interrupted run leaves nothing half-written.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace dvrdiff {

class AtomicFile {
 public:
  // Chooses a temporary name beside `target` ("<target>.tmp-<pid>-<n>"); nothing is created.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const noexcept { return target_; }
  const std::filesystem::path& temporary() const noexcept { return temporary_; }

  // Renames the temporary over the target. Throws an Output error naming the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
  int slot_ = -1;  // slot in the interrupt handler's table
};

// Writes `target` through an AtomicFile: `write(temporary_path)` produces the file (and may
// throw), then it is committed. Errors name the target.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes bytes to `target` atomically (flushed and fsync'ed before the rename).
void write_file_atomically(const std::filesystem::path& target, const std::string& bytes);

// Installs SIGINT/SIGTERM handlers that unlink live temporary files and exit with 130.
void install_interrupt_cleanup();

}  // namespace dvrdiff
