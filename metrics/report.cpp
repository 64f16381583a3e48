// Text, JSON and HTML reports of a comparison.
#include "metrics/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "specs/spec_reads.hpp"
#include "base/version.hpp"
#include "metrics/report_impl.hpp"
#include "metrics/report_rays.hpp"

namespace dvrdiff::metrics {

std::uint64_t ReportInput::record_total() const noexcept {
  if (records) return records->total();
  std::uint64_t total = 0;
  if (entries)
    for (const std::uint32_t c : entry_counts) total += c;
  return total;
}

float ReportInput::largest_accumulated_alpha() const noexcept {
  // Entries keep each group's last accumulated opacity, and it only grows along a pixel's
  // records, so the largest over the entries is the largest over the records.
  const SampleRecords* from = records ? records : entries;
  float largest = 0;
  if (from)
    for (const SampleRecord& r : from->records()) largest = std::max(largest, r.accumulated_alpha);
  return largest;
}

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "undef" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string pad(std::string s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s + " ";
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}


// JSON inside <script>: "</" must not appear.
std::string script_safe(std::string s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

Json summary_json(const Summary& s) {
  if (!s.defined()) return Json{{"count", 0}, {"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  return Json{{"count", s.count}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}};
}

Json opt_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(ErrorKind::Input, p.string() + ": cannot read the figure for the report");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string data_uri(const std::filesystem::path& p) {
  return "data:image/png;base64," + base64(read_bytes(p));
}

// A figure's path relative to the report's folder, percent-encoded for a src attribute;
// throws an Input error when the file is missing or outside the folder.
std::string relative_url(const std::filesystem::path& figure, const std::filesystem::path& report_dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(figure, ec))
    throw Error(ErrorKind::Input, figure.string() + ": cannot read the figure for the report");
  const auto base = std::filesystem::weakly_canonical(report_dir.empty() ? "." : report_dir, ec);
  const auto rel = std::filesystem::weakly_canonical(figure, ec).lexically_relative(base);
  const std::string text = rel.generic_string();
  if (rel.empty() || text.starts_with(".."))
    throw Error(ErrorKind::Input, figure.string() + ": the figure is outside the report's folder " +
                                      report_dir.string() + " (use the single-file form)");
  std::string out;
  for (const unsigned char c : text) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '/') {
      out += char(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    }
  }
  return out;
}

std::string nsd_text(const Summary& s) {
  if (!s.defined()) return "undefined";
  return std::string("(") + fixed(s.min, 0) + ", " + fixed(s.max, 0) + ") " + fixed(s.mean, 3);
}

std::string corr_pair_text(const AlphaComparison& ac) {
  const Summary& g = ac[Channel::Grey].summary;
  const Summary& a = ac[Channel::A].summary;
  return std::string("(") + (g.defined() ? fixed(g.mean, 4) : std::string("undef")) + ", " +
         (a.defined() ? fixed(a.mean, 4) : std::string("undef")) + ")";
}

void flatten(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array() && !j.empty() && (j[0].is_object() || j[0].is_array()) && j.size() <= 64) {
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, json_dump(j));
  }
}

// ---- Spec items that change what the numbers mean ----------------------------------------

// Which specs an item is in effect in.
enum class ItemUse {
  Always,
  Discrete,          // only under DISC and CONST integration: not compared when a side integrates
  IntegratedOpacity  // INTEG and PREINT correct the opacity for the interval's length; DISC and
                     // CONST use it as classified, i.e. as {"convention": "none"}
};

// The spec items whose difference makes two inputs' numbers measure different quantities,
// with the reason every report prints. Not among them: scene.background, since the metrics
// compare the stored colours, composited over black (metrics.hpp), and the background enters
// only the pictures; and the numerical choices (sampling, filters, integration, precision)
// the comparison exists to measure.
struct MeaningItem {
  const char* key;
  ItemUse use;
  const char* why;
};
constexpr MeaningItem kMeaningItems[] = {
    {"optical_model", ItemUse::Always,
     "the images are different quantities: emission-absorption composites colour over opacity, "
     "emission adds colours unoccluded, absorption keeps only opacity, MIP keeps one sample per ray"},
    {"classification.color_domain", ItemUse::Always,
     "AS colours are opacity-weighted, NAS colours are not: colour differences include the opacity "
     "weighting"},
    {"color_lighting.equation", ItemUse::Discrete,
     "Eq. 3 (AS) composites a sample colour as opacity-weighted, Eq. 4 (NAS) multiplies it by its "
     "opacity first: the same classified colours give different pixel colours"},
    {"color_lighting.opacity_correction", ItemUse::IntegratedOpacity,
     "the classified opacity is per sample with none, per u voxel units of length with power or "
     "exponential: the same opacity is a different opacity per sample, so colours, NS and depths "
     "are on different scales"},
};


std::string value_text(const Json& v) { return v.is_string() ? v.get<std::string>() : json_dump(v); }

