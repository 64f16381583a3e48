#include "base/error.hpp"

namespace dvrdiff {

Error Error::with_context(std::string_view context) const {
  std::string message(context);
  message += ": ";
  message += what();
  return Error(kind_, message);
}

int exit_code(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::Usage:
    case ErrorKind::Spec: return static_cast<int>(ExitCode::UsageOrSpec);
    case ErrorKind::Input:
    case ErrorKind::Output: return static_cast<int>(ExitCode::InputOrData);
    case ErrorKind::Size: return static_cast<int>(ExitCode::DifferentSize);
    case ErrorKind::Internal: break;
  }
  return static_cast<int>(ExitCode::Internal);
}

void throw_spec_error(const std::string& message) { throw Error(ErrorKind::Spec, message); }
void throw_input_error(const std::string& message) { throw Error(ErrorKind::Input, message); }

}  // namespace dvrdiff
