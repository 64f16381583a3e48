#include "workflow/memory_limit.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace dvrdiff::workflow {

bool RecordBands::next(std::array<int, 2>& rows) const noexcept {
  if (at_ >= height_) return false;
  int n = kRecordBandRows;
  if (last_rows_ > 0) {
    const double fit = densest_ > 0 ? double(target_) / densest_ : double(height_);
    n = int(std::min({fit, double(last_rows_) * growth_, double(height_)}));
    n = std::max(kRecordBandRows, n / kRecordBandRows * kRecordBandRows);
  }
  rows = {at_, std::min(height_, at_ + n)};
  return true;
}

void RecordBands::done(std::size_t records) noexcept {
  std::array<int, 2> rows{};
  if (!next(rows)) return;
  const int n = rows[1] - rows[0];
  densest_ = std::max(densest_, double(records) * double(sizeof(SampleRecord)) / double(n));
  last_rows_ = n;
  at_ = rows[1];
  ++count_;
}

std::uint64_t default_record_limit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  std::uint64_t memory = pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page)
                                               : std::uint64_t(4) << 30;  // unknown: 4 GiB
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY && as.rlim_cur < memory)
    memory = as.rlim_cur;
  return memory / 2;
}

std::uint64_t parse_record_limit(const std::string& text) {
  if (text.empty()) return default_record_limit();
  if (text == "none") return 0;
  const auto bad = [&] {
    return Error(ErrorKind::Usage, "--max-memory '" + text +
                                       "' (expected a byte count with an optional suffix K, M, G or T, "
                                       "e.g. 512M or 2.5G, or 0 or none for no limit)");
  };
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(value) || value < 0 || text[0] == '-' || text[0] == '+' ||
      std::isspace(static_cast<unsigned char>(text[0])))
    throw bad();
  double scale = 1;
  const std::string suffix(end);
  if (suffix == "K" || suffix == "k" || suffix == "KiB") scale = 1024.0;
  else if (suffix == "M" || suffix == "MiB") scale = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "GiB") scale = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "TiB") scale = 1024.0 * 1024 * 1024 * 1024;
  else if (!suffix.empty() && suffix != "B") throw bad();
  const double bytes = std::floor(value * scale);
  if (bytes >= 18446744073709549568.0) throw bad();  // beyond 2^64
  if (value > 0 && bytes < 1) throw bad();           // "0.1" bytes: not a limit anyone means
  return std::uint64_t(bytes);
}

Error record_limit_error(const RecordLimitError& e, const std::string& what, std::uint64_t limit,
                         const std::string& alpha_flag) {
  return Error(ErrorKind::Input, what + ": " + e.what() + "; raise --max-memory (now " + format_bytes(limit) +
                                     "), " + (alpha_flag.empty() ? "" : "lower " + alpha_flag + ", ") + "or render fewer pixels");
}

}  // namespace dvrdiff::workflow
