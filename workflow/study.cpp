// dvrdiff study list | show | run: the paper's experiments as study files (studies/*.json,
// carried by the command). A study names its renderings (spec patches over a common base)
// and the comparisons to run between them; `run` resolves every spec, runs each comparison
// as `dvrdiff compare` would, renders the threshold maps of single renderings (the paper's
// Fig. 5), and writes one folder per comparison or map set plus an index.
#include "workflow/study.hpp"

#include "explain/explain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <sstream>

#include "workflow/compare.hpp"
#include "workflow/data_fit.hpp"
#include "workflow/distribute.hpp"
#include "workflow/embedded_studies.hpp"
#include "workflow/memory_limit.hpp"
#include "workflow/progress.hpp"
#include "base/atomic_file.hpp"
#include "base/enum_table.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "explain/explain.hpp"
#include "data/generators.hpp"
#include "io/exr.hpp"
#include "io/png.hpp"
#include "metrics/colormap.hpp"
#include "metrics/metrics.hpp"
#include "metrics/report.hpp"
#include "render/render.hpp"
#include "render/renderer.hpp"

namespace dvrdiff::workflow {

namespace fs = std::filesystem;

std::string names_of_studies() {
  std::string list;
  for (const auto& e : embedded_studies()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  return list;
}

Study find_study(const std::string& name_or_file) {
  for (const auto& e : embedded_studies())
    if (e.name == name_or_file) return parse_study(std::string(e.text), "study " + name_or_file);
  if (fs::is_regular_file(name_or_file)) {
    std::ifstream in(name_or_file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in && !in.eof()) throw Error(ErrorKind::Input, name_or_file + ": cannot be read");
    return parse_study(text.str(), name_or_file);
  }
  throw Error(ErrorKind::Usage, "study \"" + name_or_file + "\": neither a built-in study (" +
                                    names_of_studies() + ") nor a study file");
}

namespace {

using metrics::html_escape;

// A volume file that is not there fails the study before anything is rendered, naming the
// file (an Input error: exit 3), rather than after the renderings that do not need it.
void check_volume_file(const Json& spec, const std::string& where) {
  const auto scene = spec.find("scene");
  if (scene == spec.end() || !scene->is_object()) return;
  const auto volume = scene->find("volume");
  if (volume == scene->end() || !volume->is_object() || !volume->contains("file")) return;
  const Json& file = (*volume)["file"];
  if (!file.is_string()) return;  // load_spec has reported it
  const std::string path = file.get<std::string>();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(ErrorKind::Input, where + ": volume file " + path + ": no such file" +
                                      (path.find("brainsmall") != std::string::npos
                                           ? " (the UNC MRI head of Debian's libvolpack1-dev package)"
                                           : ""));
}

// Renders each image of `m` once with records and writes, per image and threshold, the NS
// map in both colormaps (ns_ID_ALPHA_{rainbow,viridis}.png, black where the threshold is
// not reached), every map as a float channel NS_ID_ALPHA of ns.exr (NaN where not
// reached), the renderings as ID.png and the summaries as maps.json. Returns the table.
std::string run_maps(const StudyMaps& m, const Study& study, const std::map<std::string, fs::path>& spec_files,
                     const fs::path& dir, int threads, std::uint64_t record_limit, const std::string& progress) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::Output, dir.string() + ": cannot create the folder (" + ec.message() + ")");
  const double alpha_max = *std::max_element(m.alphas.begin(), m.alphas.end());
  std::ostringstream table;
  table << "NS (number of samples until the accumulated opacity reaches alpha): pixels reaching it, (min, max) mean\n";
  char line[160];
  std::snprintf(line, sizeof line, "%-8s %7s %9s %9s %6s %6s %9s\n", "image", "alpha", "reached", "%reached", "min",
                "max", "mean");
  table << line;
  Json report = {{"study", study.name}, {"name", m.name}, {"title", m.title}, {"alphas", m.alphas},
                 {"images", Json::array()}};
  Image channels;
  Renderer renderer;  // the map's images share their volume and usually its classification
  for (const auto& id : m.images) {
    const Spec spec = load_spec(spec_files.at(id).string());
    if (spec.image.supersampling != 1)
      throw Error(ErrorKind::Spec, study.source + ": maps " + m.name + ": image " + id + ": image.supersampling " +
                                       std::to_string(spec.image.supersampling) +
                                       " (expected 1: NS maps need the sample records of single rays)");
    RenderOptions o;
    o.threads = threads;
    o.records = true;
    o.records_alpha = alpha_max;
    o.max_record_bytes = record_limit;
    o.progress = progress_bar(progress + " rendering " + id + ":");
    Frame f;
    try {
      f = renderer.render(spec, o);
    } catch (const RecordLimitError& e) {
      throw record_limit_error(e, study.source + ": maps " + m.name + ": image " + id, record_limit, "");
    }
    const std::string spec_json = dump_spec(spec);
    const std::array<float, 3> background{float(spec.scene.background[0]), float(spec.scene.background[1]),
                                          float(spec.scene.background[2])};
    io::write_png(f.image, background, dir / (id + ".png"), spec_json);
    if (channels.width() == 0) channels = Image(f.image.width(), f.image.height());
    if (channels.width() != f.image.width() || channels.height() != f.image.height())
      throw Error(ErrorKind::Input, study.source + ": maps " + m.name + ": image " + id +
                                        " differs in size from the first image of the set");
    Json entry = {{"id", id}, {"width", f.image.width()}, {"height", f.image.height()},
                  {"pixels", f.image.pixel_count()}, {"alphas", Json::array()}};
    for (const auto& im : study.images)
      if (im.id == id) entry["label"] = im.label;
    for (const double alpha : m.alphas) {
      const metrics::ThresholdMaps t = metrics::threshold_maps(*f.records, alpha, threads);
      const metrics::Summary ns = metrics::summarize(std::span<const std::int32_t>(t.ns));
      std::vector<float> values(t.ns.size());
      for (std::size_t p = 0; p < values.size(); ++p) values[p] = t.ns[p] < 0 ? NAN : float(t.ns[p]);
      const std::string a = metrics::alpha_text(alpha);
      metrics::MapLegend legend;
      legend.title = "NS " + id + " a=" + a;
      legend.undefined_count = f.image.pixel_count() - t.reached;
      const metrics::Range range = metrics::finite_range(values).value_or(metrics::Range{0, 1});
      for (const metrics::Colormap c : {metrics::Colormap::Rainbow, metrics::Colormap::Viridis})
        metrics::write_rgb_png(metrics::map_with_colorbar(values, f.image.width(), f.image.height(), c, range, legend),
                               dir / ("ns_" + id + "_" + a + "_" + metrics::colormap_name(c) + ".png"), spec_json);
      channels.set_channel("NS_" + id + "_" + a, std::move(values));
      const double percent = 100.0 * double(t.reached) / double(std::max<std::size_t>(1, f.image.pixel_count()));
      Json summary = Json(nullptr);
      if (ns.count > 0) summary = {{"count", ns.count}, {"min", ns.min}, {"max", ns.max}, {"mean", ns.mean}};
      entry["alphas"].push_back({{"alpha", alpha}, {"reached", t.reached}, {"with_records", t.with_records},
                                 {"reached_percent", percent}, {"ns", summary}});
      if (ns.count > 0)
        std::snprintf(line, sizeof line, "%-8s %7s %9zu %9.2f %6.0f %6.0f %9.3f\n", id.c_str(), a.c_str(), t.reached,
                      percent, ns.min, ns.max, ns.mean);
      else
        std::snprintf(line, sizeof line, "%-8s %7s %9zu %9.2f %6s %6s %9s\n", id.c_str(), a.c_str(), t.reached,
                      percent, "-", "-", "-");
      table << line;
    }
    report["images"].push_back(std::move(entry));
  }
  io::write_exr(channels, dir / "ns.exr", "");
  write_file_atomically(dir / "maps.json", report.dump(2) + "\n");
  return table.str();
}

// A comparison's pictures on the study's index, small, each a link to the comparison's
// report: the renderings (once each), the scaled difference images and the NSD maps.
std::string thumbnails(const std::vector<metrics::ReportFigure>& figures, const fs::path& dir,
                       const std::string& report) {
  std::ostringstream html;
  std::set<std::string> seen;
  html << "<div class=\"thumbs\">";
  for (const metrics::ReportFigure& f : figures) {
    const bool wanted = f.group == "renderings" || f.title.rfind("NSD ", 0) == 0;
    const std::string path = f.rainbow.lexically_relative(dir).generic_string();
    if (!wanted || path.empty() || !seen.insert(path).second) continue;
    html << "<figure><a href=\"" << html_escape(report) << "\"><img alt=\"" << html_escape(f.title) << "\" src=\""
         << html_escape(path) << "\"></a><figcaption>" << html_escape(f.title) << "</figcaption></figure>";
  }
  html << "</div>\n";
  return html.str();
}

bool wanted(const StudyRunArgs& a, const std::string& name) {
  return a.only.empty() || std::find(a.only.begin(), a.only.end(), name) != a.only.end();
}

// The images the chosen comparisons and map sets need: only these are resolved, so that
// --only can leave out a rendering whose volume file is missing.
std::set<std::string> needed_images(const Study& study, const StudyRunArgs& a) {
  std::set<std::string> needed;
  for (const auto& c : study.comparisons)
    if (wanted(a, c.name)) {
      needed.insert(c.inputs.begin(), c.inputs.end());
      if (!c.reference.empty()) needed.insert(c.reference);
    }
  for (const auto& m : study.maps)
    if (wanted(a, m.name)) needed.insert(m.images.begin(), m.images.end());
  for (const auto& e : study.explanations)
    if (wanted(a, e.name)) needed.insert(e.inputs.begin(), e.inputs.end());
  return needed;
}

// Writes the whole study into `dir`, the temporary of `folder`: the resolved specs, one
// What one item of a study gives beside its folder: its text for the log (printed) and for
// tables.txt, and its part of index.html.
struct ItemText {
  std::string log, tables, index;
};

// folder per comparison and map set, tables.txt and index.html.
void write_study(const Study& study, const StudyRunArgs& a, const std::set<std::string>& needed,
                 const AtomicFolder& folder, const fs::path& dir, std::ostream& log) {
  std::error_code ec;
  fs::create_directories(dir / "specs", ec);
  if (ec) throw Error(ErrorKind::Output, (dir / "specs").string() + ": cannot create the folder (" + ec.message() + ")");

  // Every image's spec, resolved (base, then the image's patch, then the scale), written
  // where the comparisons read it and where a reader can re-render it.
  std::map<std::string, fs::path> spec_files;
  for (const StudyImage& im : study.images) {
    if (!needed.count(im.id)) continue;
    const Json merged = merge_spec_patch(study.base, im.spec);
    const fs::path input = dir / "specs" / (im.id + ".input.json");
    write_file_atomically(input, merged.dump(2) + "\n");
    Spec spec;
    try {
      spec = load_spec(input.string());
    } catch (const Error& e) {
      fs::remove(input, ec);
      throw Error(e.kind(), study.source + ": image " + im.id + ": " + e.what());
    }
    if (a.scale != 1.0) {
      spec.image.width = std::max(8, int(std::lround(spec.image.width * a.scale)));
      spec.image.height = std::max(8, int(std::lround(spec.image.height * a.scale)));
    }
    // --fit-tf: the spec written (and compared, and stored with every picture) is the fitted
    // one; the comparisons then only warn about what the fit leaves.
    if (!a.fit.empty())
      fit_and_advise(spec, data::make_volume(spec.scene.volume), a.fit, "dvrdiff study run: image " + im.id);
    const fs::path resolved = dir / "specs" / (im.id + ".json");
    write_file_atomically(resolved, dump_spec(spec));
    fs::remove(input, ec);
    spec_files[im.id] = resolved;
  }

  std::ostringstream tables;
  tables << study.title << "\n";
  if (!study.paper.empty()) tables << "(" << study.paper << ")\n";
  std::ostringstream index;
  index << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>" << html_escape(study.title)
        << "</title><style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
           "pre{background:#f4f4f4;padding:1em;overflow-x:auto}"
           ".thumbs{display:flex;flex-wrap:wrap;gap:.5em}.thumbs figure{margin:0;font-size:.8em;max-width:10em}"
           ".thumbs img{width:10em;image-rendering:pixelated}</style></head><body>\n"
        << "<h1>" << html_escape(study.title) << "</h1>\n";
  if (!study.paper.empty()) index << "<p>" << html_escape(study.paper) << "</p>\n";
  if (!study.notes.empty()) index << "<p>" << html_escape(study.notes) << "</p>\n";
  index << "<h2>Renderings</h2><ul>\n";
  for (const StudyImage& im : study.images) {
    index << "<li><b>" << html_escape(im.id) << "</b>: " << html_escape(im.label);
    if (needed.count(im.id))
      index << " (<a href=\"specs/" << html_escape(im.id) << ".json\">spec</a>)</li>\n";
    else
      index << " (not run: left out by --only)</li>\n";
  }
  index << "</ul><h2>Comparisons</h2>\n";

  // Progress on a terminal: which comparison or map set, of how many.
  std::size_t steps = 0, step = 0;
  for (const auto& c : study.comparisons) steps += wanted(a, c.name);
  for (const auto& m : study.maps) steps += wanted(a, m.name);
  for (const auto& e : study.explanations) steps += wanted(a, e.name);
  auto progress = [&](const std::string& what) {
    const std::string line = "dvrdiff study run: " + std::to_string(++step) + " of " + std::to_string(steps) + ", " + what;
    progress_line(line);
    return line + ":";  // what its renders' progress lines start with
  };
  // Each comparison, map set and explanation is one item: it writes its own folder dir/NAME
  // and gives its text for the log and tables.txt and its part of the index.
  struct Item {
    int group = 0;      // 0 comparisons, 1 map sets, 2 explanations: the index's sections
    std::string name;   // its folder
    double cost = 0;    // pixels rendered, to hand out the expensive items first
    std::function<ItemText(const fs::path& dir)> run;
  };
  std::vector<Item> items;
  auto pixels = [&](const std::string& id) {
    const Spec spec = load_spec(spec_files.at(id).string());
    return double(spec.image.width) * spec.image.height;
  };
  for (const StudyComparison& c : study.comparisons) {
    if (!wanted(a, c.name)) continue;
    Item item{0, c.name, 0, nullptr};
    for (const auto& id : c.inputs) item.cost += pixels(id);
    if (!c.reference.empty()) item.cost += pixels(c.reference);
    item.run = [&, c](const fs::path& dir) {
      CompareArgs args;
      args.progress = progress("comparison " + c.name);
      args.report = a.report;
      for (const auto& id : c.inputs) {
        args.inputs.push_back(spec_files.at(id).string());
        args.labels.push_back(id);
      }
      if (!c.reference.empty()) {
        args.reference = spec_files.at(c.reference).string();
        args.reference_label = c.reference;
        // A reference that is also an input keeps that input's label.
        for (std::size_t i = 0; i < c.inputs.size(); ++i)
          if (c.inputs[i] == c.reference) args.labels[i] = c.reference;
      }
      args.alphas = c.alphas;
      args.pairing = c.pairing;
      args.corr = c.corr;
      args.threads = a.threads;
      args.max_memory = a.max_memory;
      args.output = (dir / c.name).string();
      args.command_line = "dvrdiff study run " + study.name + " (comparison " + c.name + ")";
      args.within = &folder;
      std::vector<metrics::ReportFigure> figures;
      args.figures = &figures;
      std::ostringstream out;
      run_compare(args, out);
      const std::string heading = c.name + (c.title.empty() ? "" : ": " + c.title);
      std::ostringstream html;
      html << "<h3><a href=\"" << html_escape(c.name) << "/report.html\">" << html_escape(heading) << "</a></h3>\n"
           << thumbnails(figures, dir, c.name + "/report.html") << "<pre>" << html_escape(out.str()) << "</pre>\n";
      return ItemText{"== " + heading + "\n" + out.str() + "\n", "\n== " + heading + "\n" + out.str(), html.str()};
    };
    items.push_back(std::move(item));
  }
  for (const StudyMaps& m : study.maps) {
    if (!wanted(a, m.name)) continue;
    Item item{1, m.name, 0, nullptr};
    for (const auto& id : m.images) item.cost += pixels(id);
    item.run = [&, m](const fs::path& dir) {
      const std::string out = run_maps(m, study, spec_files, dir / m.name, a.threads,
                                       parse_record_limit(a.max_memory), progress("maps " + m.name));
      const std::string heading = m.name + (m.title.empty() ? "" : ": " + m.title);
      // The renderings and their NS maps, as a comparison's thumbnails (each picture links to
      // itself: a map set has no report).
      std::ostringstream html;
      html << "<h3>" << html_escape(heading) << "</h3>\n<div class=\"thumbs\">";
      auto figure = [&](const std::string& path, const std::string& caption) {
        html << "<figure><a href=\"" << html_escape(path) << "\"><img alt=\"" << html_escape(caption) << "\" src=\""
             << html_escape(path) << "\"></a><figcaption>" << html_escape(caption) << "</figcaption></figure>";
      };
      for (const auto& id : m.images) {
        figure(m.name + "/" + id + ".png", id);
        for (const double alpha : m.alphas) {
          const std::string at = metrics::alpha_text(alpha);
          figure(m.name + "/ns_" + id + "_" + at + "_rainbow.png", "NS " + id + " a=" + at);
        }
      }
      html << "</div>\n<pre>" << html_escape(out) << "</pre>\n";
      return ItemText{"== " + heading + "\n" + out + "\n", "\n== " + heading + "\n" + out, html.str()};
    };
    items.push_back(std::move(item));
  }
  // Which items cause the differences (explain/explain.hpp): each explanation renders the
  // intermediate specs between its two images and writes what `dvrdiff explain -o` writes.
  for (const StudyExplanation& e : study.explanations) {
    if (!wanted(a, e.name)) continue;
    Item item{2, e.name, 0, nullptr};
    item.cost = pixels(e.inputs[0]) * double(e.budget);  // renders at most
    item.run = [&, e](const fs::path& dir) {
      explain::ExplainOptions o;
      o.metrics = e.metrics;
      o.budget = e.budget;
      o.threads = a.threads;
      o.keep_images = true;
      o.progress = progress_bar(progress("explanation " + e.name) + " rendering the intermediate specs:");
      const Spec spec_a = load_spec(spec_files.at(e.inputs[0]).string());
      const Spec spec_b = load_spec(spec_files.at(e.inputs[1]).string());
      const explain::ExplainResult result = explain::explain(spec_a, spec_b, o);
      const std::string heading = e.name + (e.title.empty() ? "" : ": " + e.title);
      const std::string text = "explain " + e.inputs[0] + " " + e.inputs[1] + ": " + explain::format_text(result);
      Json j = explain::to_json(result);
      j["a"] = e.inputs[0];
      j["b"] = e.inputs[1];
      explain::name_path_pictures(result, j);
      std::error_code made;
      fs::create_directories(dir / e.name, made);
      if (made)
        throw Error(ErrorKind::Output, (dir / e.name).string() + ": cannot create the folder (" + made.message() + ")");
      explain::write_folder(result, j, text, study.title + ": " + heading, dir / e.name);
      std::ostringstream html;
      html << "<h3><a href=\"" << html_escape(e.name) << "/explain.html\">" << html_escape(heading)
           << "</a></h3>\n<div class=\"thumbs\">";
      for (std::size_t i = 0; i < result.path.size(); ++i) {
        if (!j["path"][i].contains("png")) continue;
        const std::string src = e.name + "/" + j["path"][i]["png"].get<std::string>();
        const std::string caption =
            i == 0 ? e.inputs[0] : i + 1 == result.path.size() ? e.inputs[1] : "step " + std::to_string(i);
        html << "<figure><a href=\"" << html_escape(e.name) << "/explain.html\"><img alt=\"" << html_escape(caption)
             << "\" src=\"" << html_escape(src) << "\"></a><figcaption>" << html_escape(caption)
             << "</figcaption></figure>";
      }
      html << "</div>\n<pre>" << html_escape(text) << "</pre>\n";
      return ItemText{"== " + heading + "\n" + text + "\n", "\n== " + heading + "\n" + text, html.str()};
    };
    items.push_back(std::move(item));
  }

  std::vector<ItemText> texts(items.size());
  std::vector<std::string> ran_on(items.size());  // distributed: the rank that ran each item
  const bool distributed = a.transport && a.transport->size() > 1;
  // Alone, the items run in the study's order and each log is printed when it is done.
  // Distributed, the expensive items go first, each rank running them in its own copy of the
  // folder and sending back the item's folder, which rank 0 writes in place.
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (distributed)
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return items[x].cost > items[y].cost; });
  run_items(
      a.transport, order,
      [&](std::size_t i) {
        const ItemText t = items[i].run(dir);
        if (!distributed) {
          texts[i] = t;
          return std::string();
        }
        const std::string packed = pack_fields({t.log, t.tables, t.index, pack_tree(dir / items[i].name),
                                                std::to_string(a.transport->rank())});
        std::error_code removed;
        fs::remove_all(dir / items[i].name, removed);  // sent: this rank's copy is not needed
        return packed;
      },
      [&](std::size_t i, std::string result) {
        if (!distributed) {
          log << texts[i].log;
          return;
        }
        const std::vector<std::string> f = unpack_fields(result);
        texts[i] = ItemText{f.at(0), f.at(1), f.at(2)};
        unpack_tree(f.at(3), dir / items[i].name);
        ran_on[i] = f.at(4);
      });
  if (distributed && a.transport->rank() != 0) return;  // rank 0 writes the folder

  const char* headings[] = {"<h2>Comparisons</h2>\n", "<h2>Threshold maps</h2>\n",
                            "<h2>Which spec items cause the differences</h2>\n"};
  const bool present[] = {true, !study.maps.empty(), !study.explanations.empty()};
  for (int group = 0; group < 3; ++group) {
    if (group > 0 && present[group]) index << headings[group];
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].group != group) continue;
      if (distributed) log << texts[i].log;
      tables << texts[i].tables;
      index << texts[i].index;
    }
  }
  // Which rank ran what (on stdout only: the folder is the same whatever the ranks).
  if (distributed) {
    log << "ran on " << a.transport->size() << " ranks (rank 0 scheduling and writing):";
    for (std::size_t i = 0; i < items.size(); ++i) log << " " << items[i].name << " on rank " << ran_on[i] << (i + 1 < items.size() ? "," : "\n");
  }
  index << "</body></html>\n";
  write_file_atomically(dir / "tables.txt", tables.str());
  write_file_atomically(dir / "index.html", index.str());
}

}  // namespace

