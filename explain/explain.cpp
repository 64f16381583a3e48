// explain(): plans the intermediate specs (merging groups whose intermediates do not
// resolve), renders each distinct spec once, and computes each group's effects alone and
// its Shapley value, exactly over every subset or by permutation sampling within the budget.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "base/error.hpp"
#include "specs/spec_json.hpp"
#include "explain/explain.hpp"
#include "explain/explain_impl.hpp"
#include "render/renderer.hpp"

namespace dvrdiff::explain {
namespace {

using Mask = std::uint64_t;

// A spec of the plan, resolved once: its dump_spec text is the cache key.
struct Resolved {
  bool ok = false;
  std::string message;  // the Spec error when not ok
  std::string key;
  std::optional<Spec> spec;
};

class Resolver {
 public:
  Resolver(const Spec& a, const Spec& b, const std::vector<Group>& groups) : a_(a), b_(b), groups_(groups) {}
  const Resolved& operator()(Mask m) {
    auto [it, added] = memo_.try_emplace(m);
    if (!added) return it->second;
    Resolved& r = it->second;
    try {
      r.spec = switched_spec(a_, b_, groups_, m);
      r.key = dump_spec(*r.spec);
      r.ok = true;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::Spec) throw;
      r.message = e.what();
    }
    return r;
  }

 private:
  const Spec &a_, &b_;
  const std::vector<Group>& groups_;
  std::map<Mask, Resolved> memo_;
};

std::vector<std::string> labels(const std::vector<Group>& groups, Mask m) {
  std::vector<std::string> out;
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (m >> g & 1u) out.push_back(groups[g].label());
  return out;
}

// The groups an error message names (one of their item paths, or a path inside or above one).
Mask mentioned(const std::vector<Group>& groups, const std::string& message) {
  std::vector<std::string> tokens;
  std::string t;
  for (char c : message + " ") {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.') {
      t += c;
    } else {
      while (!t.empty() && t.back() == '.') t.pop_back();
      if (t.find('.') != std::string::npos) tokens.push_back(t);
      t.clear();
    }
  }
  Mask m = 0;
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (const Item& item : groups[g].items)
      for (const auto& token : tokens)
        if (token == item.path || token.starts_with(item.path + ".") || item.path.starts_with(token + "."))
          m |= Mask{1} << g;
  return m;
}

std::vector<Group> merge_groups(const std::vector<Group>& groups, Mask m) {
  std::vector<Group> out;
  Group merged;
  bool placed = false;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (m >> g & 1u) {
      merged.items.insert(merged.items.end(), groups[g].items.begin(), groups[g].items.end());
      if (!placed) {
        out.emplace_back();
        placed = true;
      }
    } else {
      out.push_back(groups[g]);
    }
  }
  const auto first = static_cast<std::size_t>(std::countr_zero(m));
  out[first] = std::move(merged);
  return out;
}

// Which groups to merge because the spec with `m` switched does not resolve: the groups the
// message names when they lie on both sides of the switch; else a group whose toggling makes
// it resolve, with the smaller side of the switch; else everything.
Mask groups_to_merge(const std::vector<Group>& groups, Mask m, const std::string& message, Resolver& resolve) {
  const std::size_t k = groups.size();
  const Mask all = (Mask{1} << k) - 1;
  const Mask named = mentioned(groups, message);
  if ((named & m) && (named & ~m & all)) return named;
  const Mask side = std::popcount(m) <= std::popcount(all & ~m) ? m : (all & ~m);
  for (std::size_t h = 0; h < k; ++h) {
    const Mask toggled = m ^ (Mask{1} << h);
    if (resolve(toggled).ok) {
      const Mask merge = side | (Mask{1} << h) | named;
      if (std::popcount(merge) >= 2) return merge;
    }
  }
  const Mask merge = side | named;
  return std::popcount(merge) >= 2 ? merge : all;
}

struct Plan {
  std::vector<Group> groups;
  std::vector<Merge> merged;
  bool exact = true;
  std::vector<std::vector<std::size_t>> permutations;  // sampled
  std::vector<Mask> masks;  // every subset whose value is needed
};

void add_mask(std::vector<Mask>& masks, std::set<Mask>& seen, Mask m) {
  if (seen.insert(m).second) masks.push_back(m);
}

