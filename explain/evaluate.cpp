// The metrics explain() measures, the renders it caches, and the Shapley values from them.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "base/error.hpp"
#include "specs/spec_json.hpp"
#include "explain/explain_impl.hpp"

namespace dvrdiff::explain {

namespace {

constexpr const char* kChannelNames[] = {"r", "g", "b", "a", "grey"};

std::optional<double> parse_alpha(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !(v > 0 && v <= 1)) return std::nullopt;
  return v;
}

std::optional<MetricSpec> parse_metric(const std::string& name) {
  const std::size_t dot = name.find('.');
  if (dot == std::string::npos) return std::nullopt;
  const std::string head = name.substr(0, dot), tail = name.substr(dot + 1);
  MetricSpec m;
  m.name = name;
  if (head == "nsd" || head == "corr") {
    const auto alpha = parse_alpha(tail);
    if (!alpha) return std::nullopt;
    m.kind = head == "nsd" ? MetricSpec::Kind::Nsd : MetricSpec::Kind::Corr;
    m.alpha = *alpha;
    return m;
  }
  for (std::size_t c = 0; c < metrics::kChannelCount; ++c)
    if (head == kChannelNames[c] && (tail == "mae" || tail == "rmse")) {
      m.channel = metrics::kChannels[c];
      m.rmse = tail == "rmse";
      return m;
    }
  return std::nullopt;
}

double mean_abs_nsd(const metrics::AlphaComparison& ac) {
  double sum = 0;
  std::size_t n = 0;
  for (const std::int32_t d : ac.nsd)
    if (d != std::numeric_limits<std::int32_t>::min()) {
      sum += std::abs(static_cast<double>(d));
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

std::string metric_syntax() {
  return "r, g, b, a or grey with .mae or .rmse (e.g. grey.mae), nsd.<alpha>, corr.<alpha> with alpha in (0, 1] "
         "(e.g. nsd.0.95)";
}

void check_metric(const std::string& name) {
  if (!parse_metric(name))
    throw Error(ErrorKind::Usage, "unknown metric \"" + name + "\" (expected " + metric_syntax() + ")");
}

std::vector<MetricSpec> parse_metrics(const std::vector<std::string>& names) {
  std::vector<MetricSpec> out;
  for (const auto& name : names) {
    check_metric(name);
    out.push_back(*parse_metric(name));
  }
  if (out.empty()) throw Error(ErrorKind::Usage, "no metric given (expected " + metric_syntax() + ")");
  return out;
}

Evaluator::Evaluator(const std::vector<MetricSpec>& metrics, const ExplainOptions& options,
                     const std::string& key_a, const Spec& a, const std::string& key_b, const Spec& b)
    : metrics_(metrics), options_(options), key_a_(key_a), key_b_(key_b), spec_a_(a), spec_b_(b) {
  bool corr = false;
  double largest = 0;
  for (const auto& m : metrics_) {
    if (m.kind == MetricSpec::Kind::Image) continue;
    if (std::find(alphas_.begin(), alphas_.end(), m.alpha) == alphas_.end()) alphas_.push_back(m.alpha);
    largest = std::max(largest, m.alpha);
    corr = corr || m.kind == MetricSpec::Kind::Corr;
  }
  // Corr's window runs past alpha until both renderings reach it: complete records then.
  records_alpha_ = corr ? 1.0 : largest;
  frame_a_ = render(spec_a_);
  if (key_b_ != key_a_) frame_b_ = render(spec_b_);
  else frame_b_ = frame_a_;
}

Frame Evaluator::render(const Spec& spec) {
  RenderOptions o;
  o.threads = options_.threads;
  o.records = !alphas_.empty() && spec.image.supersampling == 1;
  o.records_alpha = records_alpha_ > 0 ? records_alpha_ : 1.0;
  Renderer& renderer = renderers_[json_dump(to_json(spec)["scene"]["volume"])];
  Frame f = renderer.render(spec, o);
  ++renders;
  if (options_.progress) options_.progress(renders, std::max(planned, renders));
  return f;
}

void Evaluator::measure(const Frame& frame, const Spec& spec, const Frame& reference, const Spec& reference_spec,
                        std::vector<std::optional<double>>& out, std::vector<std::string>& why) const {
  out.assign(metrics_.size(), std::nullopt);
  why.assign(metrics_.size(), "");
  metrics::ImageMetricsOptions io;
  io.ssim = false;
  const metrics::ImageComparison image = metrics::compare_images(frame.image, reference.image, io);
  std::optional<metrics::DataComparison> data;
  if (!alphas_.empty() && frame.records && reference.records) {
    metrics::DataMetricsOptions d;
    d.alphas = alphas_;
    d.cut_alpha_a = std::min(records_alpha_, spec.reconstruction.termination);
    d.cut_alpha_b = std::min(records_alpha_, reference_spec.reconstruction.termination);
    d.complete_to_a = frame.records_complete_to;
    d.complete_to_b = reference.records_complete_to;
    d.prefix_a = frame.records_prefix;
    d.prefix_b = reference.records_prefix;
    d.threads = options_.threads;
    data = metrics::compare_records(*frame.records, *reference.records, d);
  }
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const MetricSpec& m = metrics_[i];
    if (m.kind == MetricSpec::Kind::Image) {
      const auto& c = image[m.channel];
      out[i] = m.rmse ? c.rmse255() : c.mae255();
      continue;
    }
    if (!data) {
      why[i] = "no sample records (they need image.supersampling 1)";
      continue;
    }
    const std::size_t at = static_cast<std::size_t>(
        std::find(alphas_.begin(), alphas_.end(), m.alpha) - alphas_.begin());
    const metrics::AlphaComparison& ac = data->alphas[at];
    if (ac.reached_both == 0) {
      why[i] = "no pixel reaches alpha " + json_dump(Json(m.alpha)) + " in both renderings (reached: " +
               std::to_string(ac.reached_a) + " and " + std::to_string(ac.reached_b) + " pixels)";
      continue;
    }
    if (m.kind == MetricSpec::Kind::Nsd) {
      out[i] = mean_abs_nsd(ac);
    } else {
      const auto& s = ac[metrics::Channel::Grey].summary;
      if (s.defined()) out[i] = 1.0 - s.mean;
      else why[i] = "Corr of grey is defined at no pixel at alpha " + json_dump(Json(m.alpha));
    }
  }
}

const Values& Evaluator::operator()(const std::string& key, const Spec& spec, bool need_b) {
  ++lookups;
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    if (need_b && !it->second.has_b) {
      if (key != key_a_ && key != key_b_)
        throw Error(ErrorKind::Internal, "explain: a value from B was asked of a rendering no longer kept");
      measure(key == key_a_ ? frame_a_ : frame_b_, spec, frame_b_, spec_b_, it->second.vs_b, it->second.why_b);
      it->second.has_b = true;
    }
    return it->second;
  }
  Values v;
  std::optional<Frame> own;
  const Frame* frame = nullptr;
  if (key == key_a_) frame = &frame_a_;
  else if (key == key_b_) frame = &frame_b_;
  else frame = &own.emplace(render(spec));
  if (key == key_a_) {
    v.vs_a.assign(metrics_.size(), 0.0);  // v(empty set) = 0 by definition
    v.why_a.assign(metrics_.size(), "");
  } else {
    measure(*frame, spec, frame_a_, spec_a_, v.vs_a, v.why_a);
  }
  if (need_b) {
    measure(*frame, spec, frame_b_, spec_b_, v.vs_b, v.why_b);
    v.has_b = true;
  }
  if (options_.keep_images || key == key_a_ || key == key_b_) v.image = frame->image;
  return cache_.emplace(key, std::move(v)).first->second;
}

std::vector<MetricResult> shapley_values(const std::vector<MetricSpec>& metrics, std::size_t k, bool exact,
                                         const std::vector<std::vector<std::size_t>>& permutations,
                                         const std::map<std::uint64_t, const Values*>& values) {
  using Mask = std::uint64_t;
  const Mask all = k == 0 ? 0 : (Mask{1} << k) - 1;
  std::vector<MetricResult> out;
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    MetricResult r;
    r.name = metrics[i].name;
    std::size_t undefined = 0;
    for (const auto& [m, v] : values) {
      const bool complement = k > 0 && std::popcount(all & ~m) == 1;
      for (const auto* side : {&v->vs_a, complement ? &v->vs_b : nullptr}) {
        if (!side || (*side)[i]) continue;
        if (undefined++ == 0)
          r.undefined_reason = side == &v->vs_a ? v->why_a[i] : v->why_b[i];
      }
    }
    if (undefined) {
      r.defined = false;
      r.undefined_reason = "undefined for " + std::to_string(undefined) + " of the values needed: " + r.undefined_reason;
      out.push_back(std::move(r));
      continue;
    }
    auto v = [&](Mask m) { return *values.at(m)->vs_a[i]; };
    r.total = v(all);
    double alone_sum = 0;
    for (std::size_t g = 0; g < k; ++g) {
      GroupValue gv;
      gv.group = g;
      const Mask bit = Mask{1} << g;
      gv.alone_from_a = v(bit);
      gv.alone_from_b = *values.at(all & ~bit)->vs_b[i];
      alone_sum += gv.alone_from_a;
      if (exact) {
        // phi_g = sum over S without g of |S|! (k - |S| - 1)! / k! (v(S + g) - v(S)).
        double phi = 0;
        for (Mask s = 0; s <= all; ++s) {
          if (s & bit) continue;
          const auto size = static_cast<double>(std::popcount(s));
          const double weight = std::exp(std::lgamma(size + 1) + std::lgamma(static_cast<double>(k) - size) -
                                         std::lgamma(static_cast<double>(k) + 1));
          phi += weight * (v(s | bit) - v(s));
        }
        gv.shapley = phi;
      } else {
        std::vector<double> marginals;
        for (const auto& order : permutations) {
          Mask prefix = 0;
          for (std::size_t j : order) {
            if (j == g) {
              marginals.push_back(v(prefix | bit) - v(prefix));
              break;
            }
            prefix |= Mask{1} << j;
          }
        }
        const auto n = static_cast<double>(marginals.size());
        double mean = 0;
        for (double x : marginals) mean += x;
        mean /= n;
        double var = 0;
        for (double x : marginals) var += (x - mean) * (x - mean);
        var = marginals.size() > 1 ? var / (n - 1) : 0;
        gv.shapley = mean;
        gv.error = std::sqrt(var / n);
      }
      r.groups.push_back(gv);
    }
    r.interaction = r.total - alone_sum;
    for (auto& gv : r.groups)
      if (r.total != 0) gv.share = gv.shapley / r.total;
    std::stable_sort(r.groups.begin(), r.groups.end(), [](const GroupValue& x, const GroupValue& y) {
      return x.share && y.share ? *x.share > *y.share : x.shapley > y.shapley;
    });
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace dvrdiff::explain
