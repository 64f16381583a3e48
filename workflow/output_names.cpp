#include "workflow/output_names.hpp"

#include <cctype>
#include <filesystem>

#include "base/error.hpp"

namespace dvrdiff::workflow {

void check_output_extension(const std::string& flag, const std::string& path, const char* extension,
                            const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) return;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != extension)
    throw Error(ErrorKind::Usage, flag + " " + path + ": " + what + " (expected a name ending in " + extension + ")");
}

void make_parent_folders(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (parent.empty() || fs::exists(fs::symlink_status(parent, ec))) return;  // a dangling link too
  fs::create_directories(parent, ec);
  if (ec) throw Error(ErrorKind::Output, path + ": cannot create its folder " + parent.string() + ": " + ec.message());
}

}  // namespace dvrdiff::workflow
