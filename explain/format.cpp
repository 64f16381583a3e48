// The text tables and the JSON of an explanation (docs/explain.md).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "explain/explain.hpp"

namespace dvrdiff::explain {
namespace {

std::string fixed(double v, int digits = 4) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string shown_value(const std::string& compact) { return compact.empty() ? "(absent)" : compact; }

std::string item_paths(const Group& g) {
  std::string s;
  for (const Item& i : g.items) s += (s.empty() ? "" : ", ") + i.path;
  return s;
}

Json value_or_null(const std::string& compact) { return compact.empty() ? Json(nullptr) : Json::parse(compact); }

Json optional_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

std::string method(const ExplainResult& r) {
  const std::size_t k = r.groups.size();
  if (r.exact) return "exact Shapley values over all " + std::to_string(std::size_t{1} << k) + " subsets";
  return "Shapley values sampled over " + std::to_string(r.permutations) + " permutations (± one standard error)";
}

}  // namespace

std::string format_text(const ExplainResult& r) {
  std::ostringstream o;
  o << r.groups.size() << " groups of differing items";
  if (r.initial_groups != r.groups.size()) o << " (" << r.initial_groups << " before merging)";
  o << "; " << method(r) << "; " << r.renders << " renders (budget " << r.budget << "), " << r.lookups
    << " values looked up; " << fixed(r.elapsed_ms / 1000.0, 2) << " s\n";
  for (const Merge& m : r.merged) {
    std::string switched, merged;
    for (const auto& s : m.switched) switched += (switched.empty() ? "" : ", ") + s;
    for (const auto& s : m.merged) merged += (merged.empty() ? "" : ", ") + s;
    o << "merged: A with {" << switched << "} switched to B does not resolve: " << m.message << "; merged {" << merged
      << "}\n";
  }
  o << "\ngroups (A -> B):\n";
  for (std::size_t g = 0; g < r.groups.size(); ++g)
    for (std::size_t i = 0; i < r.groups[g].items.size(); ++i) {
      const Item& item = r.groups[g].items[i];
      o << (i == 0 ? "  " + std::string(g + 1 < 10 ? " " : "") + std::to_string(g + 1) + "  " : "      ") << item.path
        << ": " << shown_value(item.a) << " -> " << shown_value(item.b) << "\n";
    }
  if (r.groups.empty()) o << "  none: A and B resolve to the same spec\n";
  for (const MetricResult& m : r.metrics) {
    o << "\n" << m.name << " (as a difference from A; total = " << m.name << "(B, A)";
    if (!m.defined) {
      o << "): " << m.undefined_reason << "\n";
      continue;
    }
    o << " = " << fixed(m.total) << ")\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-6s %12s %12s %22s %9s  %s\n", "group", "alone A", "alone B", "Shapley",
                  "share", "items");
    o << line;
    for (const GroupValue& gv : m.groups) {
      std::string shapley = fixed(gv.shapley);
      if (gv.error) shapley += " ± " + fixed(*gv.error);
      const std::string share = gv.share ? fixed(100.0 * *gv.share, 1) + "%" : "-";
      std::snprintf(line, sizeof line, "%-6zu %12s %12s %22s %9s  ", gv.group + 1, fixed(gv.alone_from_a).c_str(),
                    fixed(gv.alone_from_b).c_str(), shapley.c_str(), share.c_str());
      o << line << item_paths(r.groups[gv.group]) << "\n";
    }
    o << "interaction (total - sum of alone from A): " << fixed(m.interaction) << "\n";
    o << "total: " << fixed(m.total) << "\n";
  }
  o << "\nrenders: " << r.renders << " of a budget of " << r.budget << "\n";
  return o.str();
}

Json to_json(const ExplainResult& r) {
  Json j;
  j["method"] = r.exact ? "exact" : "sampled";
  j["permutations"] = r.exact ? Json(nullptr) : Json(r.permutations);
  j["initial_groups"] = r.initial_groups;
  Json groups = Json::array();
  for (std::size_t g = 0; g < r.groups.size(); ++g) {
    Json items = Json::array();
    for (const Item& i : r.groups[g].items) items.push_back({{"path", i.path}, {"a", value_or_null(i.a)}, {"b", value_or_null(i.b)}});
    groups.push_back({{"group", g + 1}, {"items", items}});
  }
  j["groups"] = groups;
  Json merged = Json::array();
  for (const Merge& m : r.merged)
    merged.push_back({{"switched", m.switched}, {"message", m.message}, {"merged", m.merged},
                      {"handled", "merged into one group"}});
  j["merged"] = merged;
  Json metrics = Json::object();
  for (const MetricResult& m : r.metrics) {
    Json mj;
    mj["defined"] = m.defined;
    if (!m.defined) {
      mj["undefined_reason"] = m.undefined_reason;
      mj["total"] = nullptr;
      mj["groups"] = Json::array();
      mj["interaction"] = nullptr;
      metrics[m.name] = mj;
      continue;
    }
    mj["total"] = m.total;
    Json gs = Json::array();
    for (const GroupValue& gv : m.groups) {
      Json g;
      g["group"] = gv.group + 1;
      Json items = Json::array();
      for (const Item& i : r.groups[gv.group].items) items.push_back(i.path);
      g["items"] = items;
      g["alone_from_a"] = gv.alone_from_a;
      g["alone_from_b"] = gv.alone_from_b;
      g["shapley"] = gv.shapley;
      g["share"] = optional_json(gv.share);
      if (gv.error) g["error"] = *gv.error;
      gs.push_back(g);
    }
    mj["groups"] = gs;
    mj["interaction"] = m.interaction;
    metrics[m.name] = mj;
  }
  j["metrics"] = metrics;
  Json path = Json::array();
  for (const PathStep& s : r.path) {
    Json sj;
    Json added = Json::array();
    for (std::size_t g : s.groups) added.push_back(g + 1);
    sj["groups"] = added;
    if (!s.invalid.empty()) sj["invalid"] = s.invalid;
    path.push_back(sj);
  }
  j["path"] = path;
  j["renders"] = r.renders;
  j["lookups"] = r.lookups;
  j["budget"] = r.budget;
  j["elapsed_ms"] = r.elapsed_ms;
  return j;
}

}  // namespace dvrdiff::explain
