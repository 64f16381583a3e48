// The accuracy sweep of `dvrdiff study accuracy`: every combination of the varied spec items, timed and compared
// with a reference: what accuracy costs in time. The reference is a spec (rendered
// once, with records, so the NS-based data-level difference is available) or a flat EXR
// (image-level errors only).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "workflow/accuracy.hpp"
#include "workflow/memory_limit.hpp"
#include "workflow/progress.hpp"
#include "workflow/study_file.hpp"
#include "workflow/embedded_studies.hpp"
#include "base/atomic_file.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"
#include "metrics/metrics.hpp"
#include "metrics/report.hpp"
#include "render/render.hpp"
#include "render/renderer.hpp"

namespace dvrdiff::workflow {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<std::string> accuracy_study_names() {
  std::vector<std::string> names;
  for (const auto& e : embedded_accuracy_studies()) names.emplace_back(e.name);
  return names;
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw Error(ErrorKind::Input, path + ": cannot be read");
  return s.str();
}

// An accuracy study file: {"name", "title", "notes", "spec": {...} | "preset",
// "vary": [{"key", "values": [...]}], "reference": {spec patch over "spec"} | "preset/file"}.
std::optional<AccuracyPlan> study_plan(const std::string& name_or_file) {
  std::string text, origin;
  for (const auto& e : embedded_accuracy_studies())
    if (e.name == name_or_file) {
      text = std::string(e.text);
      origin = "accuracy study " + name_or_file;
    }
  if (origin.empty()) {
    if (fs::path(name_or_file).extension() != ".json" || !fs::is_regular_file(name_or_file)) return std::nullopt;
    text = read_text(name_or_file);
    Json probe = Json::parse(text, nullptr, false);
    if (probe.is_discarded() || !probe.is_object() || !probe.contains("vary")) return std::nullopt;  // a spec file
    origin = name_or_file;
  }
  return parse_accuracy_study(text, origin, name_or_file);
}

std::string value_text(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

struct Row {
  std::string label;
  std::vector<std::string> values;  // per variation
  double render_ms = 0, total_ms = 0;
  std::array<double, metrics::kChannelCount> rmse{}, max_abs{};
  std::vector<std::optional<double>> nsd_mean_abs;  // per alpha; empty without data level
  bool front = false;
};

// A row as a distributed run sends it to rank 0 (numbers with round-trip precision), with
// the rank that made it.
Json row_to_json(const Row& r, int rank) {
  Json nsd = Json::array();
  for (const auto& n : r.nsd_mean_abs) nsd.push_back(n ? Json(*n) : Json());
  return {{"label", r.label}, {"values", r.values}, {"render_ms", r.render_ms}, {"total_ms", r.total_ms},
          {"rmse", r.rmse},   {"max_abs", r.max_abs}, {"nsd", nsd},           {"rank", rank}};
}

Row row_from_json(const Json& j, int& rank) {
  Row r;
  r.label = j.at("label").get<std::string>();
  r.values = j.at("values").get<std::vector<std::string>>();
  r.render_ms = j.at("render_ms").get<double>();
  r.total_ms = j.at("total_ms").get<double>();
  r.rmse = j.at("rmse").get<std::array<double, metrics::kChannelCount>>();
  r.max_abs = j.at("max_abs").get<std::array<double, metrics::kChannelCount>>();
  for (const Json& n : j.at("nsd")) r.nsd_mean_abs.push_back(n.is_null() ? std::nullopt : std::optional<double>(n.get<double>()));
  rank = j.at("rank").get<int>();
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string number(double v, int digits = 4) {
  char b[32];
  if (std::fabs(v) >= 1000 && std::fabs(v) < 1e9 && v == std::round(v)) std::snprintf(b, sizeof b, "%.0f", v);
  else std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// ---- The plot ------------------------------------------------------------------------------

struct Axis {
  bool log = false;
  double lo = 0, hi = 1;
  double floor = 0;  // on a log axis, where zeros are drawn
  void fit(const std::vector<double>& v) {
    double mn = INFINITY, mx = -INFINITY, pos = INFINITY;
    for (double x : v) {
      mn = std::min(mn, x);
      mx = std::max(mx, x);
      if (x > 0) pos = std::min(pos, x);
    }
    log = std::isfinite(pos) && mx / pos > 20;
    if (log) {
      floor = pos / 3;
      lo = std::log10(mn > 0 ? mn : floor) - 0.15;
      hi = std::log10(mx) + 0.15;
    } else {
      lo = std::min(0.0, mn);
      hi = mx > lo ? mx + 0.05 * (mx - lo) : lo + 1;
    }
  }
  double unit(double x) const {
    const double v = log ? std::log10(x > 0 ? x : floor) : x;
    return (v - lo) / (hi - lo);
  }
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (log) {
      for (int e = int(std::floor(lo)); e <= int(std::ceil(hi)); ++e)
        for (double m : {1.0, 2.0, 5.0}) {
          if (m != 1.0 && hi - lo > 3) continue;  // many decades: powers of ten only
          const double x = m * std::pow(10.0, e);
          if (std::log10(x) >= lo && std::log10(x) <= hi) t.push_back(x);
        }
    } else {
      for (int i = 0; i <= 5; ++i) t.push_back(lo + (hi - lo) * i / 5);
    }
    return t;
  }
};

std::string plot_svg(const std::vector<Row>& rows, const std::string& title, const std::string& error_name) {
  const int W = 760, H = 480, L = 70, R = 20, T = 42, B = 50;
  std::vector<double> xs, ys;
  for (const Row& r : rows) {
    xs.push_back(r.render_ms);
    ys.push_back(r.rmse[std::size_t(metrics::Channel::Grey)]);
  }
  Axis ax, ay;
  ax.fit(xs);
  ay.fit(ys);
  auto X = [&](double v) { return L + ax.unit(v) * (W - L - R); };
  auto Y = [&](double v) { return H - B - ay.unit(v) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"10\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
    << "<text x=\"" << L << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" << metrics::html_escape(title) << "</text>\n"
    << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"#999\"/>\n";
  for (double t : ax.ticks())
    o << "<line x1=\"" << X(t) << "\" x2=\"" << X(t) << "\" y1=\"" << T << "\" y2=\"" << H - B
      << "\" stroke=\"#eee\"/><text x=\"" << X(t) << "\" y=\"" << H - B + 14 << "\" text-anchor=\"middle\">"
      << number(t, 3) << "</text>\n";
  for (double t : ay.ticks())
    o << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << Y(t) << "\" y2=\"" << Y(t)
      << "\" stroke=\"#eee\"/><text x=\"" << L - 4 << "\" y=\"" << Y(t) + 3 << "\" text-anchor=\"end\">"
      << number(t, 3) << "</text>\n";
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">render time, ms (median"
    << (ax.log ? ", log scale" : "") << ")</text>\n"
    << "<text transform=\"translate(14," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << metrics::html_escape(error_name) << (ay.log ? " (log scale; 0 drawn at the bottom)" : "") << "</text>\n";
  // The front, connected in time order.
  std::vector<CostPoint> pts;
  for (std::size_t i = 0; i < rows.size(); ++i) pts.push_back({xs[i], ys[i]});
  const auto front = pareto_front(pts);
  o << "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"";
  for (std::size_t i : front) o << X(xs[i]) << "," << Y(ys[i]) << " ";
  o << "\"/>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool f = rows[i].front;
    o << "<circle cx=\"" << X(xs[i]) << "\" cy=\"" << Y(ys[i]) << "\" r=\"" << (f ? 4 : 3) << "\" fill=\""
      << (f ? "#d62728" : "#1f77b4") << "\"/><text x=\"" << X(xs[i]) + 5 << "\" y=\"" << Y(ys[i]) - 4
      << "\" font-size=\"8\" fill=\"" << (f ? "#800" : "#555") << "\">" << metrics::html_escape(rows[i].label) << "</text>\n";
  }
  o << "<text x=\"" << W - R << "\" y=\"" << T - 6
    << "\" text-anchor=\"end\" fill=\"#d62728\">red: Pareto front (not dominated in time and error)</text>\n</svg>\n";
  return o.str();
}

// ---- Running -------------------------------------------------------------------------------

AccuracyPlan make_accuracy_plan(const AccuracyArgs& a) {
  AccuracyPlan p;
  if (auto s = study_plan(a.spec)) p = *s;
  else p.base = {std::nullopt, a.spec, a.spec};
  if (p.title.empty()) p.title = "dvrdiff study accuracy " + a.spec;
  p.vary.insert(p.vary.end(), a.vary.begin(), a.vary.end());
  if (!a.reference.empty()) {
    p.reference = {};
    p.reference.label = a.reference;
    if (is_exr_file(a.reference)) p.reference.file = a.reference;
    else p.reference.spec = AccuracyBase{std::nullopt, a.reference, a.reference};
  }
  if (p.vary.empty()) throw Error(ErrorKind::Usage, "--vary: none given (expected KEY=V1,V2,... at least once)");
  if (!p.reference.spec && p.reference.file.empty())
    throw Error(ErrorKind::Usage, "--reference: none given (expected a spec, a preset or a flat EXR)");
  return p;
}

}  // namespace

int run_accuracy(const AccuracyArgs& a, std::ostream& out) {
  if (a.repeats < 1 || a.repeats > 100)
    throw Error(ErrorKind::Usage, "--repeats " + std::to_string(a.repeats) + " (expected 1 to 100)");
  const std::uint64_t record_limit = parse_record_limit(a.max_memory);
  const AccuracyPlan plan = make_accuracy_plan(a);

  (void)plan.base.resolve(a.sets);  // the spec itself, before blaming a varied value
  // Every value alone first, so that a bad key or value is named as given.
  for (const Variation& v : plan.vary)
    for (const Json& value : v.values) {
      std::vector<std::string> sets = a.sets;
      sets.push_back(v.key + "=" + value.dump());
      try {
        (void)plan.base.resolve(sets);
      } catch (const Error& e) {
        throw Error(e.kind() == ErrorKind::Input ? ErrorKind::Input : ErrorKind::Spec,
                    "--vary " + v.key + "=" + value_text(value) + ": " + e.what());
      }
    }
  // Distributed, ranks 1 .. N-1 render and time the combinations; rank 0 only writes.
  const bool distributed = a.transport && a.transport->size() > 1;
  const bool writer = !distributed || a.transport->rank() == 0;
  // The output folder is checked, and its temporary made, before anything is rendered.
  std::optional<AtomicFolder> folder;
  if (!a.output.empty() && writer) folder.emplace(a.output, "study accuracy");
  // The combinations, first variation slowest.
  std::vector<std::vector<std::size_t>> combos{{}};
  for (const Variation& v : plan.vary) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& c : combos)
      for (std::size_t i = 0; i < v.values.size(); ++i) {
        next.push_back(c);
        next.back().push_back(i);
      }
    combos = std::move(next);
  }

