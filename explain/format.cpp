// The text tables and the JSON of an explanation (docs/explain.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "explain/explain.hpp"
#include "metrics/report.hpp"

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

using metrics::html_escape;

// One metric's Shapley values as horizontal bars (with ± one standard error when sampled)
// about a zero line, on a scale that holds the largest |value| and the total (dashed).
std::string shapley_bars(const ExplainResult& r, const MetricResult& m) {
  const int W = 720, L = 260, R = 20, row = 22, top = 24;
  const int H = top + row * int(m.groups.size()) + 24;
  double scale = std::abs(m.total);
  for (const GroupValue& gv : m.groups) scale = std::max(scale, std::abs(gv.shapley) + gv.error.value_or(0.0));
  if (!(scale > 0)) scale = 1;
  const double zero = L + 0.5 * (W - L - R), half = 0.5 * (W - L - R);
  auto X = [&](double v) { return zero + v / scale * half; };
  std::ostringstream o;
  o << "<svg class=\"bars\" width=\"" << W << "\" height=\"" << H << "\" role=\"img\" aria-label=\"Shapley values of "
    << html_escape(m.name) << "\">";
  o << "<line x1=\"" << zero << "\" x2=\"" << zero << "\" y1=\"" << top - 6 << "\" y2=\"" << H - 18
    << "\" stroke=\"#666\"/>";
  o << "<line class=\"total\" x1=\"" << X(m.total) << "\" x2=\"" << X(m.total) << "\" y1=\"" << top - 6 << "\" y2=\""
    << H - 18 << "\" stroke=\"#d62728\" stroke-dasharray=\"4 3\"/>";
  o << "<text x=\"" << X(m.total) << "\" y=\"" << top - 10 << "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#d62728\">total "
    << fixed(m.total, 3) << "</text>";
  int y = top;
  for (const GroupValue& gv : m.groups) {
    const double x0 = std::min(X(0), X(gv.shapley)), x1 = std::max(X(0), X(gv.shapley));
    std::string label = std::to_string(gv.group + 1) + "  " + r.groups[gv.group].label();
    if (label.size() > 40) label = label.substr(0, 39) + "…";
    o << "<text x=\"" << L - 8 << "\" y=\"" << y + 14 << "\" font-size=\"12\" text-anchor=\"end\">" << html_escape(label)
      << "</text>";
    o << "<rect class=\"bar\" x=\"" << x0 << "\" y=\"" << y + 3 << "\" width=\"" << std::max(1.0, x1 - x0)
      << "\" height=\"" << row - 6 << "\" fill=\"" << (gv.shapley < 0 ? "#1f77b4" : "#ff7f0e") << "\"><title>"
      << html_escape(fixed(gv.shapley)) << "</title></rect>";
    if (gv.error) {
      const double e0 = X(gv.shapley - *gv.error), e1 = X(gv.shapley + *gv.error), ym = y + row / 2.0;
      o << "<line x1=\"" << e0 << "\" x2=\"" << e1 << "\" y1=\"" << ym << "\" y2=\"" << ym << "\" stroke=\"#333\"/>";
    }
    y += row;
  }
  o << "<text x=\"" << L << "\" y=\"" << H - 4 << "\" font-size=\"10\">" << fixed(-scale, 3) << "</text>";
  o << "<text x=\"" << W - R << "\" y=\"" << H - 4 << "\" font-size=\"10\" text-anchor=\"end\">" << fixed(scale, 3)
    << "</text></svg>";
  return o.str();
}

}  // namespace

