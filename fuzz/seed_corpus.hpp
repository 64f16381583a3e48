// What make_seeds writes with: a folder of numbered seed files, and a libFuzzer dictionary
// (one quoted word per line, with non-printable bytes as \xNN).
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace dvrdiff::fuzz {

namespace fs = std::filesystem;

class Corpus {
 public:
  explicit Corpus(const fs::path& dir) : dir_(dir) { fs::create_directories(dir); }
  void add(const std::string& bytes) {
    char name[32];
    std::snprintf(name, sizeof name, "seed-%03d", n_++);
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }
  int size() const { return n_; }

 private:
  fs::path dir_;
  int n_ = 0;
};

inline void write_dict(const fs::path& path, const std::set<std::string>& words) {
  std::ofstream out(path);
  for (const std::string& word : words) {
    out << '"';
    for (const char c : word) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out << '\\' << c;
      } else if (u < 0x20 || u >= 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02X", u);
        out << hex;
      } else {
        out << c;
      }
    }
    out << "\"\n";
  }
}

}  // namespace dvrdiff::fuzz
