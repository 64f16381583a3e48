// The spec reference (docs/spec-reference.md): the listed rows of the key table
// (spec_key_table.hpp), whose types, ranges, enum values and meanings parsing and
// validation read too. Every default is computed by parsing the key's context with
// spec_from_json() and reading the key back from to_json(), so the reference states what
// the parser does.
#include "specs/spec_reference.hpp"

#include <charconv>
#include <limits>

#include "specs/spec_json.hpp"
#include "specs/spec_key_table.hpp"

namespace dvrdiff {
namespace {

// JSON on one line with spaces: [1.0, 2.0], {"d": [1, 1, 1]}.
std::string inline_json(const Json& j) {
  if (j.is_array() || j.is_object()) {
    std::string out = j.is_array() ? "[" : "{";
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it != j.begin()) out += ", ";
      if (j.is_object()) out += Json(it.key()).dump() + ": ";
      out += inline_json(*it);
    }
    return out + (j.is_array() ? "]" : "}");
  }
  return j.dump(-1, ' ', true);
}

std::vector<SpecKey> build_keys() {
  std::vector<SpecKey> keys;
  for (const detail::KeyRow& r : detail::key_rows())
    if (r.listed) keys.push_back(r.reference);
  for (SpecKey& k : keys) {
    if (k.required) {
      k.default_value = nullptr;
      k.default_text = "required";
      continue;
    }
    const Json full = to_json(spec_from_json(k.context));
    auto ptr = spec_key_pointer(k.path);
    // An object written as a string names its selector: "lighting": "none".
    if (!full.contains(ptr) && full.contains(ptr.parent_pointer()) &&
        full.at(ptr.parent_pointer()).is_string())
      ptr = ptr.parent_pointer();
    if (full.contains(ptr)) k.default_value = full.at(ptr);
    if (k.default_text.empty()) {
      if (!full.contains(ptr))
        throw Error(ErrorKind::Internal, "spec reference: no default for " + k.path);
      k.default_text = inline_json(k.default_value);
    }
  }
  return keys;
}

std::string number_text(double v) {
  if (v == static_cast<double>(static_cast<long long>(v))) return std::to_string(static_cast<long long>(v));
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string escape_cell(std::string_view text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

// JSON defaults as code; a summary in words, and "required", as text.
std::string default_cell(const SpecKey& k) {
  if (k.required) return "*required*";
  if (k.default_text == inline_json(k.default_value)) return "`" + escape_cell(k.default_text) + "`";
  return escape_cell(k.default_text);
}

}  // namespace

Json::json_pointer spec_key_pointer(const std::string& path) {
  std::string p = "/";
  for (char ch : path) {
    if (ch == '.') p += '/';
    else if (ch == '[') p += "/0";
    else if (ch != ']') p += ch;
  }
  return Json::json_pointer(p);
}

const std::vector<SpecKey>& spec_keys() {
  static const std::vector<SpecKey> keys = build_keys();
  return keys;
}

std::string spec_key_values(const SpecKey& k) {
  if (!k.values.empty()) {
    std::string out;
    for (const auto& v : k.values) out += (out.empty() ? "`" : " | `") + v.name + "`";
    if (k.type != "enum") out = k.type + ": " + out;
    return out;
  }
  std::string out = k.type;
  if (k.min && k.max)
    out += std::string(" in ") + (k.min->open ? "(" : "[") + number_text(k.min->value) + ", " +
           number_text(k.max->value) + (k.max->open ? ")" : "]");
  else if (k.min)
    out += std::string(k.min->open ? " > " : " ≥ ") + number_text(k.min->value);
  else if (k.max)
    out += std::string(k.max->open ? " < " : " ≤ ") + number_text(k.max->value);
  if (!k.range.empty()) out += ", " + k.range;
  return out;
}

std::string spec_reference_markdown() {
  std::string out =
      "# Spec reference\n\n"
      "Every key a spec may hold, with its values, default and meaning. This file is "
      "generated\nby `dvrdiff spec reference` from the enum tables and the defaults the spec "
      "parser uses;\ndo not edit it: regenerate it with\n\n"
      "    build/cli/dvrdiff spec reference > docs/spec-reference.md\n\n"
      "[spec.md](spec.md) explains how specs are layered (default, preset, file, `--set`), "
      "how\nerrors are reported and which items may not be combined. Lengths are in voxel "
      "units\n(multiples of the smallest grid spacing) unless a key says otherwise. A key "
      "with a\n*when* applies only in that variant of its object: with another variant it is "
      "an\nunknown key. Enum values are matched exactly, then case-insensitively; the "
      "aliases\nlisted are accepted too.\n";
  const std::vector<SpecKey>& keys = spec_keys();
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin;
    while (end < keys.size() && keys[end].group == keys[begin].group) ++end;
    out += "\n## " + keys[begin].group + "\n\n| key | when | values | default | meaning |\n"
           "|---|---|---|---|---|\n";
    for (std::size_t i = begin; i < end; ++i) {
      const SpecKey& k = keys[i];
      out += "| `" + k.path + "` | " + escape_cell(k.when) + " | " +
             escape_cell(spec_key_values(k)) + " | " +
             default_cell(k) +
             " | " + escape_cell(k.meaning) + " |\n";
    }
    bool heading = false;
    for (std::size_t i = begin; i < end; ++i) {
      const SpecKey& k = keys[i];
      if (k.values.empty()) continue;
      if (!heading) out += "\nValues:\n";
      heading = true;
      out += "\n`" + k.path + "`" + (k.when.empty() ? "" : " (" + k.when + ")") + "\n\n";
      for (const auto& v : k.values)
        out += "- `" + v.name + "`" + (v.alias.empty() ? "" : " (also `" + v.alias + "`)") +
               ": " + v.description + "\n";
    }
    begin = end;
  }
  return out;
}

Json spec_reference_json() {
  Json out = Json::array();
  auto bound = [](const std::optional<SpecBound>& b) {
    return b ? Json{{"value", b->value}, {"open", b->open}} : Json(nullptr);
  };
  for (const SpecKey& k : spec_keys()) {
    Json values = Json::array();
    for (const auto& v : k.values)
      values.push_back({{"name", v.name}, {"alias", v.alias}, {"description", v.description}});
    out.push_back({{"path", k.path},
                   {"type", k.type},
                   {"when", k.when},
                   {"values", values},
                   {"allowed", spec_key_values(k)},
                   {"min", bound(k.min)},
                   {"max", bound(k.max)},
                   {"required", k.required},
                   {"default", k.default_value},
                   {"default_text", k.default_text},
                   {"meaning", k.meaning}});
  }
  return out;
}

}  // namespace dvrdiff
