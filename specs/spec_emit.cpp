// Spec -> JSON by the key table (the complete resolved spec; only the items of the chosen
// variants), and the layering of JSON patches (preset <- file <- --set).
#include <algorithm>

#include "specs/spec_json.hpp"
#include "specs/spec_key_table.hpp"

namespace dvrdiff {
namespace {

using detail::KeyKind;
using detail::KeyRow;

// The object whose rows have the parent `parent`, for array element `index`: every row that
// applies, in table order.
Json write_object(const std::string& parent, const Spec& s, std::size_t index) {
  Json j = Json::object();
  for (const KeyRow* r : detail::child_rows(parent)) {
    if (r->applies && !r->applies(s, index)) continue;
    switch (r->kind) {
      case KeyKind::Object: {
        Json o = write_object(r->path, s, index);
        // An object whose selector is its only key is written as the selector's value.
        if (r->string_form && o.size() == 1) o = Json(o.begin().value());
        j[r->key] = std::move(o);
        break;
      }
      case KeyKind::Array: {
        Json a = Json::array();
        for (std::size_t i = 0; i < r->size(s); ++i) a.push_back(write_object(r->path + "[]", s, i));
        j[r->key] = std::move(a);
        break;
      }
      case KeyKind::Value: {
        Json v = r->write(s, index);
        if (!v.is_discarded()) j[r->key] = std::move(v);
        break;
      }
    }
  }
  return j;
}

// Objects whose items depend on one key (the variant): its selector row and the rows of the
// same object that apply only in some variants. When a patch changes that key, the base's
// variant-specific items are dropped before merging (see merge_spec_patch()).
std::vector<SpecVariant> build_variants() {
  std::vector<SpecVariant> out;
  for (const KeyRow& r : detail::key_rows()) {
    if (!r.selector) continue;
    SpecVariant v{r.parent, r.key, {}};
    for (const KeyRow* sibling : detail::child_rows(r.parent))
      if (sibling->applies && std::find(v.variant_items.begin(), v.variant_items.end(),
                                        sibling->key) == v.variant_items.end())
        v.variant_items.push_back(sibling->key);
    out.push_back(std::move(v));
  }
  return out;
}

Json merge_at(Json base, const Json& patch, const std::string& path) {
  if (!patch.is_object() || !base.is_object()) return patch;
  // A volume given by a new generator or file starts afresh.
  if (path == "scene.volume" && (patch.contains("generator") || patch.contains("file")))
    return patch;
  for (const SpecVariant& rule : spec_variants()) {
    if (rule.path != path) continue;
    const auto p = patch.find(rule.key);
    const auto b = base.find(rule.key);
    if (p != patch.end() && (b == base.end() || *b != *p))
      for (const std::string& item : rule.variant_items) base.erase(item);
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    const std::string child = path.empty() ? it.key() : path + "." + it.key();
    const auto b = base.find(it.key());
    if (b != base.end())
      *b = merge_at(*b, *it, child);
    else
      base[it.key()] = *it;
  }
  return base;
}

}  // namespace

Json to_json(const Spec& s) { return write_object("", s, 0); }

std::string pretty_json(const Json& j, int indent) {
  // Objects one key a line; arrays of scalars (or of arrays of scalars) on one line.
  auto flat = [](const Json& a) {
    for (const auto& e : a)
      if (e.is_object() || (e.is_array() && !std::all_of(e.begin(), e.end(), [](const Json& x) {
                              return x.is_primitive();
                            })))
        return false;
    return true;
  };
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const std::string close(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    if (j.empty()) return "{}";
    std::string out = "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + json_dump(Json(it.key()), -1, true) + ": " + pretty_json(*it, indent + 2);
    }
    return out + "\n" + close + "}";
  }
  if (j.is_array() && !flat(j)) {
    std::string out = "[\n";
    for (std::size_t i = 0; i < j.size(); ++i)
      out += pad + pretty_json(j[i], indent + 2) + (i + 1 < j.size() ? ",\n" : "\n");
    return out + close + "]";
  }
  std::string out = json_dump(j, -1, true);
  if (j.is_array()) {  // "[1,2]" -> "[1, 2]"
    std::string spaced;
    bool in_string = false;
    for (char c : out) {
      if (c == '"' && (spaced.empty() || spaced.back() != '\\')) in_string = !in_string;
      spaced += c;
      if (c == ',' && !in_string) spaced += ' ';
    }
    out = spaced;
  }
  return out;
}

std::string dump_spec(const Spec& spec) { return pretty_json(to_json(spec), 0) + "\n"; }

const std::vector<SpecVariant>& spec_variants() {
  static const std::vector<SpecVariant> variants = build_variants();
  return variants;
}

Json merge_spec_patch(Json base, const Json& patch) {
  return merge_at(std::move(base), patch, "");
}

Json parse_set_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error(ErrorKind::Usage, "expected path.to.key=value");
  const std::string path(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  // A value that is not JSON is the string itself.
  const Json value = parse_json_text(text, path, /*string_if_invalid=*/true);
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (keys.back().empty())
      throw Error(ErrorKind::Usage, "empty key in \"" + path + "\"");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  Json patch = value;
  for (auto k = keys.rbegin(); k != keys.rend(); ++k) patch = Json{{*k, patch}};
  return patch;
}

}  // namespace dvrdiff