// An item as a spec's renderer uses it: the value to compare and the text to show.
struct ItemValue {
  Json compared;
  std::string shown;
};

std::optional<ItemValue> item_value(const Json& spec, const MeaningItem& item) {
  const Json* v = find_dotted(spec, item.key);
  if (!v) return std::nullopt;
  if (item.use == ItemUse::Always) return ItemValue{*v, value_text(*v)};
  const Json* integration = find_dotted(spec, "color_lighting.integration");
  if (!integration || !integration->is_string()) return std::nullopt;
  const ReadCondition* condition = read_condition(item.key);  // specs/spec_reads.hpp
  const bool read = !condition || spec_reads(spec, *condition);
  if (item.use == ItemUse::Discrete) {
    if (!read) return std::nullopt;
    return ItemValue{*v, value_text(*v)};
  }
  if (!read) return ItemValue{Json{{"convention", "none"}}, "per sample (" + integration->get<std::string>() + ")"};
  return ItemValue{*v, value_text(*v)};
}

std::optional<Json> parse_spec(const std::string& text) {
  if (text.empty()) return std::nullopt;
  try {
    Json j = parse_json_text(text, "spec");
    if (!j.is_object()) return std::nullopt;
    return j;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// ---- Alphas no pixel reaches in both ------------------------------------------------------

// The shortest text (at least 2 significant digits) of an opacity below `alpha` that still
// reads as below it in single precision, so 0.9499 is not shown as "0.95".
std::string opacity_below_text(float value, double alpha) {
  char buf[32];
  for (int digits = 2; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(value));
    if (std::strtof(buf, nullptr) < float(alpha)) break;
  }
  return buf;
}

// " (its largest accumulated opacity is 0.31)" for a side that reaches alpha nowhere; empty
// without records.
std::string largest_opacity_note(const ReportInput* in, double alpha) {
  if (!in || !in->has_records()) return "";
  if (in->record_total() == 0) return " (it has no sample records)";
  return " (its largest accumulated opacity is " + opacity_below_text(in->largest_accumulated_alpha(), alpha) + ")";
}

}  // namespace

std::string base64(std::string_view bytes) {
  static const char* const t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned(std::uint8_t(bytes[i])) << 16) | (unsigned(std::uint8_t(bytes[i + 1])) << 8) |
                       unsigned(std::uint8_t(bytes[i + 2]));
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (unsigned(std::uint8_t(bytes[i])) << 16) | (unsigned(std::uint8_t(bytes[i + 1])) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string PairResult::label() const {
  return (test ? test->label : std::string("?")) + " - " + (reference ? reference->label : std::string("?"));
}

std::string alpha_text(double alpha) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", alpha);
  return buf;
}

std::vector<MeaningDifference> meaning_differences(const std::string& test_spec,
                                                   const std::string& reference_spec) {
  std::vector<MeaningDifference> out;
  const std::optional<Json> test = parse_spec(test_spec), reference = parse_spec(reference_spec);
  if (!test || !reference) return out;
  for (const MeaningItem& item : kMeaningItems) {
    const auto a = item_value(*test, item), b = item_value(*reference, item);
    if (!a || !b || a->compared == b->compared) continue;
    out.push_back({item.key, a->shown, b->shown, item.why});
  }
  return out;
}

std::vector<MeaningDifference> meaning_differences(const PairResult& pair) {
  if (!pair.test || !pair.reference) return {};
  return meaning_differences(pair.test->spec_json, pair.reference->spec_json);
}

std::string none_reached_reason(const PairResult& pair, const AlphaComparison& ac) {
  const std::string a = pair.test ? pair.test->label : "?", b = pair.reference ? pair.reference->label : "?";
  std::string s = "no pixel is reached by both: " + a + " reaches opacity " + alpha_text(ac.alpha) + " at " +
                  std::to_string(ac.reached_a) + " of " + std::to_string(pair.image.pixels) + " pixels";
  if (ac.reached_a == 0 && pair.test) s += largest_opacity_note(pair.test, ac.alpha);
  s += ", " + b + " at " + std::to_string(ac.reached_b);
  if (ac.reached_b == 0 && pair.reference) s += largest_opacity_note(pair.reference, ac.alpha);
  if (ac.reached_a > 0 && ac.reached_b > 0) s += ", never at the same pixel";
  return s;
}

std::vector<std::string> bound_metric_names(const std::vector<double>& alphas) {
  std::vector<std::string> names{"mae", "rmse", "mae_nonblack", "rmse_nonblack", "ssim_deficit",
                                 "differing"};
  for (const char* ch : {"r", "g", "b", "a", "grey"}) {
    names.push_back(std::string("mae_") + ch);
    names.push_back(std::string("rmse_") + ch);
  }
  for (const double al : alphas) {
    const std::string a = alpha_text(al);
    names.push_back("nsd_abs_" + a);
    names.push_back("nsd_mean_abs_" + a);
    names.push_back("corr_deficit_" + a);
    names.push_back("corr_deficit_a_" + a);
  }
  return names;
}