Plan make_plan(const Spec& a, const Spec& b, const ExplainOptions& options) {
  Plan plan;
  plan.groups = difference_groups(a, b);
  if (plan.groups.size() > 62)
    throw Error(ErrorKind::Usage, std::to_string(plan.groups.size()) + " groups of differing items (expected at most 62)");
  for (;;) {
    Resolver resolve(a, b, plan.groups);
    const std::size_t k = plan.groups.size();
    const Mask all = k == 0 ? 0 : (Mask{1} << k) - 1;
    plan.exact = k <= static_cast<std::size_t>(std::max(options.max_exact_groups, 1)) &&
                 (Mask{1} << k) <= options.budget;
    if (k <= 1) plan.exact = true;
    std::vector<Mask> masks;
    std::set<Mask> seen;
    add_mask(masks, seen, 0);
    add_mask(masks, seen, all);
    for (std::size_t g = 0; g < k; ++g) add_mask(masks, seen, all & ~(Mask{1} << g));
    for (std::size_t g = 0; g < k; ++g) add_mask(masks, seen, Mask{1} << g);
    if (plan.exact)
      for (Mask m = 0; m <= all && k > 0; ++m) add_mask(masks, seen, m);
    std::optional<Mask> invalid;
    for (Mask m : masks)
      if (!resolve(m).ok) {
        invalid = m;
        break;
      }
    plan.permutations.clear();
    if (!invalid && !plan.exact) {
      std::set<std::string> keys;
      for (Mask m : masks) keys.insert(resolve(m).key);
      if (keys.size() > options.budget)
        throw Error(ErrorKind::Usage, "--budget " + std::to_string(options.budget) + ": the effects alone of " +
                                          std::to_string(k) + " groups need " + std::to_string(keys.size()) +
                                          " renders (expected a budget of at least that)");
      std::mt19937_64 random(options.seed);
      std::vector<std::size_t> order(k);
      std::size_t needed_for_two = 0;
      while (plan.permutations.size() < options.max_permutations && !invalid) {
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::shuffle(order.begin(), order.end(), random);
        std::vector<Mask> prefixes;
        std::set<std::string> fresh;
        Mask prefix = 0;
        for (std::size_t i = 0; i + 1 < k; ++i) {
          prefix |= Mask{1} << order[i];
          const Resolved& r = resolve(prefix);
          if (!r.ok) {
            invalid = prefix;
            break;
          }
          prefixes.push_back(prefix);
          if (!keys.count(r.key)) fresh.insert(r.key);
        }
        if (invalid) break;
        if (keys.size() + fresh.size() > options.budget) {
          if (plan.permutations.size() < 2) needed_for_two = keys.size() + fresh.size();
          break;
        }
        for (Mask m : prefixes) {
          keys.insert(resolve(m).key);
          add_mask(masks, seen, m);
        }
        plan.permutations.push_back(order);
      }
      if (!invalid && plan.permutations.size() < 2)
        throw Error(ErrorKind::Usage, "--budget " + std::to_string(options.budget) +
                                          ": too small for sampled Shapley values over " + std::to_string(k) +
                                          " groups (two permutations need at least " +
                                          std::to_string(needed_for_two + (plan.permutations.empty() ? k - 1 : 0)) +
                                          " renders)");
    }
    if (invalid) {
      const Mask merge = groups_to_merge(plan.groups, *invalid, resolve(*invalid).message, resolve);
      plan.merged.push_back({labels(plan.groups, *invalid), resolve(*invalid).message, labels(plan.groups, merge)});
      plan.groups = merge_groups(plan.groups, merge);
      continue;
    }
    plan.masks = std::move(masks);
    return plan;
  }
}

}  // namespace

ExplainResult explain(const Spec& a, const Spec& b, const ExplainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<MetricSpec> metrics = parse_metrics(options.metrics);
  ExplainResult result;
  result.initial_groups = difference_groups(a, b).size();
  Plan plan = make_plan(a, b, options);
  result.groups = plan.groups;
  result.merged = plan.merged;
  result.exact = plan.exact;
  result.permutations = plan.permutations.size();
  result.budget = options.budget;
  const std::size_t k = plan.groups.size();
  const Mask all = k == 0 ? 0 : (Mask{1} << k) - 1;

  Resolver resolve(a, b, plan.groups);
  Evaluator evaluate(metrics, options, resolve(0).key, *resolve(0).spec, resolve(all).key, *resolve(all).spec);
  std::set<std::string> planned;
  for (Mask m : plan.masks) planned.insert(resolve(m).key);
  evaluate.planned = planned.size();
  std::set<Mask> complements;
  for (std::size_t g = 0; g < k; ++g) complements.insert(all & ~(Mask{1} << g));
  std::map<Mask, const Values*> values;
  for (Mask m : plan.masks) {
    const Resolved& r = resolve(m);
    values[m] = &evaluate(r.key, *r.spec, complements.count(m) > 0);
  }

  result.metrics = shapley_values(metrics, plan.groups.size(), plan.exact, plan.permutations, values);

  // The path from A to B adding groups by decreasing share of the first metric.
  std::vector<std::size_t> order;
  if (!result.metrics.empty())
    for (const auto& gv : result.metrics.front().groups) order.push_back(gv.group);
  Mask prefix = 0;
  for (std::size_t i = 0; i <= order.size(); ++i) {
    if (i > 0) prefix |= Mask{1} << order[i - 1];
    PathStep step;
    for (std::size_t j = 0; j < i; ++j) step.groups.push_back(order[j]);
    const Resolved& r = resolve(prefix);
    if (r.ok) {
      step.spec_json = r.key;
      if (options.keep_images) step.image = evaluate(r.key, *r.spec, false).image;
    } else {
      step.invalid = r.message;
    }
    result.path.push_back(std::move(step));
  }
  result.renders = evaluate.renders;
  result.lookups = evaluate.lookups;
  result.spec_a_json = resolve(0).key;
  result.spec_b_json = resolve(all).key;
  result.image_a = evaluate.image_a();
  result.image_b = evaluate.image_b();
  for (int c = 0; c < 3; ++c) {
    result.background_a[c] = static_cast<float>(resolve(0).spec->scene.background[c]);
    result.background_b[c] = static_cast<float>(resolve(all).spec->scene.background[c]);
  }
  result.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace dvrdiff::explain
