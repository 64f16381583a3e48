// dvrdiff study list | show | run: the paper's experiments as study files (studies/*.json,
// carried by the command). A study names its renderings (spec patches over a common base)
// and the comparisons to run between them; `run` resolves every spec, runs each comparison
// as `dvrdiff compare` would, and writes one folder per comparison plus an index.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/accuracy.hpp"
#include "cli/compare.hpp"
#include "cli/studies.hpp"
#include "core/atomic_file.hpp"
#include "core/enum_table.hpp"
#include "core/presets.hpp"
#include "core/spec_json.hpp"

namespace dvrdiff::cli {
namespace {

namespace fs = std::filesystem;

struct StudyImage {
  std::string id;     // "A"
  std::string label;  // what it shows
  Json spec;          // patch over the study's base
};

struct StudyComparison {
  std::string name;                 // folder name, e.g. "F-I"
  std::string title;
  std::vector<std::string> inputs;  // image ids
  std::string reference;            // image id, or empty for a pair
  std::string alphas = "0.75,0.95";
  std::string pairing = "auto";
};

struct Study {
  std::string name, title, paper, notes, source;
  Json base = Json::object();
  std::vector<StudyImage> images;
  std::vector<StudyComparison> comparisons;
};

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  std::string message = where;
  message += ": ";
  message += what;
  throw Error(ErrorKind::Spec, message);
}

std::string text_of(const Json& o, const std::string& where, const char* key, bool required,
                    std::string fallback = {}) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) bad(where, std::string("missing key \"") + key + "\"");
    return fallback;
  }
  if (!it->is_string()) bad(where + "." + key, it->dump() + " (expected a string)");
  return it->get<std::string>();
}

void only_keys(const Json& o, const std::string& where, std::initializer_list<const char*> keys) {
  for (const auto& [k, v] : o.items()) {
    bool known = false;
    for (const char* allowed : keys) known = known || k == allowed;
    if (!known) {
      std::string list;
      for (const char* allowed : keys) list += (list.empty() ? "" : ", ") + std::string(allowed);
      bad(where, "unknown key \"" + k + "\" (expected one of " + list + ")");
    }
  }
}