  // The reference.
  Image reference;
  std::optional<SampleRecords> reference_records;
  double reference_cut = 1.0;
  const double records_alpha = *std::max_element(a.alphas.begin(), a.alphas.end());
  std::string data_note;
  if (plan.reference.spec) {
    const Spec rs = plan.reference.spec->resolve(a.sets);
    if (rs.image.supersampling != 1) data_note = "the reference is supersampled, so it has no sample records: no NSD";
  }
  if (plan.reference.spec && !(distributed && writer)) {  // distributed, the workers render it
    const Spec rs = plan.reference.spec->resolve(a.sets);
    RenderOptions o;
    o.threads = a.threads;
    o.records = rs.image.supersampling == 1;
    o.records_alpha = records_alpha;
    o.max_record_bytes = record_limit;
    Frame f;
    try {
      f = render(rs, o);
    } catch (const RecordLimitError& e) {
      throw record_limit_error(e, "reference " + plan.reference.label, record_limit, "the largest --alpha");
    }
    reference = std::move(f.image);
    reference_records = std::move(f.records);
    reference_cut = std::min(records_alpha, rs.reconstruction.termination);
  } else if (!plan.reference.spec) {
    if (io::inspect_image_file(plan.reference.file).kind != io::FileKind::FlatExr)
      throw Error(ErrorKind::Input, plan.reference.file + ": not a flat OpenEXR image (expected a flat EXR or a spec)");
    reference = io::read_exr(plan.reference.file).image;
    data_note = "the reference is an image (" + plan.reference.file + "), which has no sample records: no NSD";
  }

