// A comparison run (what `dvrdiff compare` does): renderings given as specs, presets or
// already-rendered EXR / deep-EXR files compared at the image and the data level; the paper's Tables 8-9, difference
// images, metric maps, metrics.exr, metrics.json and report.html.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <tbb/task_arena.h>

#include "workflow/compare.hpp"
#include "workflow/data_fit.hpp"
#include "workflow/memory_limit.hpp"
#include "workflow/progress.hpp"
#include "base/atomic_file.hpp"
#include "pipeline/plan.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"
#include "io/png.hpp"
#include "metrics/colormap.hpp"
#include "metrics/metrics.hpp"
#include "metrics/report.hpp"
#include "metrics/report_rays.hpp"
#include "render/render.hpp"
#include "render/renderer.hpp"

namespace dvrdiff::workflow {
namespace {

namespace fs = std::filesystem;
using namespace dvrdiff::metrics;

// One rendering: loaded from files or rendered from a spec.
struct Loaded {
  std::string label, source;
  std::string spec_json;
  std::optional<Spec> spec;  // when rendered from a spec
  std::shared_ptr<const Volume> volume;  // its volume, loaded once (a second render reuses it)
  Image image;
  std::optional<SampleRecords> records;
  // Rendered band by band (render_banded): the records were compared as each band came and
  // are not held; kept instead are each pixel's ray viewer entries and record count.
  bool banded = false;
  int bands = 1;  // the bands it was rendered in
  SampleRecords entries;
  std::vector<std::uint32_t> entry_counts;
  double cut_alpha = 1.0;       // see DataMetricsOptions::cut_alpha_a
  double records_alpha = 1.0;   // what it was rendered with (1 for files)
  // Per pixel, how deep its records must reach past records_alpha (RenderOptions::
  // records_until): as deep as the inputs it is compared with reach the alphas.
  std::vector<float> until;
  // What the render left out of the records (Frame::records_complete_to, records_prefix).
  std::vector<float> complete_to;
  std::vector<std::uint32_t> prefix;
  bool rendered = false;  // from a spec (rendered, or to be rendered)
  bool done = false;      // has its image (and records)
  std::string progress_note;  // ", 2 of 3": which render of the comparison it is
  double render_ms = 0;
  std::array<float, 3> background{0, 0, 0};
  OpticalModel optical = OpticalModel::EmissionAbsorption;
};

std::vector<double> parse_alphas(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    if (item.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(v > 0 && v <= 1))
      throw Error(ErrorKind::Usage, "--alpha " + item + " (expected opacities in (0, 1], e.g. 0.75,0.95)");
    out.push_back(v);
  }
  if (out.empty()) throw Error(ErrorKind::Usage, "--alpha: no threshold given (e.g. 0.75,0.95)");
  return out;
}

struct Bound {
  std::string metric;
  double value;
};

std::vector<Bound> parse_bounds(const std::vector<std::string>& items, const std::vector<double>& alphas) {
  const auto allowed = bound_metric_names(alphas);
  std::vector<Bound> out;
  for (const auto& group : items) {
    std::stringstream s(group);
    std::string item;
    while (std::getline(s, item, ',')) {
      if (item.empty()) continue;
      const auto eq = item.rfind('=');
      if (eq == std::string::npos || eq == 0)
        throw Error(ErrorKind::Usage, "--fail-above " + item + " (expected metric=value, e.g. rmse=2.5)");
      const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw Error(ErrorKind::Usage, "--fail-above: unknown metric \"" + name + "\"; expected one of " + list);
      }
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(v))
        throw Error(ErrorKind::Usage, "--fail-above " + item + ": \"" + value + "\" is not a number");
      out.push_back({name, v});
    }
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Composites records front to back into the image they make (docs/file-formats.md).
// What an embedded spec says about background, termination and optical model.
void read_embedded_spec(Loaded& l) {
  if (l.spec_json.empty()) return;
  try {
    const Spec s = spec_from_layers(Json::parse(l.spec_json), l.source);
    l.background = {float(s.scene.background[0]), float(s.scene.background[1]), float(s.scene.background[2])};
    l.optical = s.optical_model;
    if (s.reconstruction.termination < 1) l.cut_alpha = s.reconstruction.termination;
  } catch (const std::exception&) {
    // A foreign or older spec: keep the defaults (black background, complete records).
  }
}

void load_files(Loaded& l, const std::string& source) {
  // "IMAGE.exr+RECORDS.exr": a flat image with its records.
  std::vector<fs::path> parts;
  if (fs::exists(source)) {
    parts.push_back(source);
  } else {
    std::stringstream s(source);
    std::string item;
    while (std::getline(s, item, '+')) parts.push_back(item);
  }
  std::optional<Image> image;
  for (const auto& p : parts) {
    if (!fs::exists(p)) throw Error(ErrorKind::Input, p.string() + ": no such file");
    if (io::image_magic(p) != io::Magic::Exr) throw Error(ErrorKind::Input, p.string() + ": not an OpenEXR file (expected a flat or deep EXR)");
    const io::FileInfo info = io::inspect_image_file(p);
    if (info.kind == io::FileKind::DeepExr) {
      io::DeepExr d = io::read_deep_exr(p);
      if (l.spec_json.empty()) l.spec_json = d.spec_json;
      l.records = std::move(d.records);
    } else {
      io::ExrImage e = io::read_exr(p);
      l.spec_json = e.spec_json.empty() ? l.spec_json : e.spec_json;
      image = std::move(e.image);
    }
  }
  read_embedded_spec(l);
  if (image) {
    l.image = std::move(*image);
  } else if (l.records) {
    l.image = metrics::flatten_records(*l.records, l.optical);
  }
  if (l.records && (l.records->width() != l.image.width() || l.records->height() != l.image.height()))
    throw Error(ErrorKind::Input, source + ": the image is " + std::to_string(l.image.width()) + "x" +
                                      std::to_string(l.image.height()) + " but the records are " +
                                      std::to_string(l.records->width()) + "x" +
                                      std::to_string(l.records->height()));
}

bool looks_like_file(const std::string& s) {
  if (s.find('/') != std::string::npos || s.find('+') != std::string::npos) return true;
  const std::string ext = fs::path(s).extension().string();
  return ext == ".exr" || ext == ".json" || ext == ".EXR";
}

// How the inputs are rendered: --threads and --max-memory.
struct RenderSettings {
  int threads = 0;
  std::uint64_t record_limit = 0;
  std::string fit;  // --fit-tf
  std::string progress;  // what a render's progress line starts with (progress_bar)
};

RenderOptions render_options(const Loaded& l, double records_alpha, const RenderSettings& settings) {
  RenderOptions o;
  o.threads = settings.threads;
  o.records = l.spec->image.supersampling == 1;
  o.records_alpha = records_alpha;
  o.max_record_bytes = settings.record_limit;
  if (records_alpha < 1) o.records_until = l.until;  // the windows Corr needs (empty for files)
  return o;
}

// Renders `l` band by band (RenderOptions::rows, RecordBands), so that its records
// are never held whole: each band's records go to `take(records, first pixel, end pixel)`,
// called after the first band has set l.complete_to and l.prefix (full size, or empty when
// the engine gives none) and before the band's records are freed, and are then kept only as
// the ray viewer's entries (grouped by `groups`, ReportOptions::ray_groups). The image, and
// everything the records' comparisons read, are the whole render's bits.
void render_banded(Loaded& l, double records_alpha, const RenderSettings& settings, std::size_t groups,
                   const std::function<void(const SampleRecords&, std::size_t, std::size_t)>& take) {
  RenderOptions o = render_options(l, records_alpha, settings);
  const int w = l.spec->image.width, h = l.spec->image.height;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  Renderer renderer;  // what the volume gives (gradients, macrocells, scenes) once for all bands
  l.image = Image(w, h);
  l.complete_to.clear();
  l.prefix.clear();
  std::vector<SampleRecord> kept;
  std::vector<std::uint32_t> kept_counts(n, 0);
  l.entry_counts.assign(n, 0);
  const auto t0 = std::chrono::steady_clock::now();
  bool first = true;
  auto render_band = [&](RenderOptions band) {
    band.progress = progress_bar(settings.progress + " rendering " + l.label + " (" + l.source + ")" +
                                 l.progress_note + ", rows " + std::to_string(band.rows[0]) + " to " +
                                 std::to_string(band.rows[1] - 1) + " of " + std::to_string(h) + ":");
    return renderer.render(*l.spec, *l.volume, band);
  };
  auto take_band = [&](const Frame& f, const std::array<int, 2>& rows) {
    const std::size_t p0 = std::size_t(rows[0]) * std::size_t(w), p1 = std::size_t(rows[1]) * std::size_t(w);
    std::copy(f.image.pixels().begin() + std::ptrdiff_t(p0), f.image.pixels().begin() + std::ptrdiff_t(p1),
              l.image.pixels().begin() + std::ptrdiff_t(p0));
    if (first) {
      if (!f.records_complete_to.empty()) {
        l.complete_to.assign(n, INFINITY);
        l.prefix.assign(n, 0);
      }
      l.records_alpha = records_alpha;
      l.cut_alpha = std::min(records_alpha, l.spec->reconstruction.termination);
      first = false;
    }
    if (!l.complete_to.empty()) {
      std::copy(f.records_complete_to.begin() + std::ptrdiff_t(p0), f.records_complete_to.begin() + std::ptrdiff_t(p1),
                l.complete_to.begin() + std::ptrdiff_t(p0));
      std::copy(f.records_prefix.begin() + std::ptrdiff_t(p0), f.records_prefix.begin() + std::ptrdiff_t(p1),
                l.prefix.begin() + std::ptrdiff_t(p0));
    }
    take(*f.records, p0, p1);
    for (std::size_t p = p0; p < p1; ++p) {
      const auto recs = f.records->pixel(p);
      l.entry_counts[p] = std::uint32_t(recs.size());
      kept_counts[p] = std::uint32_t(append_entry_records(recs, groups, kept));
    }
  };
  int bands = 0;
  try {
    bands = for_each_record_band(h, o, render_band, take_band);
  } catch (const RecordLimitError& e) {
    throw record_limit_error(e, l.label + " (" + l.source + ")", settings.record_limit,
                             records_alpha < 1 ? "the largest --alpha" : "");
  }
  l.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  l.entries = SampleRecords::from_counts(w, h, kept_counts, std::move(kept));
  l.records.reset();
  l.banded = true;
  l.bands = bands;
  l.done = true;
}

void render_loaded(Loaded& l, double records_alpha, const RenderSettings& settings) {
  RenderOptions o = render_options(l, records_alpha, settings);
  if (!o.records && !l.done)
    std::cerr << "dvrdiff compare: " << l.label << " (" << l.source
              << "): image.supersampling > 1, so no sample records: image-level metrics only\n";
  o.progress = progress_bar(settings.progress + " rendering " + l.label + " (" + l.source + ")" + l.progress_note + ":");
  const auto t0 = std::chrono::steady_clock::now();
  Frame f;
  try {
    f = render(*l.spec, *l.volume, o);
  } catch (const RecordLimitError& e) {
    throw record_limit_error(e, l.label + " (" + l.source + ")", settings.record_limit,
                             records_alpha < 1 ? "the largest --alpha" : "");
  }
  l.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  l.image = std::move(f.image);
  l.records = std::move(f.records);
  l.complete_to = std::move(f.records_complete_to);
  l.prefix = std::move(f.records_prefix);
  l.records_alpha = records_alpha;
  l.cut_alpha = std::min(records_alpha, l.spec->reconstruction.termination);
  l.done = true;
}

// Whether the records of a render cut at `alpha` hold every contribution anyway: early
// termination stops the pixel no later than the records stop.
bool records_complete_at(const Spec& spec, double alpha) {
  if (!(alpha < 1)) return true;
  const Plan plan = make_plan(spec, RenderOptions{});
  return plan.early_termination && plan.termination <= alpha;
}

// Files are read here; a spec or preset is loaded with its volume, and rendered later
// (run_compare plans the order and each input's records).
Loaded load_input(const std::string& label, const std::string& source, const std::string& shown,
                  std::vector<std::string> sets, const std::vector<std::string>& own_sets,
                  const RenderSettings& settings) {
  Loaded l;
  l.label = label;
  l.source = shown;
  const bool exists = fs::exists(source);
  const std::string ext = lower(fs::path(source).extension().string());
  if ((exists && (io::image_magic(source) == io::Magic::Exr || ext == ".exr")) || (!exists && source.find('+') != std::string::npos)) {
    if (!own_sets.empty())
      throw Error(ErrorKind::Usage, source + ": --set-a and --set-b apply to specs and presets, not to EXR files");
    load_files(l, source);
    l.done = true;
    return l;
  }
  if (!exists && looks_like_file(source)) throw Error(ErrorKind::Input, source + ": no such file");
  if (exists && io::image_magic(source) == io::Magic::Png)
    throw Error(ErrorKind::Input, source +
                                      ": a PNG image (8 bits, composited over the background) is not compared: its "
                                      "opacity is gone (expected the OpenEXR image or the spec it was rendered from)");
  sets.insert(sets.end(), own_sets.begin(), own_sets.end());
  l.spec = load_spec(source, sets);
  l.volume = std::make_shared<const Volume>(data::make_volume(l.spec->scene.volume));
  fit_and_advise(*l.spec, *l.volume, settings.fit, "dvrdiff compare: " + label + " (" + shown + ")");
  l.spec_json = dump_spec(*l.spec);
  l.background = {float(l.spec->scene.background[0]), float(l.spec->scene.background[1]),
                  float(l.spec->scene.background[2])};
  l.optical = l.spec->optical_model;
  l.rendered = true;
  return l;
}

std::string safe(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  return s;
}

struct MapWriter {
  fs::path dir;
  std::string spec_json;
  bool enabled = true;

