// The spec key table: one row per key a spec may hold, and everything about it — where it sits
// (its dotted path), which member of Spec holds it, its type and range, the enum table of its
// values, the variant it belongs to and what it means. Parsing (spec_parse.cpp), emitting
// (spec_emit.cpp), the range checks of validate() (spec.cpp), the variant rules of
// merge_spec_patch() and the generated reference (spec_reference.cpp) all walk these rows;
// no other file spells a key. Internal to specs/: other modules read the reference
// (spec_reference.hpp) or the functions of spec_json.hpp.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/json_reader.hpp"
#include "specs/spec.hpp"
#include "specs/spec_reference.hpp"

namespace dvrdiff::detail {

enum class KeyKind {
  Object,   // a nested object: its keys are the rows whose parent is this row's path
  Array,    // an array of objects: its element keys are the rows under "path[]"
  Value,    // anything else: read, write and check come from the typed builder
};

// Whether a row applies to a spec, given the index of the array element it sits in (0
// outside arrays). Evaluated on the spec as read so far: a variant's selector comes before
// the keys it selects.
using Applies = bool (*)(const Spec&, std::size_t);

struct KeyRow {
  std::string path;    // "reconstruction.sampling.step"; array elements "scene.lights[].color"
  std::string parent;  // "reconstruction.sampling", "scene.lights[]", "" for the top level
  std::string key;     // the last segment: "step"
  KeyKind kind = KeyKind::Value;
  Applies applies = nullptr;  // nullptr: always
  bool selector = false;      // selects the variant of its object (merge_spec_patch drops the
                              // old variant's items when a patch changes it)
  bool listed = true;         // a row of the reference (the group objects are not)

  // Value rows. `read` converts a present JSON value (named `path` in messages), `write`
  // gives the value as to_json() writes it (a discarded value: the key is not written, as an
  // unset optional), `check` throws when the value is outside its range (nullptr: any value
  // the type can hold).
  std::function<void(const Json& value, const std::string& path, Spec&, std::size_t)> read;
  std::function<Json(const Spec&, std::size_t)> write;
  std::function<void(const Spec&, std::size_t, const std::string& path)> check;

  // Object rows: run when the object is read, before its keys (nullptr: nothing); and
  // whether a plain string may stand for the object, naming its selector ("lighting":
  // "phong"), which is also how it is written when its selector is its only key.
  void (*begin)(ObjectReader&, Spec&) = nullptr;
  bool string_form = false;
  // Array rows: the element count, resizing to n default elements, the allowed counts and
  // what the message of a wrong one expects.
  std::function<std::size_t(const Spec&)> size;
  std::function<void(Spec&, std::size_t)> resize;
  std::size_t min_items = 0;
  std::size_t max_items = static_cast<std::size_t>(-1);
  std::string items_expected;
  // A required key that is missing: a better message than "missing" when one applies.
  void (*on_missing)(const Spec&) = nullptr;
  // A key given where it does not apply: a message naming why (nullptr: "unknown key").
  std::string (*misplaced)(const Spec&) = nullptr;

  // The reference's view of the row (its defaults are computed from `context`);
  // reference.required: the key must be given where it applies.
  SpecKey reference;
};

// Every row, in the order of the paper's Tables 1 and 2 (the order spec show writes).
const std::vector<KeyRow>& key_rows();
// The rows whose parent is `parent` ("" for the top level, "scene.lights[]" for the keys of
// a light), in table order.
const std::vector<const KeyRow*>& child_rows(const std::string& parent);
// The row of an object or array path ("reconstruction.sampling"), or nullptr.
const KeyRow* find_row(const std::string& path);

}  // namespace dvrdiff::detail
