// Internals of explain/: the metrics as parsed, the renders and their values, and the
// Shapley computation. No other module includes this header.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/frame.hpp"
#include "explain/explain.hpp"
#include "metrics/metrics.hpp"
#include "render/renderer.hpp"

namespace dvrdiff::explain {

struct MetricSpec {
  enum class Kind { Image, Nsd, Corr };
  std::string name;
  Kind kind = Kind::Image;
  metrics::Channel channel = metrics::Channel::Grey;
  bool rmse = false;
  double alpha = 0;
};
std::vector<MetricSpec> parse_metrics(const std::vector<std::string>& names);

// The values of one rendering: each metric as a difference from A (vs_a) and, for the specs
// "B with one group switched back", from B (vs_b); empty where undefined, with the reason.
struct Values {
  std::vector<std::optional<double>> vs_a, vs_b;
  std::vector<std::string> why_a, why_b;
  bool has_b = false;
  Image image;  // kept for A, B, and every render when ExplainOptions::keep_images
};

// Renders each distinct spec once (keyed by its dump_spec text), through one Renderer per
// volume, and measures it against A and B, whose frames (with records) it keeps throughout;
// an intermediate's records are dropped as soon as it is measured.
class Evaluator {
 public:
  Evaluator(const std::vector<MetricSpec>& metrics, const ExplainOptions& options, const std::string& key_a,
            const Spec& a, const std::string& key_b, const Spec& b);
  const Values& operator()(const std::string& key, const Spec& spec, bool need_b);
  const Image& image_a() const { return frame_a_.image; }
  const Image& image_b() const { return frame_b_.image; }

  std::size_t renders = 0;  // distinct specs rendered
  std::size_t lookups = 0;  // values asked for
  std::size_t planned = 0;  // for the progress callback

 private:
  Frame render(const Spec& spec);
  void measure(const Frame& frame, const Spec& spec, const Frame& reference, const Spec& reference_spec,
               std::vector<std::optional<double>>& out, std::vector<std::string>& why) const;

  const std::vector<MetricSpec>& metrics_;
  const ExplainOptions& options_;
  std::vector<double> alphas_;  // of the data-level metrics
  double records_alpha_ = 1.0;
  std::string key_a_, key_b_;
  Spec spec_a_, spec_b_;
  Frame frame_a_, frame_b_;
  std::map<std::string, Renderer> renderers_;  // by scene.volume
  std::map<std::string, Values> cache_;
};

// Effects alone, Shapley values (exact over every subset, or the mean marginal over the
// permutations with its standard error), shares and interaction, per metric.
std::vector<MetricResult> shapley_values(const std::vector<MetricSpec>& metrics, std::size_t k, bool exact,
                                         const std::vector<std::vector<std::size_t>>& permutations,
                                         const std::map<std::uint64_t, const Values*>& values);

}  // namespace dvrdiff::explain