std::optional<double> bound_metric_value(const PairResult& pair, const std::string& name) {
  const ImageComparison& im = pair.image;
  const auto& grey = im[Channel::Grey];
  if (name == "mae") return grey.mae255();
  if (name == "rmse") return grey.rmse255();
  if (name == "mae_nonblack") return grey.mae_nonblack255();
  if (name == "rmse_nonblack") return grey.rmse_nonblack255();
  if (name == "differing") return im.differing_percent();
  if (name == "ssim_deficit") {
    if (!grey.ssim) return std::nullopt;
    return 1.0 - *grey.ssim;
  }
  const std::pair<const char*, Channel> channels[] = {{"r", Channel::R},
                                                      {"g", Channel::G},
                                                      {"b", Channel::B},
                                                      {"a", Channel::A},
                                                      {"grey", Channel::Grey}};
  for (const auto& [ch, c] : channels) {
    if (name == std::string("mae_") + ch) return im[c].mae255();
    if (name == std::string("rmse_") + ch) return im[c].rmse255();
  }
  if (!pair.has_data) return std::nullopt;
  for (const auto& ac : pair.data.alphas) {
    const std::string a = alpha_text(ac.alpha);
    if (name == "nsd_abs_" + a) {
      if (!ac.nsd_summary.defined()) return std::nullopt;
      return std::max(std::abs(ac.nsd_summary.min), std::abs(ac.nsd_summary.max));
    }
    if (name == "nsd_mean_abs_" + a) {
      if (!ac.nsd_summary.defined()) return std::nullopt;
      return std::abs(ac.nsd_summary.mean);
    }
    if (name == "corr_deficit_" + a) {
      if (!ac[Channel::Grey].summary.defined()) return std::nullopt;
      return 1.0 - ac[Channel::Grey].summary.mean;
    }
    if (name == "corr_deficit_a_" + a) {
      if (!ac[Channel::A].summary.defined()) return std::nullopt;
      return 1.0 - ac[Channel::A].summary.mean;
    }
  }
  return std::nullopt;
}

std::string format_text(const std::vector<PairResult>& pairs, const std::vector<double>& alphas) {
  std::ostringstream o;
  bool any_meaning = false;
  for (const auto& p : pairs)
    for (const auto& d : meaning_differences(p)) {
      o << p.label() << ": what the numbers mean differs: " << d.key << " " << d.test << " vs " << d.reference
        << " (" << d.why << ")\n";
      any_meaning = true;
    }
  if (any_meaning) o << "\n";
  o << "Image level (as Table 8): |A - B| per channel; MAE and RMSE on the 0-255 scale "
       "(0-1: divide by 255)\n"
       "non-black: pixels where A or B has a channel >= 0.5/255; differing: pixels where |A - B| is non-black\n";
  o << pad("pair", 14, true) << pad("ch", 6, true) << pad("%nonblack", 10) << pad("%differ", 9)
    << pad("MAE", 9) << pad("RMSE", 9) << pad("MAE nb", 9) << pad("RMSE nb", 9) << pad("max", 9)
    << pad("PSNR dB", 9) << pad("SSIM", 8) << "\n";
  for (const auto& p : pairs) {
    bool first = true;
    for (const Channel c : kChannels) {
      const auto& m = p.image[c];
      o << pad(first ? p.label() : "", 14, true) << pad(channel_name(c), 6, true)
        << pad(first ? fixed(p.image.nonblack_percent(), 2) : "", 10)
        << pad(first ? fixed(p.image.differing_percent(), 2) : "", 9) << pad(fixed(m.mae255(), 3), 9)
        << pad(fixed(m.rmse255(), 3), 9) << pad(fixed(m.mae_nonblack255(), 3), 9)
        << pad(fixed(m.rmse_nonblack255(), 3), 9) << pad(fixed(m.max_abs * 255, 2), 9)
        << pad(m.psnr_db ? fixed(*m.psnr_db, 2) : "inf", 9)
        << pad(m.ssim ? fixed(*m.ssim, 4) : "n/a", 8) << "\n";
      first = false;
    }
  }
  o << "\nData level (as Table 9): NSD (min, max) mean and MeanCorr (grey, A) over the pixels "
       "where both reach alpha\n";
  o << pad("pair", 14, true);
  for (const double al : alphas) o << pad("NSD a=" + alpha_text(al), 24, true);
  for (const double al : alphas) o << pad("MeanCorr a=" + alpha_text(al), 20, true);
  o << "\n";
  for (const auto& p : pairs) {
    o << pad(p.label(), 14, true);
    if (!p.has_data) {
      o << "no sample records (give specs, or deep EXR record files, for data-level metrics)\n";
      continue;
    }
    for (const auto& ac : p.data.alphas)
      o << pad(ac.reached_both ? nsd_text(ac.nsd_summary) : "none reached by both", 24, true);
    for (const auto& ac : p.data.alphas) o << pad(ac.reached_both ? corr_pair_text(ac) : "none reached", 20, true);
    o << "\n";
  }
  for (const auto& p : pairs) {
    if (!p.has_data) continue;
    o << "\n" << p.label() << ": pairing " << pairing_name(p.data.pairing) << ": "
      << p.data.pairing_reason << "\n";
    o << "  Corr reading: " << corr_reading_string(p.data.corr) << (p.data.corr.is_default() ? " (the default)" : "")
      << "\n";
    for (const auto& ac : p.data.alphas) {
      if (ac.reached_both == 0) {
        o << "  a=" << alpha_text(ac.alpha) << ": " << none_reached_reason(p, ac) << "\n";
        continue;
      }
      const auto& g = ac[Channel::Grey];
      o << "  a=" << alpha_text(ac.alpha) << ": reached by " << p.test->label << " " << ac.reached_a
        << ", by " << p.reference->label << " " << ac.reached_b << ", by both " << ac.reached_both
        << " of " << p.image.pixels << " pixels; Corr grey defined at " << g.summary.count
        << ", zero variance " << g.zero_variance << ", records cut " << ac.records_cut;
      o << "; MeanCorr R G B A grey:";
      for (const Channel c : kChannels)
        o << " " << (ac[c].summary.defined() ? fixed(ac[c].summary.mean, 4) : std::string("undef"));
      o << "\n";
    }
  }
  return o.str();
}