int run_study(const StudyRunArgs& a, std::ostream& out) {
  const Study study = find_study(a.study);
  if (!(a.scale > 0 && a.scale <= 4))
    throw Error(ErrorKind::Usage, "--scale " + std::to_string(a.scale) + " (expected a factor in (0, 4])");
  parse_record_limit(a.max_memory);  // a bad --max-memory is refused before anything is rendered
  for (const auto& name : a.only) {
    bool known = false;
    for (const auto& c : study.comparisons) known = known || c.name == name;
    for (const auto& m : study.maps) known = known || m.name == name;
    for (const auto& e : study.explanations) known = known || e.name == name;
    if (!known)
      throw Error(ErrorKind::Usage, "--only " + name + ": no such comparison, map set or explanation in " + study.name);
  }
  const std::set<std::string> needed = needed_images(study, a);
  for (const StudyImage& im : study.images)
    if (needed.count(im.id)) check_volume_file(merge_spec_patch(study.base, im.spec), study.source + ": image " + im.id);
  // The whole study is built in a temporary folder, put into place when it is complete; an
  // output folder that may not be replaced is refused before anything is rendered.
  // Distributed, every rank builds its own temporary folder; only rank 0 puts its folder in place.
  AtomicFolder folder(a.output, "study run");
  folder.build([&](const fs::path& dir) { write_study(study, a, needed, folder, dir, out); });
  if (a.transport && a.transport->rank() != 0) return 0;
  folder.commit();
  out << "wrote " << (fs::path(a.output) / "index.html").string() << "\n";
  return 0;
}

}  // namespace dvrdiff::workflow
