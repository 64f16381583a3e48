#include "specs/spec_reads.hpp"

#include <algorithm>
#include <string>

namespace dvrdiff {
namespace {

constexpr ReadCondition kConditions[] = {
    {"color_lighting.equation", "color_lighting.integration", {"DISC", "CONST"}, false},
    {"color_lighting.opacity_correction", "color_lighting.integration", {"INTEG", "PREINT"}, false},
    {"classification.combine", "classification.surface.type", {"none", ""}, true},
    {"classification.gradient_scaling", "classification.surface.type", {"none", ""}, true},
    {"classification.gradient_scaling_target", "classification.surface.type", {"none", ""}, true},
};

}  // namespace

std::span<const ReadCondition> read_conditions() noexcept { return kConditions; }

const ReadCondition* read_condition(std::string_view path) noexcept {
  for (const ReadCondition& c : kConditions)
    if (path == c.item || (path.size() > c.item.size() && path.starts_with(c.item) && path[c.item.size()] == '.'))
      return &c;
  return nullptr;
}

bool spec_reads(const Json& spec, const ReadCondition& c) {
  const Json* r = find_dotted(spec, c.reader);
  if (!r || !r->is_string()) return true;
  const std::string value = r->get<std::string>();
  const bool listed = std::any_of(c.values.begin(), c.values.end(),
                                  [&](std::string_view v) { return !v.empty() && v == value; });
  return c.unless ? !listed : listed;
}

}  // namespace dvrdiff
