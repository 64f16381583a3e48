// Specs in and out of JSON. to_json() writes the complete, resolved spec (every item, with
// round-trip number precision); spec_from_json() reads one, filling missing items from the
// default spec, and rejects unknown keys, wrong types and invalid values with messages that
// name the key path. A spec is built in layers: default <- preset <- file <- --set.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/json_reader.hpp"
#include "core/spec.hpp"

namespace dvrdiff {

Json to_json(const Spec& spec);
// Pretty JSON text (2-space indent, ASCII only, short arrays on one line), as written into
// output files.
std::string dump_spec(const Spec& spec);
std::string pretty_json(const Json& json, int indent = 0);

// Reads a spec object over `base` (items the object omits keep base's values; by default the
// default spec), then validates it. Errors name the key path.
Spec spec_from_json(const Json& json);
Spec spec_from_json(const Json& json, const Spec& base);

// Merges `patch` into `base` (RFC 7386 style: objects merge key by key, anything else
// replaces). When a patch changes the key that selects a variant (sampling "pattern",
// footprint "profile", surface "type", gradient "method", ...), base's items of the old
// variant are dropped first, so switching sampling from REG to CF does not keep "step";
// a volume given a new "generator" or "file" is replaced whole.
Json merge_spec_patch(Json base, const Json& patch);

// "reconstruction.sampling.step=0.5" -> {"reconstruction":{"sampling":{"step":0.5}}}.
// The value is read as JSON when it parses as JSON, else as a string.
Json parse_set_override(std::string_view assignment);

}  // namespace dvrdiff
