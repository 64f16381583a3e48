// The folders are the pipeline's rooms, and a room includes only rooms below it
// (docs/architecture.md): every #include "room/..." of every library source is checked
// against the order here, so a header pulled upward fails a test instead of a review.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;

// The rank of each room: a file may include its own room and any of a lower rank.
const std::map<std::string, int> kRank = {
    {"base", 0},     {"model", 1},  {"specs", 2},  {"filters", 3}, {"pipeline", 4},
    {"data", 5},     {"io", 5},     {"footprints", 5}, {"raycast", 6}, {"splat", 6},
    {"volpack", 6},  {"render", 7}, {"metrics", 8}, {"explain", 9}, {"workflow", 10},
    {"cli", 11},     {"python", 11},
};

TEST(Layering, EveryRoomIncludesOnlyRoomsBelowIt) {
  const fs::path root = DVRDIFF_SOURCE_DIR;
  const std::regex include(R"re(^\s*#\s*include\s*"([a-z_]+)/[^"]+")re");
  int files = 0, includes = 0;
  for (const auto& [room, rank] : kRank) {
    ASSERT_TRUE(fs::is_directory(root / room)) << room;
    for (const auto& entry : fs::recursive_directory_iterator(root / room)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".cpp" && ext != ".hpp" && ext != ".in") continue;
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const auto target = kRank.find(m[1].str());
        if (target == kRank.end()) continue;  // not one of our rooms (a system header)
        ++includes;
        EXPECT_TRUE(target->first == room || target->second < rank)
            << fs::relative(entry.path(), root).string() << ":" << number << " (" << room << ", rank " << rank
            << ") includes " << target->first << " (rank " << target->second << "): " << line;
      }
    }
  }
  EXPECT_GT(files, 150);
  EXPECT_GT(includes, 500);
  // No room is left out of the order: every top-level folder with library sources is ranked.
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || !fs::exists(entry.path() / "CMakeLists.txt")) continue;
    if (name == "tests" || name == "bench" || name == "fuzz" || name == "examples" || name.rfind("build", 0) == 0)
      continue;
    EXPECT_TRUE(kRank.count(name)) << name << "/ has a CMakeLists.txt and no rank here";
  }
}

}  // namespace
