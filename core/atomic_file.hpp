// Output files appear whole or not at all: data goes to a temporary file beside the
// target, which is renamed over the target only after it was written and flushed.
// Temporary files still open when SIGINT/SIGTERM arrives are removed by the handler that
// install_interrupt_cleanup() sets up, so an interrupted run leaves nothing half-written.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dvrdiff {

// One output file in the making: write to temporary(), then commit(). Not copyable.
class AtomicFile {
 public:
  // Chooses a temporary name beside `target` ("<target>.tmp-<pid>-<n>", in the same
  // directory so that the rename is atomic) and registers it for interrupt cleanup;
  // nothing is created.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const noexcept { return target_; }
  const std::filesystem::path& temporary() const noexcept { return temporary_; }

  // fsyncs the temporary and renames it over the target (replacing an existing file). A
  // target that exists and is not a regular file or a directory (/dev/null, a FIFO) is not
  // replaced: the temporary (then made in the temporary directory) is copied into it.
  // Throws an Output error naming the target when the temporary is missing or the rename
  // fails; the temporary is then still removed by the destructor.
  void commit();

 private:
  void copy_into_target(int from);  // closes `from` on failure
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
  bool stream_ = false;  // the target is a special file: copy into it instead of renaming
  int slot_ = -1;  // slot in the interrupt handler's table
};

// Writes `target` through an AtomicFile: `write(temporary_path)` produces the file (and may
// throw), then it is committed. A dvrdiff::Error from `write` passes unchanged; any other
// exception becomes an Output error naming the target. On failure nothing is left behind.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Several outputs of one command that appear together or not at all: each add() writes its
// target's temporary (`write(temporary_path)`, as write_atomically), commit() renames them
// all once every one is written, and a failure or interrupt before that leaves none of them.
// Errors name the target, not its temporary.
class AtomicFileSet {
 public:
  void add(const std::filesystem::path& target,
           const std::function<void(const std::filesystem::path&)>& write);
  void commit();

 private:
  std::vector<std::unique_ptr<AtomicFile>> files_;
};

// Writes bytes to `target` atomically (flushed and fsync'ed before the rename). Throws an
// Output error naming the target when it cannot be created or written.
void write_file_atomically(const std::filesystem::path& target, const std::string& bytes);

// Installs SIGINT/SIGTERM handlers that unlink live temporary files and exit with 130
// (ExitCode::Interrupted). Call once, early in main(); library code never calls it.
void install_interrupt_cleanup();

}  // namespace dvrdiff
