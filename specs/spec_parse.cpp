// JSON -> Spec, by the key table (spec_key_table.hpp). Each object is read with one
// ObjectReader: every row of the object that applies (its variant chosen by the keys read
// before it) is looked up, so ObjectReader::finish() can name an unknown key — or a key of
// another variant — and suggest the closest valid one.
#include "specs/spec_json.hpp"
#include "specs/spec_key_table.hpp"

namespace dvrdiff {
namespace {

using detail::KeyKind;
using detail::KeyRow;

// Reads the object `json` whose rows have the parent `parent` ("scene.lights[]") and which
// messages call `shown` ("scene.lights[2]"); `index` is the array element it is (0 outside).
void read_object(const Json& json, const std::string& parent, const std::string& shown, Spec& s,
                 std::size_t index) {
  const std::vector<const KeyRow*>& rows = detail::child_rows(parent);
  const KeyRow* self = parent.empty() ? nullptr : detail::find_row(parent);
  if (self && self->string_form && json.is_string()) {  // "lighting": "phong"
    for (const KeyRow* r : rows)
      if (r->selector) return r->read(json, shown, s, index);
  }
  ObjectReader o(json, shown);
  if (self && self->begin) self->begin(o, s);
  for (const KeyRow* r : rows) {
    if (r->applies && !r->applies(s, index)) {
      if (r->misplaced && o.has(r->key)) throw Error(ErrorKind::Spec, r->misplaced(s));
      continue;
    }
    const Json* v = o.get(r->key);
    if (!v) {
      if (r->reference.required) {
        if (r->on_missing) r->on_missing(s);
        o.require(r->key);
      }
      continue;
    }
    const std::string path = o.key_path(r->key);
    switch (r->kind) {
      case KeyKind::Object: read_object(*v, r->path, path, s, index); break;
      case KeyKind::Array:
        if (!v->is_array() || v->size() < r->min_items || v->size() > r->max_items)
          fail_value(path, *v, r->items_expected);
        r->resize(s, v->size());
        for (std::size_t i = 0; i < v->size(); ++i)
          read_object((*v)[i], r->path + "[]", path + "[" + std::to_string(i) + "]", s, i);
        break;
      case KeyKind::Value: r->read(*v, path, s, index); break;
    }
  }
  o.finish();
}

}  // namespace

Spec spec_from_json(const Json& json) {
  Spec s = default_spec();
  read_object(json, "", "", s, 0);
  validate(s);
  return s;
}

}  // namespace dvrdiff
