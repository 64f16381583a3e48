// The spec reference: every key a spec may hold, with its values, default and meaning.
// Values come from the enum tables (specs/spec.hpp, specs/volume_spec.hpp, model/volume.hpp)
// and defaults from the parser itself: each key's default is what spec_from_json() gives
// when the key is left out, read back through to_json(). `dvrdiff spec reference` prints
// it; docs/spec-reference.md is that output, and a test fails when the two differ.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/json_reader.hpp"

namespace dvrdiff {

// One accepted value of an enum key, straight from its EnumEntry.
struct SpecEnumValue {
  std::string name;         // canonical spelling, as written by `dvrdiff spec show`
  std::string alias;        // another accepted spelling, or empty
  std::string description;  // one line
};

// A closed or open bound of a numeric key, as validate() enforces it.
struct SpecBound {
  double value = 0;
  bool open = false;  // true: the bound itself is not allowed (> or <), else >= or <=
};

// One key of the spec. Keys of array elements are written with "[]"
// ("scene.lights[].direction"); a key that exists only in one variant of its object
// (sampling "step" only with pattern REG) names that variant in `when`.
struct SpecKey {
  std::string path;     // dotted key path from the top of a spec
  std::string group;    // the top-level group it belongs to ("scene", "view", ...)
  std::string type;     // "enum", "integer", "number", "boolean", "string", "[x, y, z]", ...
  std::string when;     // the variant it belongs to ("pattern REG"), or empty: always
  std::vector<SpecEnumValue> values;  // enum keys: every accepted value, in table order
  std::optional<SpecBound> min;       // numeric keys: the range validate() enforces
  std::optional<SpecBound> max;
  std::string range;    // the allowed values in words, when min/max and values say too little
  bool required = false;   // no default: the key must be given (in its variant)
  Json default_value;      // the default as to_json() writes it; null when `required`
  std::string default_text;  // the default as printed (short JSON or a summary)
  std::string meaning;  // what the key does, with units
  // A JSON patch over the default spec that selects the key's variant (and whatever else
  // makes that variant valid), so spec_from_json(context) parses and holds the key.
  Json context;
};

// Every spec key, grouped as the paper groups them (Table 1, then Table 2, then algorithm),
// in the order `dvrdiff spec show` prints them. Computed once; throws only on a bug (a
// context patch that does not parse).
const std::vector<SpecKey>& spec_keys();

// The allowed values of a key in words: "`REG` \| `CF`" for enums, "integer in [1, 16384]",
// "number > 0", or the key's own range text.
std::string spec_key_values(const SpecKey& key);

// The JSON pointer of a key path inside a spec: "/a/b/0/c" from "a.b[].c" (an array's
// elements are reached through its first).
Json::json_pointer spec_key_pointer(const std::string& path);

// The whole reference as Markdown (docs/spec-reference.md) or as JSON (one object per key:
// path, type, when, values, min, max, required, default, meaning).
std::string spec_reference_markdown();
Json spec_reference_json();

}  // namespace dvrdiff