  // For the untimed renders that give the data-level metrics: the combinations share the
  // volume and often its classification. The timed repeats render fresh frames.
  Renderer records_renderer;
  auto compute_row = [&](std::size_t index) {
    const auto& combo = combos[index];
    Row row;
    std::vector<std::string> sets = a.sets;
    for (std::size_t k = 0; k < plan.vary.size(); ++k) {
      const Json& value = plan.vary[k].values[combo[k]];
      sets.push_back(plan.vary[k].key + "=" + value.dump());
      row.values.push_back(value_text(value));
      row.label += (row.label.empty() ? "" : " ") + value_text(value);
    }
    Spec spec;
    try {
      spec = plan.base.resolve(sets);
    } catch (const Error& e) {
      throw Error(e.kind(), "combination " + row.label + ": " + e.what());
    }
    if (spec.image.width != reference.width() || spec.image.height != reference.height())
      throw Error(ErrorKind::Input, "reference " + plan.reference.label + ": " + std::to_string(reference.width()) +
                                        "x" + std::to_string(reference.height()) + ", but combination " + row.label + " renders " +
                                        std::to_string(spec.image.width) + "x" + std::to_string(spec.image.height) +
                                        " (expected the same size)");
    progress_line("dvrdiff study accuracy: " + std::to_string(index + 1) + " of " + std::to_string(combos.size()) +
                  ", " + row.label);
    RenderOptions o;
    o.threads = a.threads;
    std::vector<double> render_times, total_times;
    Image image;
    for (int r = 0; r < a.repeats; ++r) {
      const auto t0 = Clock::now();
      const Spec s = plan.base.resolve(sets);
      const Volume volume = data::make_volume(s.scene.volume);
      const auto t1 = Clock::now();
      Frame f = render(s, volume, o);
      const auto t2 = Clock::now();
      render_times.push_back(ms(t1, t2));
      total_times.push_back(ms(t0, t2));
      image = std::move(f.image);
    }
    row.render_ms = median(render_times);
    row.total_ms = median(total_times);
    const metrics::ImageComparison ic = metrics::compare_images(image, reference, {.ssim = false});
    for (std::size_t c = 0; c < metrics::kChannelCount; ++c) {
      row.rmse[c] = ic.channels[c].rmse;
      row.max_abs[c] = ic.channels[c].max_abs;
    }
    if (reference_records && spec.image.supersampling == 1 &&
        spec.algorithm.engine != Engine::Volpack) {
      RenderOptions ro = o;
      ro.records = true;
      ro.records_alpha = records_alpha;
      ro.max_record_bytes = record_limit;
      metrics::DataMetricsOptions dm;
      dm.alphas = a.alphas;
      dm.threads = a.threads;
      dm.cut_alpha_a = std::min(records_alpha, spec.reconstruction.termination);
      dm.cut_alpha_b = reference_cut;
      // Band by band (docs/compare.md): a combination's records are never held whole.
      const int w = spec.image.width, h = spec.image.height;
      metrics::RecordsComparison comparison(w, h, dm);
      try {
        for_each_record_band(
            h, ro, [&](const RenderOptions& band) { return records_renderer.render(spec, band); },
            [&](const Frame& f, const std::array<int, 2>& rows) {
              comparison.add(*f.records, *reference_records, std::size_t(rows[0]) * std::size_t(w),
                             std::size_t(rows[1]) * std::size_t(w));
            });
      } catch (const RecordLimitError& e) {
        throw record_limit_error(e, "combination " + row.label, record_limit, "the largest --alpha");
      }
      const metrics::DataComparison dc = comparison.finish();
      for (const auto& ac : dc.alphas) {
        double sum = 0;
        std::size_t n = 0;
        for (const std::int32_t d : ac.nsd)
          if (d != INT32_MIN) {
            sum += std::abs(double(d));
            ++n;
          }
        row.nsd_mean_abs.push_back(n ? std::optional<double>(sum / double(n)) : std::nullopt);
      }
    }
    return row;
  };
  // Alone, the combinations in order; distributed, one at a time to the next free rank, each
  // timed there with that rank's threads.
  std::vector<Row> rows(combos.size());
  std::vector<std::size_t> order(combos.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<int> ran_on(combos.size(), 0);
  run_items(
      a.transport, order,
      [&](std::size_t i) {
        Row row = compute_row(i);
        if (!distributed) {
          rows[i] = std::move(row);
          return std::string();
        }
        return row_to_json(row, a.transport->rank()).dump();
      },
      [&](std::size_t i, std::string result) {
        if (distributed) rows[i] = row_from_json(Json::parse(result), ran_on[i]);
      });
  if (!writer) return 0;
  {
    std::vector<CostPoint> pts;
    for (const Row& r : rows) pts.push_back({r.render_ms, r.rmse[std::size_t(metrics::Channel::Grey)]});
    for (std::size_t i : pareto_front(pts)) rows[i].front = true;
  }
  const bool with_data = std::any_of(rows.begin(), rows.end(), [](const Row& r) { return !r.nsd_mean_abs.empty(); });

  // CSV.
  std::ostringstream csv;
  csv << "label";
  for (const Variation& v : plan.vary) csv << "," << v.key;
  csv << ",render_ms,total_ms";
  for (const char* m : {"rmse", "max_abs"})
    for (const auto c : metrics::kChannels) csv << "," << m << "_" << metrics::channel_name(c);
  if (with_data)
    for (double al : a.alphas) csv << ",nsd_mean_abs_" << metrics::alpha_text(al);
  csv << ",pareto\n";
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const Row& r : rows) {
    csv << quoted(r.label);
    for (const auto& v : r.values) csv << "," << quoted(v);
    csv << "," << number(r.render_ms, 6) << "," << number(r.total_ms, 6);
    for (const auto* arr : {&r.rmse, &r.max_abs})
      for (double x : *arr) csv << "," << number(x, 8);
    if (with_data)
      for (std::size_t k = 0; k < a.alphas.size(); ++k)
        csv << "," << (k < r.nsd_mean_abs.size() && r.nsd_mean_abs[k] ? number(*r.nsd_mean_abs[k], 6) : "");
    csv << "," << (r.front ? 1 : 0) << "\n";
  }

