// Output files and output folders appear whole or not at all: data goes to a temporary
// file (or folder) beside the target, which is renamed over the target only after it was
// written. Temporaries still live when SIGINT/SIGTERM arrives are removed by the handler
// that install_interrupt_cleanup() sets up, so an interrupted run leaves nothing half-written.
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

// The file that marks a folder as dvrdiff's output. An AtomicFolder replaces an existing
// folder only when the folder holds this file or is empty; its text begins "dvrdiff " and the
// command that wrote the folder.
inline constexpr const char* kOutputFolderMarker = ".dvrdiff-output";

// Whether `folder` is an output folder dvrdiff wrote: it holds a regular file named
// kOutputFolderMarker whose text begins "dvrdiff ".
bool is_dvrdiff_output_folder(const std::filesystem::path& folder);

// One output folder in the making, put into place whole or not at all. The command writes
// everything into temporary(), a sibling "<target>.tmp-<pid>-<n>" (same parent, so the last
// rename is atomic), then calls commit(). What may be at the target:
//   - nothing: commit() renames the temporary to it (missing parent folders are created by
//     the constructor);
//   - an empty folder, or one dvrdiff wrote (is_dvrdiff_output_folder): commit() swaps the
//     two with renameat2(RENAME_EXCHANGE), then removes the old folder whole, so no file of
//     an earlier run stays beside the new ones;
//   - anything else (a folder holding other files, a regular file): refused by the
//     constructor, before the command has done any work. A folder dvrdiff did not write is
//     never removed.
// A target that is a symbolic link is followed: the folder goes where the link points.
// Until commit() succeeds the target is untouched: on an exception the destructor removes
// the temporary folder, on SIGINT/SIGTERM the handler of install_interrupt_cleanup() does.
// Not copyable.
class AtomicFolder {
 public:
  // How commit() replaces an existing folder. Exchange falls back to Renames on a file
  // system that refuses RENAME_EXCHANGE (EINVAL); Renames moves the old folder aside to
  // "<target>.old-<pid>-<n>", renames the new one into place and removes the old one (the
  // interrupt handler moves it back if interrupted in between). Tests choose Renames.
  enum class Replacement { Exchange, Renames };

  // Checks the target (see above), creates missing parent folders, the temporary folder and
  // its marker file naming `command` ("compare"). Throws an Output error naming the target.
  AtomicFolder(std::filesystem::path target, const std::string& command);
  ~AtomicFolder();  // removes the temporary folder (the old folder after commit())
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  const std::filesystem::path& target() const noexcept { return target_; }
  const std::filesystem::path& temporary() const noexcept { return temporary_; }

  // `text` with every mention of the temporary folder spelled as the target is spelled: for
  // messages, and for paths the outputs record ("DIR/specs/A.json", not "DIR.tmp-.../...").
  std::string shown(const std::string& text) const;

  // Runs `write(temporary())`. A dvrdiff::Error it throws comes out of the same kind with
  // shown() applied to its message; a std::filesystem::filesystem_error becomes an Output
  // error naming the path as shown().
  void build(const std::function<void(const std::filesystem::path&)>& write);

  // Puts the temporary folder into place (see above). The target is checked again: when it
  // has meanwhile become something that may not be replaced, or a rename fails, this throws
  // an Output error naming the target, which is then as it was.
  void commit(Replacement how = Replacement::Exchange);

 private:
  void replace_by_renames();
  std::filesystem::path target_;     // as given, for messages
  std::filesystem::path place_;      // absolute, normalized, a final symbolic link followed
  std::filesystem::path temporary_;  // place_ + ".tmp-<pid>-<n>"
  std::filesystem::path aside_;      // place_ + ".old-<pid>-<n>", used by Renames only
  bool committed_ = false;
  int slot_ = -1;  // slot in the interrupt handler's table of folders
};

// Installs SIGINT/SIGTERM handlers that unlink live temporary files, remove live temporary
// folders (restoring a folder moved aside by AtomicFolder::commit) and exit with 130
// (ExitCode::Interrupted). Call once, early in main(); library code never calls it.
void install_interrupt_cleanup();

}  // namespace dvrdiff