Json to_json(const std::vector<PairResult>& pairs, const std::vector<double>& alphas) {
  Json j;
  j["dvrdiff_version"] = kVersion;
  j["alphas"] = alphas;
  j["grey"] = "0.2126 R + 0.7152 G + 0.0722 B";
  j["black_threshold"] = 0.5 / 255.0;
  Json arr = Json::array();
  for (const auto& p : pairs) {
    Json pj;
    pj["label"] = p.label();
    pj["test"] = {{"label", p.test->label}, {"source", p.test->source}};
    pj["reference"] = {{"label", p.reference->label}, {"source", p.reference->source}};
    Json meaning = Json::array();
    for (const auto& d : meaning_differences(p))
      meaning.push_back({{"key", d.key}, {"test", d.test}, {"reference", d.reference}, {"why", d.why}});
    pj["meaning_differs"] = meaning;
    const auto& im = p.image;
    Json ij{{"width", im.width},
            {"height", im.height},
            {"pixels", im.pixels},
            {"nonblack_pixels", im.nonblack_pixels},
            {"nonblack_percent", im.nonblack_percent()},
            {"nonblack_test", im.nonblack_a},
            {"nonblack_reference", im.nonblack_b},
            {"differing_pixels", im.differing_pixels},
            {"differing_percent", im.differing_percent()}};
    Json chs;
    for (const Channel c : kChannels) {
      const auto& m = im[c];
      chs[channel_name(c)] = {{"mae", m.mae},
                              {"rmse", m.rmse},
                              {"mae255", m.mae255()},
                              {"rmse255", m.rmse255()},
                              {"mae_nonblack", m.mae_nonblack},
                              {"rmse_nonblack", m.rmse_nonblack},
                              {"mae_nonblack255", m.mae_nonblack255()},
                              {"rmse_nonblack255", m.rmse_nonblack255()},
                              {"max_abs", m.max_abs},
                              {"psnr_db", opt_json(m.psnr_db)},
                              {"ssim", opt_json(m.ssim)}};
    }
    ij["channels"] = chs;
    pj["image"] = ij;
    if (!p.has_data) {
      pj["data"] = nullptr;
    } else {
      Json dj;
      dj["pairing"] = pairing_name(p.data.pairing);
      dj["pairing_requested"] = pairing_name(p.data.requested);
      dj["pairing_reason"] = p.data.pairing_reason;
      dj["corr_reading"] = corr_reading_string(p.data.corr);
      Json as = Json::array();
      for (const auto& ac : p.data.alphas) {
        Json aj;
        aj["alpha"] = ac.alpha;
        aj["reached_test"] = ac.reached_a;
        aj["reached_reference"] = ac.reached_b;
        aj["reached_both"] = ac.reached_both;
        aj["none_reached_reason"] = ac.reached_both ? Json(nullptr) : Json(none_reached_reason(p, ac));
        aj["depth_matched"] = ac.depth_matched;
        aj["records_cut"] = ac.records_cut;
        aj["nsd"] = summary_json(ac.nsd_summary);
        aj["ns_test"] = summary_json(summarize(ac.a.ns));
        aj["ns_reference"] = summary_json(summarize(ac.b.ns));
        aj["depth_test"] = summary_json(summarize(ac.a.depth));
        aj["depth_reference"] = summary_json(summarize(ac.b.depth));
        aj["penetration_test"] = summary_json(summarize(ac.a.penetration));
        aj["penetration_reference"] = summary_json(summarize(ac.b.penetration));
        aj["cells_test"] = summary_json(summarize(ac.a.cells));
        aj["cells_reference"] = summary_json(summarize(ac.b.cells));
        Json cj;
        for (const Channel c : kChannels) {
          Json one = summary_json(ac[c].summary);
          one["zero_variance"] = ac[c].zero_variance;
          cj[channel_name(c)] = one;
        }
        aj["corr"] = cj;
        as.push_back(aj);
      }
      dj["alphas"] = as;
      pj["data"] = dj;
    }
    arr.push_back(pj);
  }
  j["pairs"] = arr;
  return j;
}