  // Writes the map in both colormaps; returns the figure.
  ReportFigure write(const std::string& group, const std::string& title, const std::string& stem,
                     std::span<const float> values, int w, int h, std::optional<Range> fixed = std::nullopt) {
    ReportFigure f;
    f.group = group;
    f.title = title;
    std::size_t undefined = 0;
    for (const float v : values) undefined += !std::isfinite(v);
    const auto range = fixed ? fixed : finite_range(values);
    MapLegend legend;
    legend.title = title;
    legend.undefined_count = undefined;
    const Range r = range.value_or(Range{0, 1});
    for (const Colormap c : {Colormap::Rainbow, Colormap::Viridis}) {
      const fs::path p = dir / (stem + "_" + colormap_name(c) + ".png");
      write_rgb_png(map_with_colorbar(values, w, h, c, r, legend), p, spec_json);
      (c == Colormap::Rainbow ? f.rainbow : f.viridis) = p;
    }
    return f;
  }
};

std::vector<float> to_float(const std::vector<std::int32_t>& v) {
  std::vector<float> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] < 0 ? NAN : float(v[i]);
  return out;
}

void write_pair_files(PairResult& pr, const Loaded& test, const Loaded& ref, const fs::path& dir,
                      const fs::path& top) {
  fs::create_directories(dir);
  const int w = test.image.width(), h = test.image.height();
  MapWriter mw{dir, ""};
  // Renderings (already written at the top) and |A - B|.
  pr.figures.push_back({"renderings", test.label + " (" + test.source + ")", top / (safe(test.label) + ".png"), {}});
  pr.figures.push_back({"renderings", ref.label + " (" + ref.source + ")", top / (safe(ref.label) + ".png"), {}});
  Image diff = difference_image(test.image, ref.image);
  {
    io::write_png(diff, {0, 0, 0}, dir / "diff_rgb.png", "");
    float mx = 0;
    for (const auto& p : diff.pixels()) mx = std::max({mx, p.r, p.g, p.b});
    Image scaled = diff;
    const float k = mx > 0 ? 1.0f / mx : 1.0f;
    for (auto& p : scaled.pixels()) p = {p.r * k, p.g * k, p.b * k, 1.0f};
    io::write_png(scaled, {0, 0, 0}, dir / "diff_rgb_scaled.png", "");
    char t[96];
    std::snprintf(t, sizeof t, "|%s - %s| RGB, scaled by %.4g (max difference %.4g)", test.label.c_str(),
                  ref.label.c_str(), double(k), double(mx));
    pr.figures.push_back({"renderings", t, dir / "diff_rgb_scaled.png", {}});
  }
  const std::string pl = test.label + "-" + ref.label;
  for (const Channel c : kChannels) {
    std::vector<float> plane(diff.pixel_count());
    if (c == Channel::Grey) {
      plane = diff.find_channel("grey")->values;
    } else {
      for (std::size_t i = 0; i < plane.size(); ++i) {
        const Rgba& p = diff.pixels()[i];
        plane[i] = c == Channel::R ? p.r : c == Channel::G ? p.g : c == Channel::B ? p.b : p.a;
      }
    }
    float mx = 0;
    for (const float v : plane) mx = std::max(mx, v);
    pr.figures.push_back(mw.write("difference images |" + test.label + " - " + ref.label + "| (0-1 scale)",
                                  "|" + pl + "| " + channel_name(c), "diff_" + lower(channel_name(c)), plane, w,
                                  h, Range{0, mx > 0 ? double(mx) : 1.0}));
  }
  // Metric maps, and every metric as a float channel of metrics.exr (NaN = undefined).
  if (pr.has_data) {
    for (const auto& ac : pr.data.alphas) {
      const std::string a = alpha_text(ac.alpha);
      const std::string group = "data level, alpha = " + a;
      const auto ns_a = to_float(ac.a.ns), ns_b = to_float(ac.b.ns);
      pr.figures.push_back(mw.write(group, "NS " + test.label + " a=" + a, std::string("ns_") + safe(test.label) + "_" + a, ns_a, w, h));
      pr.figures.push_back(mw.write(group, "NS " + ref.label + " a=" + a, std::string("ns_") + safe(ref.label) + "_" + a, ns_b, w, h));
      const auto nsd = ac.nsd_float();
      pr.figures.push_back(mw.write(group, "NSD " + pl + " a=" + a, "nsd_" + a, nsd, w, h));
      for (const Channel c : kChannels)
        pr.figures.push_back(mw.write(group, std::string("Corr ") + channel_name(c) + " a=" + a,
                                      "corr_" + lower(channel_name(c)) + "_" + a, ac[c].map, w, h, Range{-1, 1}));
      pr.figures.push_back(mw.write(group, "depth " + test.label + " a=" + a, std::string("depth_") + safe(test.label) + "_" + a,
                                    ac.a.depth, w, h));
      pr.figures.push_back(mw.write(group, "depth " + ref.label + " a=" + a, std::string("depth_") + safe(ref.label) + "_" + a,
                                    ac.b.depth, w, h));
      pr.figures.push_back(mw.write(group, "cells " + test.label + " a=" + a, std::string("cells_") + safe(test.label) + "_" + a,
                                    to_float(ac.a.cells), w, h));
      pr.figures.push_back(mw.write(group, "cells " + ref.label + " a=" + a, std::string("cells_") + safe(ref.label) + "_" + a,
                                    to_float(ac.b.cells), w, h));
      diff.set_channel("NS_" + test.label + "_" + a, ns_a);
      diff.set_channel("NS_" + ref.label + "_" + a, ns_b);
      diff.set_channel("NSD_" + a, nsd);
      for (const Channel c : kChannels) diff.set_channel(std::string("Corr_") + channel_name(c) + "_" + a, ac[c].map);
      diff.set_channel("depth_" + test.label + "_" + a, ac.a.depth);
      diff.set_channel("depth_" + ref.label + "_" + a, ac.b.depth);
      diff.set_channel("cells_" + test.label + "_" + a, to_float(ac.a.cells));
      diff.set_channel("cells_" + ref.label + "_" + a, to_float(ac.b.cells));
    }
    diff.set_channel("records_" + test.label, to_float(pr.data.records_a));
    diff.set_channel("records_" + ref.label, to_float(pr.data.records_b));
  }
  io::write_exr(diff, dir / "metrics.exr", "");
}

}  // namespace