Study parse_study(const std::string& text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw Error(ErrorKind::Spec, source + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) bad(source, "a study is a JSON object");
  only_keys(j, source, {"name", "title", "paper", "notes", "base", "images", "comparisons"});
  Study s;
  s.source = source;
  s.name = text_of(j, source, "name", true);
  s.title = text_of(j, source, "title", true);
  s.paper = text_of(j, source, "paper", false);
  s.notes = text_of(j, source, "notes", false);
  if (j.contains("base")) {
    if (!j["base"].is_object()) bad(source + ".base", "expected a spec object");
    s.base = j["base"];
  }
  if (!j.contains("images") || !j["images"].is_array() || j["images"].empty())
    bad(source + ".images", "expected a non-empty array of {\"id\", \"label\", \"spec\"}");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < j["images"].size(); ++i) {
    const Json& o = j["images"][i];
    const std::string where = source + ".images[" + std::to_string(i) + "]";
    if (!o.is_object()) bad(where, "expected an object");
    only_keys(o, where, {"id", "label", "spec"});
    StudyImage im;
    im.id = text_of(o, where, "id", true);
    im.label = text_of(o, where, "label", false);
    if (im.id.empty() || im.id.find_first_of("/\\. ") != std::string::npos)
      bad(where + ".id", "\"" + im.id + "\" (expected a short name without / \\ . or spaces)");
    if (!ids.insert(im.id).second) bad(where + ".id", "\"" + im.id + "\" is given twice");
    im.spec = o.value("spec", Json::object());
    if (!im.spec.is_object()) bad(where + ".spec", "expected a spec object");
    s.images.push_back(std::move(im));
  }
  if (!j.contains("comparisons") || !j["comparisons"].is_array())
    bad(source + ".comparisons", "expected an array");
  for (std::size_t i = 0; i < j["comparisons"].size(); ++i) {
    const Json& o = j["comparisons"][i];
    const std::string where = source + ".comparisons[" + std::to_string(i) + "]";
    if (!o.is_object()) bad(where, "expected an object");
    only_keys(o, where, {"name", "title", "inputs", "reference", "alphas", "pairing"});
    StudyComparison c;
    c.name = text_of(o, where, "name", true);
    c.title = text_of(o, where, "title", false);
    c.reference = text_of(o, where, "reference", false);
    c.pairing = text_of(o, where, "pairing", false, "auto");
    if (!o.contains("inputs") || !o["inputs"].is_array() || o["inputs"].empty())
      bad(where + ".inputs", "expected a non-empty array of image ids");
    for (const Json& id : o["inputs"]) {
      if (!id.is_string() || !ids.count(id.get<std::string>()))
        bad(where + ".inputs", id.dump() + " (expected one of the images' ids)");
      c.inputs.push_back(id.get<std::string>());
    }
    if (!c.reference.empty() && !ids.count(c.reference))
      bad(where + ".reference", "\"" + c.reference + "\" (expected one of the images' ids)");
    if (c.reference.empty() && c.inputs.size() != 2)
      bad(where + ".inputs", "two images, or any number with a \"reference\"");
    if (o.contains("alphas")) {
      if (!o["alphas"].is_array() || o["alphas"].empty()) bad(where + ".alphas", "expected an array of opacities");
      std::string list;
      for (const Json& a : o["alphas"]) {
        if (!a.is_number() || !(a.get<double>() > 0 && a.get<double>() <= 1))
          bad(where + ".alphas", a.dump() + " (expected opacities in (0, 1])");
        std::ostringstream t;
        t << a.get<double>();
        list += (list.empty() ? "" : ",") + t.str();
      }
      c.alphas = list;
    }
    s.comparisons.push_back(std::move(c));
  }
  return s;
}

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

struct RunArgs {
  std::string study;
  std::string output;
  double scale = 1.0;
  int threads = 0;
  std::vector<std::string> only;
};

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

int run_study(const RunArgs& a) {
  const Study study = find_study(a.study);
  if (!(a.scale > 0 && a.scale <= 4))
    throw Error(ErrorKind::Usage, "--scale " + std::to_string(a.scale) + " (expected a factor in (0, 4])");
  for (const auto& name : a.only) {
    bool known = false;
    for (const auto& c : study.comparisons) known = known || c.name == name;
    if (!known) throw Error(ErrorKind::Usage, "--only " + name + ": no such comparison in " + study.name);
  }
  const fs::path dir = a.output;
  std::error_code ec;
  fs::create_directories(dir / "specs", ec);
  if (ec) throw Error(ErrorKind::Output, (dir / "specs").string() + ": cannot create the folder (" + ec.message() + ")");

  // Every image's spec, resolved (base, then the image's patch, then the scale), written
  // where the comparisons read it and where a reader can re-render it.
  std::map<std::string, fs::path> spec_files;
  for (const StudyImage& im : study.images) {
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
           "pre{background:#f4f4f4;padding:1em;overflow-x:auto}</style></head><body>\n"
        << "<h1>" << html_escape(study.title) << "</h1>\n";
  if (!study.paper.empty()) index << "<p>" << html_escape(study.paper) << "</p>\n";
  if (!study.notes.empty()) index << "<p>" << html_escape(study.notes) << "</p>\n";
  index << "<h2>Renderings</h2><ul>\n";
  for (const StudyImage& im : study.images)
    index << "<li><b>" << html_escape(im.id) << "</b>: " << html_escape(im.label) << " (<a href=\"specs/"
          << html_escape(im.id) << ".json\">spec</a>)</li>\n";
  index << "</ul><h2>Comparisons</h2>\n";

  for (const StudyComparison& c : study.comparisons) {
    if (!a.only.empty() && std::find(a.only.begin(), a.only.end(), c.name) == a.only.end()) continue;
    CompareArgs args;
    for (const auto& id : c.inputs) {
      args.inputs.push_back(spec_files[id].string());
      args.labels.push_back(id);
    }
    if (!c.reference.empty()) {
      args.reference = spec_files[c.reference].string();
      args.reference_label = c.reference;
      // A reference that is also an input keeps that input's label.
      for (std::size_t i = 0; i < c.inputs.size(); ++i)
        if (c.inputs[i] == c.reference) args.labels[i] = c.reference;
    }
    args.alphas = c.alphas;
    args.pairing = c.pairing;
    args.threads = a.threads;
    args.output = (dir / c.name).string();
    args.command_line = "dvrdiff study run " + study.name + " (comparison " + c.name + ")";
    std::ostringstream out;
    run_compare(args, out);
    const std::string heading = c.name + (c.title.empty() ? "" : ": " + c.title);
    std::cout << "== " << heading << "\n" << out.str() << "\n";
    tables << "\n== " << heading << "\n" << out.str();
    index << "<h3><a href=\"" << html_escape(c.name) << "/report.html\">" << html_escape(heading)
          << "</a></h3>\n<pre>" << html_escape(out.str()) << "</pre>\n";
  }
  index << "</body></html>\n";
  write_file_atomically(dir / "tables.txt", tables.str());
  write_file_atomically(dir / "index.html", index.str());
  std::cout << "wrote " << (dir / "index.html").string() << "\n";
  return 0;
}

}  // namespace

