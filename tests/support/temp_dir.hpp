// A fresh directory for one test under the system's temporary directory, removed with
// everything in it when the test is done. The name holds a prefix, the process id, a
// counter and the running test's name, so parallel test processes and tests never share one.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dvrdiff::test {

class TempDir {
 public:
  explicit TempDir(std::string_view prefix = "dvrdiff-test", std::string_view tag = "") {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of + here.
    std::string name(prefix);
    for (const std::string& part : {std::to_string(::getpid()), std::to_string(counter++),
                                    std::string(info ? info->test_suite_name() : "x"),
                                    std::string(info ? info->name() : ""), std::string(tag)})
      if (!part.empty()) {
        name += '-';
        name += part;
      }
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    // A test may have taken write permission away to provoke a failure.
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add,
                                 ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }
  // The path of `name` inside, as a string (for command lines).
  std::string str(std::string_view name = "") const { return (name.empty() ? path_ : path_ / name).string(); }
  // Writes `text` to the file `name` inside; its path in single quotes, for a command line.
  std::string write(std::string_view name, std::string_view text) const {
    std::ofstream(path_ / name) << text;
    std::string quoted = "'";  // appended, not "'" + ...: GCC 12's -Wrestrict false positive
    quoted += (path_ / name).string();
    quoted += "'";
    return quoted;
  }
  // The names of the entries directly inside, sorted.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace dvrdiff::test