int run_compare(const CompareArgs& args, std::ostream& out) {
  const std::vector<double> alphas = parse_alphas(args.alphas);
  const std::vector<Bound> bounds = parse_bounds(args.fail_above, alphas);
  Pairing pairing = Pairing::Auto;
  if (args.pairing == "index") pairing = Pairing::Index;
  else if (args.pairing == "registered") pairing = Pairing::Registered;
  const metrics::CorrReading corr = metrics::parse_corr_reading(args.corr);
  if (args.reference.empty() && args.inputs.size() != 2)
    throw Error(ErrorKind::Usage, "give two inputs A B, or any number with --reference R (got " +
                                      std::to_string(args.inputs.size()) + ")");
  if (!args.reference.empty() && args.inputs.empty())
    throw Error(ErrorKind::Usage, "give at least one input to compare against --reference");
  const double alpha_max = *std::max_element(alphas.begin(), alphas.end());
  const RenderSettings settings{args.threads, parse_record_limit(args.max_memory), args.fit,
                                args.progress.empty() ? "dvrdiff compare:" : args.progress};
  // The output folder is checked, and its temporary made, before anything is rendered.
  std::optional<AtomicFolder> folder;
  if (!args.output.empty() && !args.within) folder.emplace(args.output, "compare");
  auto shown = [&](const std::string& path) { return args.within ? args.within->shown(path) : path; };

  // Labels: A, B, C, ... for the inputs; the reference, when not one of them, is R.
  std::vector<std::unique_ptr<Loaded>> loaded;
  const std::vector<std::string> none;
  for (std::size_t i = 0; i < args.inputs.size(); ++i) {
    const std::string label = i < args.labels.size() ? args.labels[i]
                              : i < 26                ? std::string(1, char('A' + i))
                                                      : "I" + std::to_string(i + 1);
    const auto& own = i == 0 ? args.sets_a : i == 1 ? args.sets_b : none;
    loaded.push_back(std::make_unique<Loaded>(
        load_input(label, args.inputs[i], shown(args.inputs[i]), args.sets, own, settings)));
  }
  std::vector<std::pair<Loaded*, Loaded*>> pair_ptrs;  // (test, reference)
  if (args.reference.empty()) {
    pair_ptrs.emplace_back(loaded[0].get(), loaded[1].get());
  } else {
    Loaded* ref = nullptr;
    for (auto& l : loaded)
      if (l->source == shown(args.reference)) ref = l.get();
    if (!ref) {
      const std::string label = args.reference_label.empty() ? "R" : args.reference_label;
      loaded.push_back(std::make_unique<Loaded>(
          load_input(label, args.reference, shown(args.reference), args.sets, none, settings)));
      ref = loaded.back().get();
    }
    for (auto& l : loaded)
      if (l.get() != ref) pair_ptrs.emplace_back(l.get(), ref);
  }

  // Sizes first, naming both inputs (the metrics' own message knows no file names), and
  // before anything is rendered.
  auto size_of = [](const Loaded& l) {
    return l.spec ? std::array<int, 2>{l.spec->image.width, l.spec->image.height}
                  : std::array<int, 2>{l.image.width(), l.image.height()};
  };
  for (const auto& [t, r] : pair_ptrs) {
    auto text = [&](const Loaded& l) { return std::to_string(size_of(l)[0]) + "x" + std::to_string(size_of(l)[1]); };
    if (size_of(*t) != size_of(*r))
      throw Error(ErrorKind::Size, "the images differ in size: " + t->label + " (" + t->source + ") is " +
                                        text(*t) + ", " + r->label + " (" + r->source + ") is " + text(*r));
  }

  // One render per input, its records planned from the metrics. Corr's window at an alpha
  // ends where the later of the two renderings reaches it, so records cut at the largest
  // alpha may lack what a comparison reads when the rendering goes on past it:
  // * an input whose rendering stops there anyway (early termination at or below alpha_max)
  //   has all its records when cut there: it renders first;
  // * then the ray casts that would be cut, with every record (a ray's records are one per
  //   sample: complete they cost little more than cut);
  // * then the object-order inputs, which keep their records past alpha_max as deep as their
  //   partners reach the alphas (RenderOptions::records_until). Of two object-order inputs cut
  //   at alpha_max, the first (cell projection, whose records are one per cell and pixel, when
  //   there is one) renders with every record, since neither can know how deep the other
  //   will reach; the second then keeps what the first's crossings need. No input is
  //   rendered twice. An input compared with several (the reference) renders after them.
  auto partners_of = [&](const Loaded* l) {
    std::vector<const Loaded*> out;
    for (const auto& [t, r] : pair_ptrs) {
      if (t == l) out.push_back(r);
      if (r == l) out.push_back(t);
    }
    return out;
  };
  auto cut_at_alpha = [&](const Loaded& l) {
    return l.rendered && !records_complete_at(*l.spec, alpha_max) && l.spec->image.supersampling == 1;
  };
  auto ray_cast = [](const Loaded& l) { return l.spec->algorithm.engine == Engine::Raycast; };
  std::vector<Loaded*> order;
  for (auto& l : loaded)
    if (l->rendered && !cut_at_alpha(*l)) order.push_back(l.get());
  for (auto& l : loaded)
    if (cut_at_alpha(*l) && ray_cast(*l)) order.push_back(l.get());
  // Of two object-order inputs the first may be rendered again: cell projection first, its
  // frames being cheaper than splatting's (one record per cell and pixel, not per splat).
  auto cells = [](const Loaded& l) {
    return l.spec->reconstruction.footprint.profile == FootprintProfile::CellProjection;
  };
  for (const bool cell_pass : {true, false})
    for (auto& l : loaded)
      if (cut_at_alpha(*l) && !ray_cast(*l) && cells(*l) == cell_pass && partners_of(l.get()).size() == 1)
        order.push_back(l.get());
  for (auto& l : loaded)
    if (cut_at_alpha(*l) && !ray_cast(*l) && partners_of(l.get()).size() > 1) order.push_back(l.get());
  // Rendered before any partner has records, an input keeps its own records' window at
  // every pixel; after one, only where a partner reaches an alpha, as deep as it does.
  auto deepen_from_partners = [&](Loaded& l) {
    bool known = false;
    for (const Loaded* partner : partners_of(&l)) known = known || (partner->done && partner->records);
    l.until.assign(std::size_t(size_of(l)[0]) * std::size_t(size_of(l)[1]),
                   known ? -INFINITY : std::numeric_limits<float>::lowest());
    for (const Loaded* partner : partners_of(&l))
      if (partner->done && partner->records) deepen_records_until(l.until, *partner->records, alphas);
  };
  // An object-order input cut at alpha_max with an object-order partner still to render.
  auto before_object_order_partner = [&](const Loaded& l) {
    if (!cut_at_alpha(l) || ray_cast(l)) return false;
    for (const Loaded* partner : partners_of(&l))
      if (!partner->done && cut_at_alpha(*partner) && !ray_cast(*partner)) return true;
    return false;
  };
  auto data_options = [&](const Loaded& t, const Loaded& r) {
    DataMetricsOptions o;
    o.alphas = alphas;
    o.pairing = pairing;
    o.corr = corr;
    o.cut_alpha_a = t.cut_alpha;
    o.cut_alpha_b = r.cut_alpha;
    o.complete_to_a = t.complete_to;
    o.complete_to_b = r.complete_to;
    o.prefix_a = t.prefix;
    o.prefix_b = r.prefix;
    o.threads = args.threads;
    return o;
  };
  // An object-order input whose partners all have their records when it renders is rendered
  // band by band, each band compared as it comes (RecordsComparison): its records, often
  // hundreds of overlapping splats per pixel, are never held whole. The numbers are the same
  // bits as from the whole records.
  std::vector<std::optional<DataComparison>> banded_data(pair_ptrs.size());
  const std::size_t groups = ReportOptions{}.ray_groups;
  auto can_band = [&](const Loaded& l) {
    if (!l.rendered || ray_cast(l) || l.spec->image.supersampling != 1 ||
        l.spec->algorithm.engine == Engine::Volpack)
      return false;
    for (const Loaded* partner : partners_of(&l))
      if (!partner->done || !partner->records) return false;
    return true;
  };
  auto render_by_bands = [&](Loaded& l, double records_alpha) {
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < pair_ptrs.size(); ++k)
      if (pair_ptrs[k].first == &l || pair_ptrs[k].second == &l) mine.push_back(k);
    std::vector<std::optional<RecordsComparison>> comparisons(pair_ptrs.size());
    render_banded(l, records_alpha, settings, groups, [&](const SampleRecords& band, std::size_t p0, std::size_t p1) {
      for (const std::size_t k : mine) {
        const auto [t, r] = pair_ptrs[k];
        if (!comparisons[k]) comparisons[k].emplace(size_of(l)[0], size_of(l)[1], data_options(*t, *r));
        comparisons[k]->add(t == &l ? band : *t->records, r == &l ? band : *r->records, p0, p1);
      }
    });
    for (const std::size_t k : mine) banded_data[k] = comparisons[k]->finish();
  };
  for (std::size_t k = 0; k < order.size(); ++k) {
    Loaded& l = *order[k];
    l.progress_note = ", " + std::to_string(k + 1) + " of " + std::to_string(order.size());
    if ((cut_at_alpha(l) && ray_cast(l)) || before_object_order_partner(l)) {
      render_loaded(l, 1.0, settings);
      continue;
    }
    if (cut_at_alpha(l)) deepen_from_partners(l);
    if (can_band(l))
      render_by_bands(l, alpha_max);
    else
      render_loaded(l, alpha_max, settings);
  }
  auto rendered_before = [&](const Loaded* a, const Loaded* b) {
    const auto ia = std::find(order.begin(), order.end(), a), ib = std::find(order.begin(), order.end(), b);
    return ia != order.end() && ib != order.end() && ia < ib;
  };

  // Metrics. A pair whose records turn out cut where Corr reads them has the side rendered
  // first rendered again as deep as the other (said on stderr). The plan above leaves no
  // such pair (the first of two object-order inputs keeps every record); this stays as the
  // net for inputs it does not foresee.
  std::vector<PairResult> pairs(pair_ptrs.size());
  std::vector<ReportInput> report_inputs;
  report_inputs.reserve(loaded.size());
  double metrics_ms = 0;
  auto compute = [&](std::size_t k) {
    const auto t0 = std::chrono::steady_clock::now();
    auto [t, r] = pair_ptrs[k];
    PairResult& pr = pairs[k];
    pr.image = compare_images(t->image, r->image);
    pr.has_data = (t->records || t->banded) && (r->records || r->banded);
    if (banded_data[k])
      pr.data = *banded_data[k];
    else if (pr.has_data)
      pr.data = compare_records(*t->records, *r->records, data_options(*t, *r));
    metrics_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    compute(k);
    std::size_t cut = 0;
    if (pairs[k].has_data)
      for (const auto& ac : pairs[k].data.alphas) cut += ac.records_cut;
    if (cut == 0) continue;
    bool again = false;
    for (auto [side, other] : {pair_ptrs[k], std::pair{pair_ptrs[k].second, pair_ptrs[k].first}})
      if (cut_at_alpha(*side) && !ray_cast(*side) && rendered_before(side, other)) {
        std::cerr << "dvrdiff compare: " << side->label << ": Corr needs " << side->label
                  << "'s records deeper than where it reaches alpha " << alpha_max << " at " << cut
                  << " pixel comparisons (" << side->label << " and " << other->label
                  << " both stop recording there while rendering on); rendering " << side->label
                  << " again with records as deep as " << other->label << "'s\n";
        deepen_from_partners(*side);
        side->progress_note = ", again";
        render_loaded(*side, alpha_max, settings);
        // A partner rendered band by band compared its bands with the side's old records.
        for (Loaded* partner : {pair_ptrs[k].first, pair_ptrs[k].second})
          if (partner->banded) {
            partner->progress_note = ", again";
            render_by_bands(*partner, partner->records_alpha);
          }
        again = true;
      }
    if (again)
      for (std::size_t j = 0; j <= k; ++j) compute(j);
  }

  for (auto& l : loaded) {
    ReportInput ri;
    ri.label = l->label;
    ri.source = l->source;
    ri.spec_json = l->spec_json;
    ri.image = &l->image;
    ri.records = l->records ? &*l->records : nullptr;
    if (l->banded) {
      ri.entries = &l->entries;
      ri.entry_counts = l->entry_counts;
    }
    ri.background = l->background;
    report_inputs.push_back(ri);
  }
  auto input_of = [&](const Loaded* l) {
    for (auto& ri : report_inputs)
      if (ri.label == l->label) return &ri;
    return &report_inputs.front();
  };
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs[k].test = input_of(pair_ptrs[k].first);
    pairs[k].reference = input_of(pair_ptrs[k].second);
  }

  // Bounds.
  std::vector<std::string> failed;
  Json bounds_json = Json::array();
  for (const auto& b : bounds)
    for (const auto& pr : pairs) {
      const auto v = bound_metric_value(pr, b.metric);
      Json bj{{"pair", pr.label()}, {"metric", b.metric}, {"bound", b.value}};
      if (!v) {
        std::cerr << "dvrdiff compare: " << pr.label() << ": " << b.metric
                  << " is undefined (no records, or no pixel where it is defined); bound not checked\n";
        bj["value"] = nullptr;
        bj["exceeded"] = false;
      } else {
        bj["value"] = *v;
        bj["exceeded"] = *v > b.value;
        if (*v > b.value) {
          std::ostringstream s;
          s << pr.label() << ": " << b.metric << " = " << format_value(*v) << " > " << format_value(b.value);
          failed.push_back(s.str());
        }
      }
      bounds_json.push_back(bj);
    }

  Json j = to_json(pairs, alphas);
  j["bounds"] = bounds_json;
  Json timing;
  for (const auto& l : loaded) timing["render_ms_" + l->label] = l->rendered ? Json(l->render_ms) : Json(nullptr);
  for (const auto& l : loaded) timing["render_bands_" + l->label] = l->rendered ? Json(l->bands) : Json(nullptr);
  timing["metrics_ms"] = metrics_ms;
  j["timing"] = timing;

  auto write_outputs = [&](const fs::path& dir) {
    for (const auto& l : loaded)
      io::write_png(l->image, l->background, dir / (safe(l->label) + ".png"), l->spec_json);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const fs::path pd = pairs.size() == 1 ? dir : dir / safe(pair_ptrs[k].first->label + "-" + pair_ptrs[k].second->label);
      write_pair_files(pairs[k], *pair_ptrs[k].first, *pair_ptrs[k].second, pd, dir);
    }
    write_file_atomically(dir / "metrics.json", json_dump(j, 2) + "\n");
    ReportOptions ro;
    ro.command_line = args.command_line;
    ro.alphas = alphas;
    ro.failed = failed;
    ro.form = parse_enum<ReportForm>(kReportForms, args.report, "--report");
    write_report(dir / "report.html", report_inputs, pairs, ro);
    if (args.figures)
      for (const PairResult& pr : pairs) args.figures->insert(args.figures->end(), pr.figures.begin(), pr.figures.end());
  };
  if (folder) {
    folder->build(write_outputs);
    folder->commit();
  } else if (!args.output.empty()) {  // inside a study's folder
    std::error_code ec;
    fs::create_directories(args.output, ec);
    if (ec || !fs::is_directory(args.output))
      throw Error(ErrorKind::Output, args.output + ": cannot create the output folder (" + ec.message() + ")");
    write_outputs(args.output);
  }

  if (args.format == "json") {
    out << json_dump(j, 2) << "\n";
  } else {
    out << format_text(pairs, alphas);
    // A study links the reports from its index instead.
    if (!args.output.empty() && !args.within)
      out << "\nwrote " << shown((fs::path(args.output) / "report.html").string()) << "\n";
  }
  for (const auto& f : failed) std::cerr << "dvrdiff compare: bound exceeded: " << f << "\n";
  return failed.empty() ? 0 : static_cast<int>(ExitCode::BoundExceeded);
}

}  // namespace dvrdiff::workflow
