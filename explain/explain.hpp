// Which spec items make two renderings differ, and how much of the difference each carries:
// the items that differ between specs A and B are grouped so that each group can be switched
// alone, and each group gets its effect alone (from A and from B) and its Shapley value
// (Shapley 1953) under the value function v(S) = m(render(A with the groups S set to B's
// values), render(A)), for image-level and data-level metrics m. docs/explain.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <filesystem>
#include <string>
#include <vector>

#include "model/image.hpp"
#include "base/json_reader.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::explain {

// One spec item that differs: its key path ("reconstruction.sampling.step", or an object
// switched whole such as "color_lighting.lighting") and its compact JSON on each side,
// empty when the item does not exist on that side.
struct Item {
  std::string path;
  std::string a, b;
};

// Items that switch together: one item, or a variant selector with the keys that exist only
// under one of its variants (algorithm.engine with the engine's own keys), or items merged
// because switching them apart gives a spec that does not resolve.
struct Group {
  std::vector<Item> items;
  std::string label() const;  // the first item's path, "+ N more" when there are more
};

// The difference of two resolved specs, grouped (no validity check yet; explain() merges).
// algorithm.preset is a label and never a difference.
std::vector<Group> difference_groups(const Spec& a, const Spec& b);

// A's spec JSON with the groups whose bit is set in `subset` switched to B's values (an
// item B lacks is removed), algorithm.preset cleared. Resolving it may throw a Spec error.
Json switched_json(const Spec& a, const Spec& b, const std::vector<Group>& groups, std::uint64_t subset);
Spec switched_spec(const Spec& a, const Spec& b, const std::vector<Group>& groups, std::uint64_t subset);

// An intermediate spec that did not resolve, and what was done about it.
struct Merge {
  std::vector<std::string> switched;  // the groups set to B's values in that spec (labels)
  std::string message;                // the Spec error
  std::vector<std::string> merged;    // the groups merged into one because of it (labels)
};

// The metric names explain() accepts: "<channel>.<mae|rmse>" with channel r, g, b, a or grey
// (image level, 0-255 scale), "nsd.<alpha>" (mean |NSD| over the pixels both reach alpha)
// and "corr.<alpha>" (1 - MeanCorr of grey), alpha in (0, 1].
std::string metric_syntax();
// Throws a Usage error naming `name` when it is not one of them.
void check_metric(const std::string& name);

struct ExplainOptions {
  std::vector<std::string> metrics{"grey.mae", "nsd.0.95"};
  std::size_t budget = 256;     // the most renders (distinct resolved specs), A and B included
  int max_exact_groups = 8;     // exact Shapley when k <= this and 2^k <= budget
  std::size_t max_permutations = 2000;  // sampled Shapley: at most this many permutations
  std::uint64_t seed = 1;       // of the permutation sampling
  int threads = 0;              // render and metric threads, 0: all
  bool keep_images = false;     // keep every render's image, for the path pictures
  // Called after each render with (renders done, renders planned); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct GroupValue {
  std::size_t group = 0;  // index into ExplainResult::groups
  double alone_from_a = 0;  // v({g})
  double alone_from_b = 0;  // m(render(B with g switched back to A's values), render(B))
  double shapley = 0;
  std::optional<double> error;  // standard error of shapley when sampled
  std::optional<double> share;  // shapley / total; empty when the total is 0
};

struct MetricResult {
  std::string name;
  bool defined = true;
  std::string undefined_reason;  // when not defined
  double total = 0;              // v(all) = m(render(B), render(A))
  double interaction = 0;        // total - sum of alone_from_a
  std::vector<GroupValue> groups;  // by decreasing share (shapley when the total is 0)
};

// One step of the path from A to B that adds the groups in order of decreasing share of the
// first metric: the groups switched so far, and the rendering (when keep_images).
struct PathStep {
  std::vector<std::size_t> groups;
  std::string spec_json;  // empty when the step's spec does not resolve (sampled plans only)
  std::string invalid;    // then: why
  Image image;
};

struct ExplainResult {
  std::vector<Group> groups;        // after merging
  std::size_t initial_groups = 0;   // before merging
  std::vector<Merge> merged;
  bool exact = true;
  std::size_t permutations = 0;     // sampled: permutations drawn
  std::size_t budget = 0;
  std::size_t renders = 0;          // distinct specs rendered
  std::size_t lookups = 0;          // values asked of those renders
  std::vector<MetricResult> metrics;
  double elapsed_ms = 0;
  std::string spec_a_json, spec_b_json;  // resolved, algorithm.preset cleared
  Image image_a, image_b;
  std::array<float, 3> background_a{0, 0, 0}, background_b{0, 0, 0};
  std::vector<PathStep> path;  // A, each intermediate, B (images when keep_images)
};

// Explains the difference between the renderings of `a` and `b` (valid specs). Throws a
// Usage error for an unknown metric or a budget below what the effects alone need (2k + 2
// renders; sampling: 2 permutations), and what rendering throws.
ExplainResult explain(const Spec& a, const Spec& b, const ExplainOptions& options = {});

// The fewest groups that carry `fraction` of a metric: the first groups of m.groups (by
// decreasing share) whose Shapley values add up to at least fraction * total. Empty when the
// metric is undefined or 0, or when no such prefix exists (large shares of opposite sign).
std::vector<std::size_t> carrying(const MetricResult& m, double fraction = 0.9);

// The text tables (one per metric) and the JSON of a result (docs/explain.md).
std::string format_text(const ExplainResult& result);
Json to_json(const ExplainResult& result);
// The pictures of the path as a folder holds them: j["path"][i]["png"] = "A.png", "path-K.png"
// for the steps that resolve, "B.png" (j: to_json(result)).
void name_path_pictures(const ExplainResult& result, Json& j);
// Writes the result into the existing folder `dir`: A.png, B.png, path-K.png, explain.json
// (`j`, with the pictures named), explain.txt (`text`) and explain.html titled `title`.
void write_folder(const ExplainResult& result, const Json& j, const std::string& text, const std::string& title,
                  const std::filesystem::path& dir);
// An HTML page of the result: the groups, per metric a bar chart of the Shapley values (with
// ± one standard error when sampled, the total dashed) and the table, and the renderings along
// the path from A to B, path_pngs[i] being the picture of result.path[i] (relative to the
// page; empty: none).
std::string format_html(const ExplainResult& result, const std::string& title,
                        const std::vector<std::string>& path_pngs);

}  // namespace dvrdiff::explain