std::vector<SpecRow> spec_rows(const std::vector<std::string>& spec_jsons) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> values;
  for (std::size_t i = 0; i < spec_jsons.size(); ++i) {
    if (spec_jsons[i].empty()) continue;
    Json j;
    try {
      j = Json::parse(spec_jsons[i]);
    } catch (const std::exception&) {
      continue;
    }
    std::vector<std::pair<std::string, std::string>> flat;
    flatten(j, "", flat);
    for (auto& [k, v] : flat) {
      auto it = values.find(k);
      if (it == values.end()) {
        order.push_back(k);
        it = values.emplace(k, std::vector<std::string>(spec_jsons.size())).first;
      }
      it->second[i] = v;
    }
  }
  std::vector<SpecRow> rows;
  for (const auto& k : order) {
    SpecRow r{k, values[k], false};
    for (const auto& v : r.values)
      if (v != r.values.front()) r.differs = true;
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {

std::string image_table(const PairResult& p) {
  std::ostringstream o;
  o << "<table class=\"metrics\"><caption>Image level (as the paper's Table 8): |" << html_escape(p.test->label)
    << " &minus; " << html_escape(p.reference->label) << "| per channel. "
    << fixed(p.image.nonblack_percent(), 2) << "% of the pixels are non-black (in "
    << html_escape(p.test->label) << " or " << html_escape(p.reference->label) << "), "
    << fixed(p.image.differing_percent(), 2) << "% differ.</caption>"
    << "<tr><th>channel</th><th>MAE</th><th>RMSE</th><th>MAE (0&ndash;1)</th><th>RMSE (0&ndash;1)</th>"
    << "<th>MAE non-black</th><th>RMSE non-black</th><th>max</th><th>PSNR (dB)</th><th>SSIM</th></tr>";
  for (const Channel c : kChannels) {
    const auto& m = p.image[c];
    o << "<tr><td>" << channel_name(c) << "</td><td>" << fixed(m.mae255(), 3) << "</td><td>"
      << fixed(m.rmse255(), 3) << "</td><td>" << fixed(m.mae, 5) << "</td><td>" << fixed(m.rmse, 5)
      << "</td><td>" << fixed(m.mae_nonblack255(), 3) << "</td><td>" << fixed(m.rmse_nonblack255(), 3)
      << "</td><td>" << fixed(m.max_abs * 255, 2) << "</td><td>" << (m.psnr_db ? fixed(*m.psnr_db, 2) : "&infin;")
      << "</td><td>" << (m.ssim ? fixed(*m.ssim, 4) : "n/a") << "</td></tr>";
  }
  o << "</table><p class=\"note\">MAE, RMSE and max on the 0&ndash;255 scale unless marked; "
       "grey = 0.2126 R + 0.7152 G + 0.0722 B; PSNR = 10 log<sub>10</sub>(1/MSE) on the 0&ndash;1 scale; "
       "SSIM: 11&times;11 Gaussian window, &sigma; = 1.5, K<sub>1</sub> = 0.01, K<sub>2</sub> = 0.03, L = 1, "
       "mean over the window positions inside the image.</p>";
  return o.str();
}

std::string data_table(const PairResult& p) {
  std::ostringstream o;
  if (!p.has_data) {
    o << "<p class=\"warn\">No sample records for this pair: data-level metrics need specs (rendered "
         "with records) or deep EXR record files on both sides.</p>";
    return o.str();
  }
  o << "<p class=\"pairing\"><b>Pairing: " << pairing_name(p.data.pairing) << ".</b> "
    << html_escape(p.data.pairing_reason) << ". <b>Corr reading:</b> " << corr_reading_string(p.data.corr)
    << (p.data.corr.is_default() ? " (the default)" : "") << ".</p>";
  // A column per alpha that some pixel reaches in both; one line each for the others.
  std::vector<const AlphaComparison*> reached;
  for (const auto& ac : p.data.alphas)
    if (ac.reached_both) reached.push_back(&ac);
  std::string unreached;
  for (const auto& ac : p.data.alphas)
    if (!ac.reached_both)
      unreached += "<p class=\"warn none-reached\">&alpha; = " + alpha_text(ac.alpha) + ": " +
                   html_escape(none_reached_reason(p, ac)) + ".</p>";
  if (reached.empty()) return o.str() + unreached;
  o << "<table class=\"metrics\"><caption>Data level (as the paper's Table 9): NSD = NS<sub>"
    << html_escape(p.test->label) << "</sub> &minus; NS<sub>" << html_escape(p.reference->label)
    << "</sub> and MeanCorr over the pixels where both reach &alpha;.</caption><tr><th></th>";
  for (const AlphaComparison* ac : reached) o << "<th>&alpha; = " << alpha_text(ac->alpha) << "</th>";
  o << "</tr>";
  auto row = [&](const std::string& name, auto&& cell) {
    o << "<tr><td>" << name << "</td>";
    for (const AlphaComparison* ac : reached) o << "<td>" << cell(*ac) << "</td>";
    o << "</tr>";
  };
  row("NSD (min, max)", [](const AlphaComparison& ac) {
    return ac.nsd_summary.defined() ? std::string("(") + fixed(ac.nsd_summary.min, 0) + ", " + fixed(ac.nsd_summary.max, 0) + ")"
                                    : std::string("undefined");
  });
  row("NSD mean", [](const AlphaComparison& ac) {
    return ac.nsd_summary.defined() ? fixed(ac.nsd_summary.mean, 3) : std::string("undefined");
  });
  row("MeanCorr (grey, A)", [](const AlphaComparison& ac) { return corr_pair_text(ac); });
  for (const Channel c : kChannels)
    row(std::string("MeanCorr ") + channel_name(c) + " [min, max]", [c](const AlphaComparison& ac) {
      const Summary& s = ac[c].summary;
      if (!s.defined()) return std::string("undefined");
      return fixed(s.mean, 4) + " [" + fixed(s.min, 3) + ", " + fixed(s.max, 3) + "]";
    });
  row("pixels reaching &alpha;: " + html_escape(p.test->label) + " / " + html_escape(p.reference->label) + " / both",
      [](const AlphaComparison& ac) {
        return std::to_string(ac.reached_a) + " / " + std::to_string(ac.reached_b) + " / " +
               std::to_string(ac.reached_both);
      });
  row("Corr grey defined / zero variance / records cut", [](const AlphaComparison& ac) {
    return std::to_string(ac[Channel::Grey].summary.count) + " / " + std::to_string(ac[Channel::Grey].zero_variance) +
           " / " + std::to_string(ac.records_cut);
  });
  row("pixels with records on the same depths", [](const AlphaComparison& ac) {
    return std::to_string(ac.depth_matched) + " of " + std::to_string(ac.reached_both);
  });
  row("NS mean: " + html_escape(p.test->label) + " / " + html_escape(p.reference->label), [](const AlphaComparison& ac) {
    const Summary a = summarize(ac.a.ns), b = summarize(ac.b.ns);
    return (a.defined() ? fixed(a.mean, 2) : std::string("undef")) + " / " +
           (b.defined() ? fixed(b.mean, 2) : std::string("undef"));
  });
  row("depth reached, mean: " + html_escape(p.test->label) + " / " + html_escape(p.reference->label),
      [](const AlphaComparison& ac) {
        const Summary a = summarize(ac.a.depth), b = summarize(ac.b.depth);
        return (a.defined() ? fixed(a.mean, 4) : std::string("undef")) + " / " +
               (b.defined() ? fixed(b.mean, 4) : std::string("undef"));
      });
  row("cells visited, mean: " + html_escape(p.test->label) + " / " + html_escape(p.reference->label),
      [](const AlphaComparison& ac) {
        const Summary a = summarize(ac.a.cells), b = summarize(ac.b.cells);
        return (a.defined() ? fixed(a.mean, 2) : std::string("undef")) + " / " +
               (b.defined() ? fixed(b.mean, 2) : std::string("undef"));
      });
  o << "</table>" << unreached;
  return o.str();
}

// The box at the top of a pair's section: the spec items that change what its numbers mean.
std::string meaning_box(const PairResult& p) {
  const auto diffs = meaning_differences(p);
  if (diffs.empty()) return "";
  std::ostringstream o;
  o << "<div class=\"warn meaning\"><b>" << html_escape(p.test->label) << " and " << html_escape(p.reference->label)
    << " differ in items that change what the numbers mean:</b><ul>";
  for (const auto& d : diffs)
    o << "<li><code>" << html_escape(d.key) << "</code>: " << html_escape(p.test->label) << " <code>"
      << html_escape(d.test) << "</code>, " << html_escape(p.reference->label) << " <code>" << html_escape(d.reference)
      << "</code> &mdash; " << html_escape(d.why) << ".</li>";
  o << "</ul></div>";
  return o.str();
}

std::string bar_chart_svg(const std::vector<PairResult>& pairs) {
  // Fig. 8: MAE and RMSE (0-255) per channel R, G, B, A for every pair.
  const Channel chs[] = {Channel::R, Channel::G, Channel::B, Channel::A};
  const char* colours[] = {"#d62728", "#2ca02c", "#1f77b4", "#555555"};
  double vmax = 0;
  for (const auto& p : pairs)
    for (const Channel c : chs) vmax = std::max({vmax, p.image[c].mae255(), p.image[c].rmse255()});
  if (vmax <= 0) vmax = 1;
  const int bar = 12, group_gap = 28, left = 50, top = 20, height = 220;
  const int group_w = 4 * bar * 2 + 10;
  const int width = left + int(pairs.size()) * (group_w + group_gap) + 20;
  std::ostringstream o;
  o << "<svg class=\"chart\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
    << height + top + 60 << "\" font-family=\"sans-serif\" font-size=\"11\">";
  for (int k = 0; k <= 4; ++k) {
    const double v = vmax * k / 4;
    const double y = top + height - height * double(k) / 4;
    o << "<line x1=\"" << left << "\" x2=\"" << width - 10 << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 4 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << fixed(v, vmax < 10 ? 2 : 1) << "</text>";
  }
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const int gx = left + 10 + int(i) * (group_w + group_gap);
    for (int m = 0; m < 2; ++m)
      for (int c = 0; c < 4; ++c) {
        const double v = m == 0 ? pairs[i].image[chs[c]].mae255() : pairs[i].image[chs[c]].rmse255();
        const double bh = height * v / vmax;
        const int x = gx + m * (4 * bar + 10) + c * bar;
        o << "<rect x=\"" << x << "\" y=\"" << top + height - bh << "\" width=\"" << bar - 2 << "\" height=\"" << bh
          << "\" fill=\"" << colours[c] << "\"" << (m == 1 ? " fill-opacity=\"0.55\"" : "") << "><title>"
          << html_escape(pairs[i].label()) << " " << (m == 0 ? "MAE " : "RMSE ") << channel_name(chs[c]) << " = "
          << fixed(v, 3) << "</title></rect>";
      }
    o << "<text x=\"" << gx + 2 * bar << "\" y=\"" << top + height + 14 << "\" text-anchor=\"middle\">MAE</text>";
    o << "<text x=\"" << gx + 6 * bar + 10 << "\" y=\"" << top + height + 14 << "\" text-anchor=\"middle\">RMSE</text>";
    o << "<text x=\"" << gx + group_w / 2 << "\" y=\"" << top + height + 32 << "\" text-anchor=\"middle\" font-weight=\"bold\">"
      << html_escape(pairs[i].label()) << "</text>";
  }
  int lx = left;
  for (int c = 0; c < 4; ++c) {
    o << "<rect x=\"" << lx << "\" y=\"" << top + height + 44 << "\" width=\"10\" height=\"10\" fill=\"" << colours[c]
      << "\"/><text x=\"" << lx + 14 << "\" y=\"" << top + height + 53 << "\">" << channel_name(chs[c]) << "</text>";
    lx += 40;
  }
  o << "<text x=\"" << lx + 10 << "\" y=\"" << top + height + 53 << "\">solid: MAE, light: RMSE (0&ndash;255)</text>";
  o << "</svg>";
  return o.str();
}

}  // namespace

