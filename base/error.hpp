// dvrdiff::Error: the one exception type. Problems found at a boundary (files, specs,
// command lines) throw it with a kind that maps to a documented exit code; context is
// prepended on the way out ("head.nrrd: line 4: ...").
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace dvrdiff {

// The kind of a failure. main() maps each to an exit code (see exit_code()).
enum class ErrorKind {
  Usage,     // bad command line
  Spec,      // a spec is invalid (unknown key, wrong type, out of range, contradictory)
  Input,     // an input file or its data is bad (truncated, malformed, NaN, ...)
  Output,    // an output could not be written
  Internal,  // a bug or a library failure that should not happen
  Size,      // two inputs that must have one size (images, sample records, vectors) do not
};

// Documented process exit codes. Changing a value is a breaking change.
enum class ExitCode : int {
  Ok = 0,
  BoundExceeded = 1,  // dvrdiff compare: a --fail-above bound was exceeded
  UsageOrSpec = 2,    // bad command line or invalid spec
  InputOrData = 3,    // unreadable or invalid input file, or unwritable output
  Internal = 4,       // internal error
  DifferentSize = 5,  // two inputs that must have one size do not (as OpenImageIO's idiff)
  Interrupted = 130,  // SIGINT; no partial output is left behind
};

// What each exit code means, as every command's --help prints it (one table: the codes and
// their text cannot drift apart).
struct ExitCodeInfo {
  ExitCode code;
  std::string_view meaning;  // may hold "\n" for a continued line
};
inline constexpr ExitCodeInfo kExitCodes[] = {
    {ExitCode::Ok, "success"},
    {ExitCode::BoundExceeded, "dvrdiff compare: a --fail-above bound was exceeded"},
    {ExitCode::UsageOrSpec, "usage error or invalid spec (message names the key path)"},
    {ExitCode::InputOrData,
     "input or data error: unreadable or invalid file, unwritable output,\nan output folder that dvrdiff did not write"},
    {ExitCode::Internal, "internal error"},
    {ExitCode::DifferentSize, "the inputs differ in size (images or sample records; the message names both)"},
    {ExitCode::Interrupted, "interrupted (SIGINT/SIGTERM); no partial output file or folder is left"},
};

// The exception every dvrdiff function throws for a problem it can name. what() is one
// line without a trailing newline: "<where>: <value> (expected <what is allowed>)".
class Error : public std::runtime_error {
 public:
  // `kind` decides the exit code; `message` is the whole text (context included).
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  // A copy of this error, of the same kind, with "context: " put in front of the message
  // (context is typically a file name or "preset NAME").
  Error with_context(std::string_view context) const;

 private:
  ErrorKind kind_;
};

// The process exit code of a failure of `kind`: Usage and Spec -> 2, Input and Output -> 3,
// Internal -> 4 (the values of ExitCode).
int exit_code(ErrorKind kind) noexcept;

// Throw Error(ErrorKind::Spec, message) and Error(ErrorKind::Input, message).
[[noreturn]] void throw_spec_error(const std::string& message);
[[noreturn]] void throw_input_error(const std::string& message);

}  // namespace dvrdiff

// Debug-only invariant check, compiled out in Release (like pbrt's DCHECK): when NDEBUG is
// not defined and `cond` is false, prints file, line and the condition to stderr and aborts.
// For a caller's bug, never for bad input (that throws an Error).
#ifdef NDEBUG
#define DVRDIFF_DCHECK(cond) ((void)0)
#else
#include <cstdio>
#include <cstdlib>
#define DVRDIFF_DCHECK(cond)                                                     \
  ((cond) ? (void)0                                                              \
          : (std::fprintf(stderr, "%s:%d: DCHECK failed: %s\n", __FILE__, __LINE__, \
                          #cond),                                                \
             std::abort()))
#endif