  if (folder) {
    folder->build([&](const fs::path& dir) {
      write_file_atomically(dir / "accuracy.csv", csv.str());
      write_file_atomically(dir / "accuracy.svg", plot_svg(rows, plan.title, "RMSE of grey against the reference (0-1)"));
    });
    folder->commit();
  }

  if (a.format == "json") {
    Json j = {{"title", plan.title}, {"reference", plan.reference.label}, {"repeats", a.repeats}};
    if (!data_note.empty()) j["data_level"] = data_note;
    Json keys = Json::array();
    for (const Variation& v : plan.vary) keys.push_back(v.key);
    j["vary"] = keys;
    Json list = Json::array();
    for (const Row& r : rows) {
      Json e = {{"label", r.label}, {"values", r.values}, {"render_ms", r.render_ms}, {"total_ms", r.total_ms},
                {"pareto", r.front}};
      for (const auto c : metrics::kChannels) {
        e["rmse"][metrics::channel_name(c)] = r.rmse[std::size_t(c)];
        e["max_abs"][metrics::channel_name(c)] = r.max_abs[std::size_t(c)];
      }
      for (std::size_t k = 0; k < r.nsd_mean_abs.size(); ++k)
        e["nsd_mean_abs"][metrics::alpha_text(a.alphas[k])] = r.nsd_mean_abs[k] ? Json(*r.nsd_mean_abs[k]) : Json();
      list.push_back(e);
    }
    j["rows"] = list;
    if (distributed)
      j["ranks"] = {{"timed_on", a.transport->size() - 1}, {"on_rank_0_node", a.transport->ranks_on_node()},
                    {"threads", a.threads}, {"rank_of_row", ran_on}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << plan.title << "\nreference: " << plan.reference.label << "; times: median of " << a.repeats
      << " (render alone, and end to end with spec, volume and set-up); errors 0-1 scale; * Pareto front\n";
  if (!data_note.empty()) out << "data level: " << data_note << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-34s %10s %10s %10s %10s %10s", "combination", "render ms", "total ms",
                "RMSE grey", "max grey", "RMSE A");
  out << line;
  if (with_data)
    for (double al : a.alphas) out << "  |NSD|" << metrics::alpha_text(al);
  out << "\n";
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%c %-34s %10.4g %10.4g %10.4g %10.4g %10.4g", r.front ? '*' : ' ',
                  r.label.c_str(), r.render_ms, r.total_ms, r.rmse[4], r.max_abs[4], r.rmse[3]);
    out << line;
    for (const auto& n : r.nsd_mean_abs) {
      std::snprintf(line, sizeof line, " %10s", n ? number(*n, 4).c_str() : "-");
      out << line;
    }
    out << "\n";
  }
  if (distributed) {
    out << "timed on " << a.transport->size() - 1 << " ranks, " << a.transport->ranks_on_node()
        << " processes of the job on rank 0's node, " << (a.threads > 0 ? std::to_string(a.threads) : "all")
        << " threads each:";
    for (std::size_t i = 0; i < rows.size(); ++i)
      out << " " << rows[i].label << " on rank " << ran_on[i] << (i + 1 < rows.size() ? "," : "\n");
  }
  if (!a.output.empty()) out << "wrote " << (fs::path(a.output) / "accuracy.csv").string() << " and accuracy.svg\n";
  return 0;
}

}  // namespace dvrdiff::workflow
