// --max-memory: how much memory one frame's sample records may take (RenderOptions::
// max_record_bytes), for the commands that render with records (render --records, compare,
// study run, study accuracy).
#pragma once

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


// The rows of each band when a comparison renders an input's records band by band
// (RenderOptions::rows) instead of holding them whole: a multiple of kRowAlign and of the ray
// viewer's side-file bands, about a sixteenth of a 256-row frame's records at a time.
inline constexpr int kRecordBandRows = 16;
static_assert(kRecordBandRows % kRowAlign == 0);

// The error to report for `e`, thrown while rendering `what` (a spec or preset as the user
// named it) under `limit`: `what`, the engine's account and the flags that change it
// (`alpha_flag`: the flag that sets the opacity at which recording stops; empty: none).
Error record_limit_error(const RecordLimitError& e, const std::string& what, std::uint64_t limit,
                         const std::string& alpha_flag);

}  // namespace dvrdiff::workflow
