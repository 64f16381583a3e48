#include "workflow/study_file.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include "specs/spec_json.hpp"
#include "explain/explain.hpp"
#include "metrics/metrics.hpp"

namespace dvrdiff::workflow {
namespace {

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
  if (!it->is_string()) bad(where + "." + key, json_dump(*it) + " (expected a string)");
  return it->get<std::string>();
}

// A map set's or an explanation's "name": a folder of the study's output.
std::string folder_name_of(const Json& o, const std::string& where) {
  std::string name = text_of(o, where, "name", true);
  if (name.empty() || name.find_first_of("/\\. ") != std::string::npos)
    bad(where + ".name", "\"" + name + "\" (expected a folder name without / \\ . or spaces)");
  return name;
}

void only_keys(const Json& o, const std::string& where, std::initializer_list<const char*> keys) {
  check_known_keys(o, where, std::vector<std::string>(keys.begin(), keys.end()));
}

std::vector<double> alphas_of(const Json& o, const std::string& where) {
  if (!o.is_array() || o.empty()) bad(where, "expected an array of opacities");
  std::vector<double> out;
  for (const Json& a : o) {
    if (!a.is_number() || !(a.get<double>() > 0 && a.get<double>() <= 1))
      bad(where, json_dump(a) + " (expected opacities in (0, 1])");
    out.push_back(a.get<double>());
  }
  return out;
}

std::vector<std::string> ids_of(const Json& o, const std::string& where, const std::set<std::string>& ids) {
  if (!o.is_array() || o.empty()) bad(where, "expected a non-empty array of image ids");
  std::vector<std::string> out;
  for (const Json& id : o) {
    if (!id.is_string() || !ids.count(id.get<std::string>()))
      bad(where, json_dump(id) + " (expected one of the images' ids)");
    out.push_back(id.get<std::string>());
  }
  return out;
}

}  // namespace

Study parse_study(const std::string& text, const std::string& source) {
  const Json j = parse_json_text(text, source);  // line and column; depth and duplicates checked
  if (!j.is_object()) bad(source, "a study is a JSON object");
  only_keys(j, source, {"name", "title", "paper", "notes", "base", "images", "comparisons", "maps", "explanations"});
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
  const Json comparisons = j.value("comparisons", Json::array());
  if (!comparisons.is_array()) bad(source + ".comparisons", "expected an array");
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const Json& o = comparisons[i];
    const std::string where = source + ".comparisons[" + std::to_string(i) + "]";
    if (!o.is_object()) bad(where, "expected an object");
    only_keys(o, where, {"name", "title", "inputs", "reference", "alphas", "pairing", "corr"});
    StudyComparison c;
    c.name = text_of(o, where, "name", true);
    c.title = text_of(o, where, "title", false);
    c.reference = text_of(o, where, "reference", false);
    c.pairing = text_of(o, where, "pairing", false, "auto");
    c.corr = text_of(o, where, "corr", false, "");
    try {  // checked when the study is read, as a spec error of the file
      metrics::parse_corr_reading(c.corr, where + ".corr");
    } catch (const Error& e) {
      throw Error(ErrorKind::Spec, e.what());
    }
    c.inputs = ids_of(o.value("inputs", Json()), where + ".inputs", ids);
    if (!c.reference.empty() && !ids.count(c.reference))
      bad(where + ".reference", "\"" + c.reference + "\" (expected one of the images' ids)");
    if (c.reference.empty() && c.inputs.size() != 2)
      bad(where + ".inputs", "two images, or any number with a \"reference\"");
    if (o.contains("alphas")) {
      std::string list;
      for (const double a : alphas_of(o["alphas"], where + ".alphas")) {
        std::ostringstream t;
        t << a;
        if (!list.empty()) list += ',';
        list += t.str();
      }
      c.alphas = list;
    }
    s.comparisons.push_back(std::move(c));
  }
  std::set<std::string> names;
  for (const auto& c : s.comparisons)
    if (!names.insert(c.name).second) bad(source + ".comparisons", "\"" + c.name + "\" is given twice");
  if (j.contains("maps")) {
    if (!j["maps"].is_array()) bad(source + ".maps", "expected an array of {\"name\", \"images\", \"alphas\"}");
    for (std::size_t i = 0; i < j["maps"].size(); ++i) {
      const Json& o = j["maps"][i];
      const std::string where = source + ".maps[" + std::to_string(i) + "]";
      if (!o.is_object()) bad(where, "expected an object");
      only_keys(o, where, {"name", "title", "images", "alphas"});
      StudyMaps m;
      m.name = folder_name_of(o, where);
      m.title = text_of(o, where, "title", false);
      m.images = ids_of(o.value("images", Json()), where + ".images", ids);
      if (!o.contains("alphas")) bad(where, "missing key \"alphas\"");
      m.alphas = alphas_of(o["alphas"], where + ".alphas");
      if (!names.insert(m.name).second) bad(where + ".name", "\"" + m.name + "\" is given twice (comparisons and maps share folder names)");
      s.maps.push_back(std::move(m));
    }
  }
  if (j.contains("explanations")) {
    if (!j["explanations"].is_array())
      bad(source + ".explanations", "expected an array of {\"name\", \"inputs\", \"metrics\", \"budget\"}");
    for (std::size_t i = 0; i < j["explanations"].size(); ++i) {
      const Json& o = j["explanations"][i];
      const std::string where = source + ".explanations[" + std::to_string(i) + "]";
      if (!o.is_object()) bad(where, "expected an object");
      only_keys(o, where, {"name", "title", "inputs", "metrics", "budget"});
      StudyExplanation e;
      e.name = folder_name_of(o, where);
      e.title = text_of(o, where, "title", false);
      e.inputs = ids_of(o.value("inputs", Json()), where + ".inputs", ids);
      if (e.inputs.size() != 2) bad(where + ".inputs", "two images: A and B");
      if (o.contains("metrics")) {
        const Json& m = o["metrics"];
        if (!m.is_array() || m.empty()) bad(where + ".metrics", "a non-empty array of metric names");
        e.metrics.clear();
        for (std::size_t k = 0; k < m.size(); ++k) {
          if (!m[k].is_string()) bad(where + ".metrics[" + std::to_string(k) + "]", json_dump(m[k]) + " (expected a string)");
          try {
            explain::check_metric(m[k].get<std::string>());
          } catch (const Error& err) {
            bad(where + ".metrics[" + std::to_string(k) + "]", err.what());
          }
          e.metrics.push_back(m[k].get<std::string>());
        }
      }
      if (o.contains("budget")) {
        const Json& b = o["budget"];
        if (!b.is_number_integer() || b.get<long long>() < 4 || b.get<long long>() > 65536)
          bad(where + ".budget", json_dump(b) + " (expected an integer in [4, 65536])");
        e.budget = std::size_t(b.get<long long>());
      }
      if (!names.insert(e.name).second)
        bad(where + ".name", "\"" + e.name + "\" is given twice (comparisons, maps and explanations share folder names)");
      s.explanations.push_back(std::move(e));
    }
  }
  if (s.comparisons.empty() && s.maps.empty() && s.explanations.empty())
    bad(source, "a study needs at least one comparison, map set or explanation");
  return s;
}

