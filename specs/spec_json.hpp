// Specs in and out of JSON. to_json() writes the complete, resolved spec (every item, with
// round-trip number precision); spec_from_json() reads one, filling missing items from the
// default spec, and rejects unknown keys, wrong types and invalid values with messages that
// name the key path. A spec is built in layers: default <- preset <- file <- --set.
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/json_reader.hpp"
#include "specs/spec.hpp"

namespace dvrdiff {

// The complete spec as JSON: every item of the chosen variants (and none of the others),
// enums by their canonical names, numbers with round-trip precision, groups in the order
// of the paper's Tables 1 and 2. spec_from_json(to_json(s)) == s for every valid s.
// Does not validate.
Json to_json(const Spec& spec);
// Pretty JSON text of to_json(spec) with a final newline (2-space indent, ASCII only,
// short arrays on one line), as written into output files and by `dvrdiff spec show`.
std::string dump_spec(const Spec& spec);
// Any JSON value in that layout; `indent` is the column the value starts at (nested
// lines are indented from it). No final newline.
std::string pretty_json(const Json& json, int indent = 0);

// Reads a spec object over `base` (items the object omits keep base's values; by default the
// default spec), then validates it. Throws a Spec error naming the key path for an unknown
// key, a wrong type, an unknown enum value or an invalid value (see validate()). When an
// object changes its variant ("pattern": "CF" over a REG base), the new variant starts
// from its own defaults, not from base's items. Note: only the one-argument form (base =
// default_spec()) is defined so far; a call of the two-argument form does not link.
Spec spec_from_json(const Json& json);
Spec spec_from_json(const Json& json, const Spec& base);

// An object whose items depend on one of its keys (the variant): `path` ("reconstruction.
// sampling"), the selecting `key` ("pattern") and the items only some variants have ("step",
// ...), which merge_spec_patch() drops when a patch changes the key.
struct SpecVariant {
  std::string path;
  std::string key;
  std::vector<std::string> variant_items;
};
// Every such object of the spec, from the key table's selector rows.
const std::vector<SpecVariant>& spec_variants();

// Merges `patch` into `base` (RFC 7386 style: objects merge key by key, anything else
// replaces). When a patch changes the key that selects a variant (sampling "pattern",
// footprint "profile", surface "type", gradient "method", ...), base's items of the old
// variant are dropped first, so switching sampling from REG to CF does not keep "step";
// a volume given a new "generator" or "file" is replaced whole.
Json merge_spec_patch(Json base, const Json& patch);

// "reconstruction.sampling.step=0.5" -> {"reconstruction":{"sampling":{"step":0.5}}}.
// The value is read as JSON when it parses as JSON, else as a string ("pipeline_order=DATA"
// gives the string "DATA"). Throws a Usage error without "=", with an empty path or with an
// empty key ("a..b=1").
Json parse_set_override(std::string_view assignment);

}  // namespace dvrdiff
