#include "core/spec_reads.hpp"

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

const Json* find(const Json& j, std::string_view path) {
  const Json* at = &j;
  while (!path.empty()) {
    const std::size_t dot = path.find('.');
    const std::string part(path.substr(0, dot));
    if (!at->is_object()) return nullptr;
    const auto it = at->find(part);
    if (it == at->end()) return nullptr;
    at = &*it;
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
  }
  return at;
}

}  // namespace

std::span<const ReadCondition> read_conditions() noexcept { return kConditions; }

const ReadCondition* read_condition(std::string_view path) noexcept {
  for (const ReadCondition& c : kConditions)
    if (path == c.item || (path.size() > c.item.size() && path.starts_with(c.item) && path[c.item.size()] == '.'))
      return &c;
  return nullptr;
}

bool spec_reads(const Json& spec, const ReadCondition& c) {
  const Json* r = find(spec, c.reader);
  if (!r || !r->is_string()) return true;
  const std::string value = r->get<std::string>();
  const bool listed = std::any_of(c.values.begin(), c.values.end(),
                                  [&](std::string_view v) { return !v.empty() && v == value; });
  return c.unless ? !listed : listed;
}

}  // namespace dvrdiff