Variation parse_variation(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == argument.size())
    throw Error(ErrorKind::Usage, "--vary " + argument + " (expected KEY=V1,V2,...)");
  Variation v;
  v.key = argument.substr(0, eq);
  std::string item;
  int depth = 0;
  bool quoted = false;
  // As --set reads its value (parse_json_text): a number beyond the double range or text
  // that is not JSON is the string itself; a nesting deeper than kMaxJsonDepth is an error.
  auto push = [&] {
    v.values.push_back(parse_json_text(item, "--vary " + v.key, /*string_if_invalid=*/true));
    item.clear();
  };
  for (std::size_t i = eq + 1; i < argument.size(); ++i) {
    const char c = argument[i];
    if (c == '"' && (i == 0 || argument[i - 1] != '\\')) quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      if (item.empty()) throw Error(ErrorKind::Usage, "--vary " + argument + ": an empty value (expected KEY=V1,V2,...)");
      push();
    } else {
      item += c;
    }
  }
  if (item.empty()) throw Error(ErrorKind::Usage, "--vary " + argument + ": an empty value (expected KEY=V1,V2,...)");
  push();
  return v;
}

bool is_exr_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".exr" || ext == ".EXR";
}

AccuracyPlan parse_accuracy_study(const std::string& text, const std::string& origin,
                                  const std::string& name) {
  // Like a comparison study: line and column of a syntax error, depth and duplicates checked.
  const Json j = parse_json_text(text, origin);
  if (!j.is_object()) throw Error(ErrorKind::Spec, origin + ": not a JSON object");
  check_known_keys(j, origin, {"name", "title", "notes", "spec", "vary", "reference"});
  AccuracyPlan p;
  p.title = text_of(j, origin, "title", false, text_of(j, origin, "name", false, name));
  p.notes = text_of(j, origin, "notes", false);
  const Json spec = j.value("spec", Json::object());
  if (spec.is_string()) p.base = {std::nullopt, spec.get<std::string>(), spec.get<std::string>()};
  else if (spec.is_object()) p.base = {spec, "", origin + ".spec"};
  else throw Error(ErrorKind::Spec, origin + ".spec: " + json_dump(spec) + " (expected a spec object or a preset name)");
  const Json vary = j.value("vary", Json::array());
  if (!vary.is_array()) throw Error(ErrorKind::Spec, origin + ".vary: expected [{\"key\", \"values\"}, ...]");
  for (std::size_t i = 0; i < vary.size(); ++i) {
    const Json& o = vary[i];
    const std::string where = origin + ".vary[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("key") || !o["key"].is_string() || !o.contains("values") ||
        !o["values"].is_array() || o["values"].empty())
      throw Error(ErrorKind::Spec, where + ": " + json_dump(o) + " (expected {\"key\": \"a.b\", \"values\": [...]})");
    p.vary.push_back({o["key"].get<std::string>(), o["values"].get<std::vector<Json>>()});
  }
  if (j.contains("reference")) {
    const Json& r = j["reference"];
    if (r.is_object() && p.base.json) {
      p.reference.spec = AccuracyBase{merge_spec_patch(*p.base.json, r), "", origin + ".reference"};
    } else if (r.is_string() && is_exr_file(r.get<std::string>())) {
      p.reference.file = r.get<std::string>();
    } else if (r.is_string()) {
      p.reference.spec = AccuracyBase{std::nullopt, r.get<std::string>(), r.get<std::string>()};
    } else {
      throw Error(ErrorKind::Spec, origin + ".reference: " + json_dump(r) +
                                       " (expected a spec patch over \"spec\", a preset, a spec file or an EXR)");
    }
    p.reference.label = r.is_string() ? r.get<std::string>() : "the study's reference, " + json_dump(r);
  }
  return p;
}

}  // namespace dvrdiff::workflow