void add_study_command(CLI::App& app, Command& chosen) {
  CLI::App* study = app.add_subcommand("study", "the paper's experiments as studies: list, show, run, accuracy");
  study->require_subcommand(1);
  add_study_accuracy_command(*study, chosen);  // cli/cmd_accuracy.cpp

  auto format = std::make_shared<std::string>("text");
  CLI::App* list = study->add_subcommand("list", "name every built-in study");
  list->add_option("--format", *format, "text or json")->check(CLI::IsMember({"text", "json"}));
  list->callback([format, &chosen] {
    chosen.name = "study list";
    chosen.run = [format] {
      Json all = Json::array();
      for (const auto& e : embedded_studies()) {
        const Study s = parse_study(std::string(e.text), "study " + std::string(e.name));
        if (*format == "json")
          all.push_back({{"name", s.name}, {"title", s.title}, {"paper", s.paper},
                         {"images", s.images.size()}, {"comparisons", s.comparisons.size()}});
        else
          std::cout << s.name << "  " << s.title << (s.paper.empty() ? "" : " (" + s.paper + ")") << "\n";
      }
      if (*format == "json") std::cout << all.dump(2) << "\n";
      return 0;
    };
  });

  auto shown = std::make_shared<std::string>();
  CLI::App* show = study->add_subcommand("show", "print a built-in study file");
  show->add_option("study", *shown, "a study name")->required();
  show->callback([shown, &chosen] {
    chosen.name = "study show";
    chosen.run = [shown] {
      for (const auto& e : embedded_studies())
        if (e.name == *shown) {
          std::cout << e.text;
          return 0;
        }
      throw Error(ErrorKind::Usage, "study \"" + *shown + "\": no such built-in study (" + names_of_studies() + ")");
    };
  });

  auto run = std::make_shared<RunArgs>();
  CLI::App* r = study->add_subcommand("run", "render a study's specs, run its comparisons, write its report");
  r->add_option("study", run->study, "a built-in study name or a study file")->required();
  r->add_option("-o,--output", run->output, "output folder")->required();
  r->add_option("--scale", run->scale, "scale every image size by this factor (quick runs: 0.25)")->default_val(1.0);
  r->add_option("--threads", run->threads, "worker threads (0: all)")->default_val(0)->check(CLI::Range(0, 1024));
  r->add_option("--only", run->only, "run only these comparisons (repeatable)");
  r->callback([run, &chosen] {
    chosen.name = "study run";
    chosen.run = [run] { return run_study(*run); };
  });
}

}  // namespace dvrdiff::cli
