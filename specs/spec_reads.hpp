// Spec items that the renderers read only under some values of another item: the AS/NAS
// equation only where a sample is composited as it is (DISC, CONST), the opacity correction
// only where an interval's length enters (INTEG, PREINT), and the ways a surface
// classification is combined and scaled only where there is a surface. One table for
// everything that asks "does this spec use that item?": the comparison's meaning-changing
// items (metrics/report.cpp) and the grouping of `dvrdiff explain` (explain/groups.cpp),
// which switches such an item together with the item it depends on, so that no intermediate
// spec holds an item that only one side's setting reads.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "base/json_reader.hpp"

namespace dvrdiff {

struct ReadCondition {
  std::string_view item;    // a spec path; an object path covers every key under it
  std::string_view reader;  // the path of the (string-valued) item that decides
  std::array<std::string_view, 2> values;  // the reader's values (empty: unused)
  bool unless = false;      // read unless the reader is one of `values` (else: only then)
};

std::span<const ReadCondition> read_conditions() noexcept;
// The condition on `path` or on an object holding it; null when the item is always read.
const ReadCondition* read_condition(std::string_view path) noexcept;
// Whether a spec (as to_json gives it) reads the condition's item. A spec without the
// reader counts as reading it (nothing says otherwise).
bool spec_reads(const Json& spec, const ReadCondition& c);

}  // namespace dvrdiff
