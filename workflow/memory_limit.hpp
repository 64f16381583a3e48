// --max-memory: how much memory one frame's sample records may take (RenderOptions::
// max_record_bytes), for the commands that render with records (render --records, compare,
// study run, study accuracy).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>


#include "model/frame.hpp"
#include "model/sample_records.hpp"

namespace dvrdiff::workflow {

// The limit when --max-memory is not given: half of the physical memory, or half of the
// address-space limit (ulimit -v) when that is lower.
std::uint64_t default_record_limit();

// "--max-memory TEXT" in bytes: a number with an optional binary suffix K, M, G or T (KiB,
// MiB, ...; "1.5G" too), "0" or "none" for no limit, empty for default_record_limit().
// Anything else is a Usage error naming the value and what is expected.
std::uint64_t parse_record_limit(const std::string& text);


// The bands of image rows in which a comparison renders an input's records (RenderOptions::
// rows) instead of holding them whole. Each band is a multiple of kRecordBandRows rows (of
// kRowAlign, and of the ray viewer's side-file bands) sized to hold about `target` bytes of
// records, estimated from the densest band so far (records per row), and at most `growth`
// times the rows of the band before: a frame of few records takes few bands (each band sets
// up again what does not come from the volume alone), a frame of many takes many. The bands
// depend only on the record counts, which are deterministic.
inline constexpr int kRecordBandRows = 16;
static_assert(kRecordBandRows % kRowAlign == 0);
inline constexpr std::uint64_t kRecordBandBytes = std::uint64_t(64) << 20;

class RecordBands {
 public:
  explicit RecordBands(int height, std::uint64_t target = kRecordBandBytes, int growth = 4) noexcept
      : height_(height), target_(target), growth_(growth) {}
  // The next band's rows, [rows[0], rows[1]); false when every row is done.
  bool next(std::array<int, 2>& rows) const noexcept;
  // The band just given holds `records` records.
  void done(std::size_t records) noexcept;
  int count() const noexcept { return count_; }  // bands done

 private:
  int height_;
  std::uint64_t target_;
  int growth_;
  int at_ = 0, last_rows_ = 0, count_ = 0;
  double densest_ = 0;  // bytes per row
};

// Renders `options` band by band (RecordBands over `height` rows): render(o) with o.rows set
// to each band, then take(frame, rows) while the band's frame is held; returns the bands.
template <class Render, class Take>
int for_each_record_band(int height, RenderOptions options, Render&& render, Take&& take) {
  RecordBands bands(height);
  while (bands.next(options.rows)) {
    Frame f = render(options);
    take(f, options.rows);
    bands.done(f.records ? f.records->total() : 0);
  }
  return bands.count();
}

// The error to report for `e`, thrown while rendering `what` (a spec or preset as the user
// named it) under `limit`: `what`, the engine's account and the flags that change it
// (`alpha_flag`: the flag that sets the opacity at which recording stops; empty: none).
Error record_limit_error(const RecordLimitError& e, const std::string& what, std::uint64_t limit,
                         const std::string& alpha_flag);

}  // namespace dvrdiff::workflow
