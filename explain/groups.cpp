// The items that differ between two resolved specs, grouped so that each group switches
// alone: a variant selector takes the keys that exist only under one of its variants, an item
// only one side reads (specs/spec_reads.hpp) goes with the item that decides it, an item that
// is an object on one side and a value on the other switches whole, and a volume given a new
// generator or file switches whole (as merge_spec_patch replaces it).
#include <algorithm>
#include <map>
#include <string_view>
#include <vector>

#include "specs/spec_json.hpp"
#include "specs/spec_reads.hpp"
#include "explain/explain.hpp"

namespace dvrdiff::explain {
namespace {

// The objects whose variant one key selects (spec_variants() in specs/spec_json.hpp, which
// merge_spec_patch follows), and algorithm, whose engine selects the engine's own keys.
struct Selector {
  std::string_view parent, key;
};
const std::vector<Selector>& selectors() {
  static const std::vector<Selector> all = [] {
    std::vector<Selector> s;
    for (const SpecVariant& v : spec_variants()) s.push_back({v.path, v.key});
    s.push_back({"algorithm", "engine"});
    return s;
  }();
  return all;
}
constexpr std::string_view kPresetPath = "algorithm.preset";
constexpr std::string_view kVolumePath = "scene.volume";

Json::json_pointer pointer(const std::string& path) {
  std::string p;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    p.push_back('/');
    p.append(path, start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return Json::json_pointer(p);
}

const Json* at(const Json& j, const std::string& path) {
  const auto ptr = pointer(path);
  return j.contains(ptr) ? &j.at(ptr) : nullptr;
}

std::string parent_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

// Objects are walked, everything else (arrays included) is one item.
void flatten(const Json& j, const std::string& prefix, std::vector<std::string>& paths) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), paths);
  } else {
    paths.push_back(prefix);
  }
}

std::string compact(const Json* j) { return j ? json_dump(*j) : std::string(); }

Json stripped(const Spec& s) {
  Json j = to_json(s);
  j["algorithm"]["preset"] = nullptr;
  return j;
}

// Which group a differing path belongs to, and the item it contributes (a path, or an
// object switched whole).
std::pair<std::string, std::string> group_key(const std::string& path, const Json& a, const Json& b) {
  // The shallowest prefix that is an object on one side and not on the other: switched whole.
  for (std::size_t dot = path.find('.'); ; dot = path.find('.', dot + 1)) {
    const std::string prefix = path.substr(0, dot);
    const Json* pa = at(a, prefix);
    const Json* pb = at(b, prefix);
    if (pa && pb && pa->is_object() != pb->is_object()) return {"whole:" + prefix, prefix};
    if (dot == std::string::npos) break;
  }
  if (path.starts_with(std::string(kVolumePath) + ".")) {
    const std::string v(kVolumePath);
    for (const char* key : {"generator", "file"})
      if (compact(at(a, v + "." + key)) != compact(at(b, v + "." + key))) return {"whole:" + v, v};
  }
  // An item one side does not read (specs/spec_reads.hpp) switches with the item that
  // decides whether it is read, when that differs: alone it would be read on one side only,
  // an intermediate no renderer of either kind makes.
  for (const ReadCondition& c : read_conditions()) {
    const std::string reader(c.reader);
    if (path == reader) return {"selector:" + reader, path};
  }
  if (const ReadCondition* c = read_condition(path)) {
    const std::string reader(c->reader);
    if (compact(at(a, reader)) != compact(at(b, reader)) && !(spec_reads(a, *c) && spec_reads(b, *c)))
      return {"selector:" + reader, path};
  }
  const std::string parent = parent_of(path);
  for (const Selector& s : selectors()) {
    const std::string selector = std::string(s.parent) + "." + std::string(s.key);
    if (path == selector) return {"selector:" + selector, path};
    const bool one_side = !at(a, path) || !at(b, path);
    if (one_side && parent == s.parent && compact(at(a, selector)) != compact(at(b, selector)))
      return {"selector:" + selector, path};
  }
  return {"item:" + path, path};
}

}  // namespace

std::string Group::label() const {
  if (items.empty()) return "(none)";
  std::string s = items.front().path;
  if (items.size() > 1) s += " + " + std::to_string(items.size() - 1) + " more";
  return s;
}

std::vector<Group> difference_groups(const Spec& spec_a, const Spec& spec_b) {
  const Json a = stripped(spec_a), b = stripped(spec_b);
  std::vector<std::string> paths;
  flatten(a, "", paths);
  std::vector<std::string> paths_b;
  flatten(b, "", paths_b);
  for (const auto& p : paths_b)
    if (std::find(paths.begin(), paths.end(), p) == paths.end()) paths.push_back(p);

  std::vector<Group> groups;
  std::map<std::string, std::size_t> index;  // group key -> groups[]
  for (const auto& path : paths) {
    if (path == kPresetPath) continue;
    if (compact(at(a, path)) == compact(at(b, path))) continue;
    const auto [key, item] = group_key(path, a, b);
    auto [it, added] = index.emplace(key, groups.size());
    if (added) groups.emplace_back();
    Group& g = groups[it->second];
    const bool known = std::any_of(g.items.begin(), g.items.end(), [&](const Item& i) { return i.path == item; });
    if (!known) g.items.push_back({item, compact(at(a, item)), compact(at(b, item))});
  }
  // Within a selector group, the selector first.
  for (Group& g : groups)
    std::stable_partition(g.items.begin(), g.items.end(), [&](const Item& i) {
      return std::any_of(selectors().begin(), selectors().end(), [&](const Selector& s) {
        return i.path == std::string(s.parent) + "." + std::string(s.key);
      });
    });
  return groups;
}

Json switched_json(const Spec& spec_a, const Spec& spec_b, const std::vector<Group>& groups,
                   std::uint64_t subset) {
  Json j = stripped(spec_a);
  const Json b = stripped(spec_b);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (!(subset >> g & 1u)) continue;
    for (const Item& item : groups[g].items) {
      const auto ptr = pointer(item.path);
      if (b.contains(ptr)) {
        j[ptr] = b.at(ptr);
      } else if (j.contains(ptr)) {
        j.at(ptr.parent_pointer()).erase(ptr.back());
      }
    }
  }
  return j;
}

Spec switched_spec(const Spec& a, const Spec& b, const std::vector<Group>& groups, std::uint64_t subset) {
  return spec_from_json(switched_json(a, b, groups, subset));
}

}  // namespace dvrdiff::explain