void write_report(const std::filesystem::path& path, const std::vector<ReportInput>& inputs,
                  const std::vector<PairResult>& pairs, const ReportOptions& options) {
  const bool single = options.form == ReportForm::Single;
  auto src = [&](const std::filesystem::path& figure) {
    return single ? data_uri(figure) : relative_url(figure, path.parent_path());
  };
  // Every figure first, so that a missing one stops the report before any file is written.
  std::map<std::filesystem::path, std::string> sources;
  for (const auto& p : pairs)
    for (const auto& f : p.figures)
      for (const auto* fig : {&f.rainbow, &f.viridis})
        if (!fig->empty() && !sources.count(*fig)) sources[*fig] = src(*fig);
  const detail::RayViewerData rays = detail::ray_viewer_data(path, inputs, pairs, options);
  std::string form_note;
  if (rays.json == "null")
    form_note = "No input has sample records: the ray viewer has nothing to show.";
  else if (!single)
    form_note = "Every pixel can be inspected: its records are read from rays/ beside this file when you click "
                "(keep the folder together).";
  else if (rays.cell > 1)
    form_note = "This single-file report holds the records of the centre pixel of every " + std::to_string(rays.cell) +
                "&times;" + std::to_string(rays.cell) +
                " cell only: a click shows the centre pixel of its cell. <code>dvrdiff compare --report folder</code> "
                "writes a report in which every pixel can be inspected.";
  else
    form_note = "Every pixel can be inspected (all records are in this file).";
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(options.title)
    << "</title>\n<style>" << kReportCss << "</style></head>\n<body>\n";
  h << "<h1>" << html_escape(options.title) << "</h1>\n";
  h << "<p class=\"meta\">dvrdiff " << kVersion;
  if (!options.command_line.empty()) h << " &middot; <code>" << html_escape(options.command_line) << "</code>";
  h << "</p>\n";
  if (!options.failed.empty()) {
    h << "<div class=\"fail\"><b>Bounds exceeded:</b><ul>";
    for (const auto& f : options.failed) h << "<li>" << html_escape(f) << "</li>";
    h << "</ul></div>\n";
  }
  // Inputs.
  h << "<h2>Inputs</h2><table class=\"inputs\"><tr><th></th><th>source</th><th>size</th><th>sample records</th></tr>";
  for (const auto& in : inputs) {
    h << "<tr><td><b>" << html_escape(in.label) << "</b></td><td><code>" << html_escape(in.source) << "</code></td><td>"
      << in.image->width() << "&times;" << in.image->height() << "</td><td>";
    if (in.has_records())
      h << in.record_total() << " records";
    else
      h << "none";
    h << "</td></tr>";
  }
  h << "</table>\n";
  // Specs side by side.
  {
    std::vector<std::string> specs;
    for (const auto& in : inputs) specs.push_back(in.spec_json);
    const auto rows = spec_rows(specs);
    std::size_t ndiff = 0;
    for (const auto& r : rows) ndiff += r.differs;
    h << "<h2>Specs</h2><p>" << ndiff << " of " << rows.size()
      << " items differ (highlighted). <label><input type=\"checkbox\" id=\"only-diff\"" << (ndiff ? " checked" : "")
      << "> show only the items that differ</label></p>";
    h << "<div class=\"scroll\"><table class=\"specs" << (ndiff ? " only-diff" : "")
      << "\" id=\"spec-table\"><tr><th>item</th>";
    for (const auto& in : inputs) h << "<th>" << html_escape(in.label) << "</th>";
    h << "</tr>";
    for (const auto& r : rows) {
      h << "<tr" << (r.differs ? " class=\"differs\"" : "") << "><td><code>" << html_escape(r.key) << "</code></td>";
      for (const auto& v : r.values) h << "<td><code>" << (v.empty() ? "&mdash;" : html_escape(v)) << "</code></td>";
      h << "</tr>";
    }
    if (rows.empty()) h << "<tr><td colspan=\"" << inputs.size() + 1 << "\">no input carries a spec</td></tr>";
    h << "</table></div>\n";
  }
  if (pairs.size() > 1) {
    h << "<h2>Every input against " << html_escape(pairs.front().reference->label)
      << " (as the paper's Fig. 8)</h2>\n" << bar_chart_svg(pairs) << "\n";
    h << "<pre class=\"table\">" << html_escape(format_text(pairs, options.alphas)) << "</pre>\n";
  }
  h << "<p class=\"note\">Colormap of the metric maps: <label><input type=\"radio\" name=\"cmap\" value=\"rainbow\" "
       "checked> rainbow (as the paper)</label> <label><input type=\"radio\" name=\"cmap\" value=\"viridis\"> "
       "viridis (perceptually uniform)</label>. Black pixels in a map are undefined there (the ray does not reach "
       "&alpha;, or Corr has zero variance).</p>\n";
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    h << "<section class=\"pair\" data-pair=\"" << k << "\"><h2>" << html_escape(p.label()) << "</h2>\n";
    h << meaning_box(p) << image_table(p) << "\n" << data_table(p) << "\n";
    // Pickable images: the two renderings and |A - B|.
    h << "<h3>Renderings and the ray viewer</h3><p class=\"note\">Click a pixel of either rendering or of the "
         "difference to see the sample records along its ray. "
      << form_note << "</p><div class=\"pick-row\">";
    for (const auto& f : p.figures) {
      if (f.group != "renderings") continue;
      h << "<figure><div class=\"pickwrap\"><img class=\"pick\" data-pair=\"" << k << "\" alt=\"" << html_escape(f.title)
        << "\" src=\"" << sources[f.rainbow] << "\"><div class=\"marker\"></div></div><figcaption>"
        << html_escape(f.title) << "</figcaption></figure>";
    }
    h << "</div><div class=\"viewer\" id=\"viewer-" << k << "\"><p class=\"note\">No pixel selected.</p></div>\n";
    std::string group;
    for (const auto& f : p.figures) {
      if (f.group == "renderings") continue;
      if (f.group != group) {
        if (!group.empty()) h << "</div>";
        group = f.group;
        h << "<h3>" << html_escape(group) << "</h3><div class=\"maps\">";
      }
      h << "<figure>";
      h << "<img class=\"map rainbow\" alt=\"" << html_escape(f.title) << "\" src=\"" << sources[f.rainbow] << "\">";
      if (!f.viridis.empty())
        h << "<img class=\"map viridis\" alt=\"" << html_escape(f.title) << " (viridis)\" src=\"" << sources[f.viridis]
          << "\">";
      h << "<figcaption>" << html_escape(f.title) << "</figcaption></figure>";
    }
    if (!group.empty()) h << "</div>";
    h << "</section>\n";
  }
  h << "<h2>Tables as text</h2><pre class=\"table\">" << html_escape(format_text(pairs, options.alphas)) << "</pre>\n";
  h << "<script type=\"application/json\" id=\"raydata\">" << script_safe(rays.json) << "</script>\n";
  h << "<script>" << kReportJs << "</script>\n</body></html>\n";
  write_file_atomically(path, h.str());
}

}  // namespace dvrdiff::metrics