std::string format_html(const ExplainResult& r, const std::string& title, const std::vector<std::string>& path_pngs) {
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>" << html_escape(title) << "</title><style>"
       "body{font-family:sans-serif;margin:1.5em;max-width:1100px}table{border-collapse:collapse;margin:.5em 0}"
       "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}td.items{text-align:left}"
       "figure{display:inline-block;margin:0 6px 6px 0;text-align:center;font-size:11px;max-width:140px}"
       "figure img{width:128px;image-rendering:pixelated;border:1px solid #999}.warn{background:#fff3cd;padding:4px}"
       "</style></head><body>\n<h1>" << html_escape(title) << "</h1>\n<p>" << r.groups.size()
    << " groups of differing items";
  if (r.initial_groups != r.groups.size()) h << " (" << r.initial_groups << " before merging)";
  h << "; " << html_escape(method(r)) << "; " << r.renders << " renders (budget " << r.budget << ").</p>\n";
  for (const Merge& m : r.merged) {
    std::string merged;
    for (const auto& s : m.merged) merged += (merged.empty() ? "" : ", ") + s;
    h << "<p class=\"warn\">merged {" << html_escape(merged) << "}: " << html_escape(m.message) << "</p>\n";
  }
  h << "<h2>Groups (A &rarr; B)</h2><table><tr><th>group</th><th>item</th><th>A</th><th>B</th></tr>";
  for (std::size_t g = 0; g < r.groups.size(); ++g)
    for (const Item& item : r.groups[g].items)
      h << "<tr><td>" << g + 1 << "</td><td class=\"items\">" << html_escape(item.path) << "</td><td class=\"items\">"
        << html_escape(shown_value(item.a)) << "</td><td class=\"items\">" << html_escape(shown_value(item.b))
        << "</td></tr>";
  h << "</table>\n";
  for (const MetricResult& m : r.metrics) {
    h << "<h2>" << html_escape(m.name) << "</h2>\n";
    if (!m.defined) {
      h << "<p class=\"warn\">undefined: " << html_escape(m.undefined_reason) << "</p>\n";
      continue;
    }
    h << "<p>Shapley value of each group (a difference from A; they add up to the total, "
      << html_escape(fixed(m.total)) << "); interaction (total &minus; the effects alone from A): "
      << html_escape(fixed(m.interaction)) << ".</p>\n" << shapley_bars(r, m) << "\n";
    h << "<table><tr><th>group</th><th>alone from A</th><th>alone from B</th><th>Shapley</th><th>share</th>"
         "<th>items</th></tr>";
    for (const GroupValue& gv : m.groups) {
      std::string shapley = fixed(gv.shapley);
      if (gv.error) shapley += " ± " + fixed(*gv.error);
      h << "<tr><td>" << gv.group + 1 << "</td><td>" << fixed(gv.alone_from_a) << "</td><td>" << fixed(gv.alone_from_b)
        << "</td><td>" << html_escape(shapley) << "</td><td>" << (gv.share ? fixed(100.0 * *gv.share, 1) + " %" : "-")
        << "</td><td class=\"items\">" << html_escape(item_paths(r.groups[gv.group])) << "</td></tr>";
    }
    h << "</table>\n";
  }
  h << "<h2>From A to B</h2><p>The groups switched one after another, in order of decreasing share of "
    << html_escape(r.metrics.empty() ? std::string("the first metric") : r.metrics.front().name) << ".</p><div class=\"path\">";
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const PathStep& step = r.path[i];
    std::string caption = i == 0 ? "A" : i + 1 == r.path.size() ? "B" : "+ group " + std::to_string(step.groups.back() + 1);
    h << "<figure>";
    if (i < path_pngs.size() && !path_pngs[i].empty())
      h << "<img src=\"" << html_escape(path_pngs[i]) << "\" alt=\"" << html_escape(caption) << "\">";
    else if (!step.invalid.empty())
      h << "<p class=\"warn\">" << html_escape(step.invalid) << "</p>";
    h << "<figcaption>" << html_escape(caption) << "</figcaption></figure>";
  }
  h << "</div>\n</body></html>\n";
  return h.str();
}

std::vector<std::size_t> carrying(const MetricResult& m, double fraction) {
  if (!m.defined || !(m.total != 0)) return {};
  std::vector<std::size_t> out;
  double sum = 0;
  for (const GroupValue& gv : m.groups) {
    out.push_back(gv.group);
    sum += gv.shapley;
    if (m.total > 0 ? sum >= fraction * m.total : sum <= fraction * m.total) return out;
  }
  return {};
}

namespace {
// "group 2 (classification.surface.type + 3 more)", for the carrying line.
std::string carrying_text(const ExplainResult& r, const MetricResult& m) {
  const std::vector<std::size_t> c = carrying(m);
  if (c.empty())
    return m.total == 0 ? "nothing to carry: the total is 0"
                        : "no few groups carry 90 % of it: the largest Shapley values have opposite signs";
  std::string s = c.size() == 1 ? "carried to 90 % by group " : "carried to 90 % by groups ";
  for (std::size_t i = 0; i < c.size(); ++i)
    s += (i ? ", " : "") + std::to_string(c[i] + 1) + " (" + r.groups[c[i]].label() + ")";
  return s;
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
    o << "total: " << fixed(m.total) << "; " << carrying_text(r, m) << "\n";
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
      mj["carry_90"] = nullptr;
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
    // The fewest groups (by decreasing share) carrying 90 % of the total; null when none.
    const std::vector<std::size_t> c = carrying(m);
    if (c.empty()) {
      mj["carry_90"] = nullptr;
    } else {
      Json cj = Json::array();
      for (std::size_t g : c) cj.push_back(g + 1);
      mj["carry_90"] = cj;
    }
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
