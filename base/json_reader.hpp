// Reading a JSON object of a spec: every key read is marked, and finish() reports any key
// that nothing read (with the closest valid key suggested). Messages name the key path,
// the value and what was expected: "reconstruction.sampling.step: -1 (expected a number > 0)".
#pragma once

#include <array>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/enum_table.hpp"

namespace dvrdiff {

// JSON values keep their keys in insertion order, so specs print in the paper's order.
using Json = nlohmann::ordered_json;

// A short rendering of a JSON value for messages: compact JSON (strings quoted), cut to
// 57 characters plus "..." when longer than 60.
std::string json_brief(const Json& value);

// JSON text of `value` (compact, or pretty with `indent` >= 0). Strings that are not valid
// UTF-8 (a Latin-1 file name, a byte of a --set value) are written with U+FFFD in place of
// each invalid byte instead of failing; `ascii` escapes every non-ASCII character.
std::string json_dump(const Json& value, int indent = -1, bool ascii = false);
// The value at a dotted path of objects ("color_lighting.integration"), or null when a part is
// missing or not an object on the way.
const Json* find_dotted(const Json& j, std::string_view path);

// The deepest nesting of arrays and objects a spec, study or --set value may have: far
// beyond any real file, well within the stack of the recursive copies and dumps.
inline constexpr int kMaxJsonDepth = 256;

// Parses JSON text read from `source` (a file name, or "--set ..."). Throws a Spec error
// "SOURCE: line L, column C: invalid JSON: REASON" for a syntax error or a number outside
// the double range, and "SOURCE: invalid JSON: nested deeper than 256 levels" beyond
// kMaxJsonDepth. With `string_if_invalid` (a --set value), text that is not JSON is the
// string itself; too deep a nesting is still an error.
Json parse_json_text(const std::string& text, const std::string& source, bool string_if_invalid = false);

// Reads one JSON object of a spec. Every accessor records the key as one this object may
// hold (for suggestions); the value accessors also mark it as read. All errors are Spec
// errors whose message starts with the key path. `object` must outlive the reader.
class ObjectReader {
 public:
  // `path` is the key path of this object ("" for the top level, "scene.volume", ...).
  // Throws a Spec error when `object` is not a JSON object.
  ObjectReader(const Json& object, std::string path);

  const std::string& path() const noexcept { return path_; }
  // "path.key" ("key" at the top level).
  std::string key_path(std::string_view key) const;
  // Whether the object has `key` (does not mark it as read).
  bool has(std::string_view key) const;
  // The value at key (marked as read), or nullptr when absent.
  const Json* get(std::string_view key);
  // The value at key (marked as read); throws "path.key: missing (...)" when absent.
  const Json& require(std::string_view key);

  // The value at key converted, or `fallback` when the key is absent. Throw when the value
  // has the wrong type: number() needs a finite number, integer() an integral number that
  // fits an int (2 and 2.0 both do), boolean() true or false, string() a string.
  double number(std::string_view key, double fallback);
  int integer(std::string_view key, int fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, const std::string& fallback);
  // A string naming a row of `table` (see parse_enum), or `fallback` when absent.
  template <class E>
  E enumeration(std::span<const EnumEntry<E>> table, std::string_view key, E fallback);

  // Throws for the first key nothing read, with the closest key this object may hold
  // suggested and all of them listed. Call it after reading every key of the object.
  void finish() const;

  // Throws "path.key: <value> (expected <expected>)".
  [[noreturn]] void fail(std::string_view key, const Json& value, std::string_view expected) const;

 private:
  const Json& object_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  mutable std::set<std::string, std::less<>> looked_up_;  // keys this object may hold
};

// Typed conversions of a value found at `path` (for array elements and nested values);
// `path` only names the value in messages. Each throws a Spec error
// "path: <value> (expected ...)" on a wrong type: json_number needs a finite number,
// json_integer an integral number within int's range, json_string a string.
double json_number(const Json& value, const std::string& path);
int json_integer(const Json& value, const std::string& path);
std::string json_string(const Json& value, const std::string& path);
// An array of min_count to max_count finite numbers (elements named path[i] in messages).
std::vector<double> json_numbers(const Json& value, const std::string& path,
                                 std::size_t min_count, std::size_t max_count);
// Throws the Spec error "path: <json_brief(value)> (expected <expected>)".
[[noreturn]] void fail_value(const std::string& path, const Json& value,
                             std::string_view expected);
// Throws a Spec error for the first key of `object` that is not in `known`: "path: unknown
// key "k"; did you mean "x"? expected one of a, b, c" (the suggestion when one is close;
// the list sorted). Every JSON input checks its keys this way (specs, studies, accuracy
// studies). "spec" stands for an empty path.
void check_known_keys(const Json& object, const std::string& path, std::vector<std::string> known);

template <class E>
E ObjectReader::enumeration(std::span<const EnumEntry<E>> table, std::string_view key,
                            E fallback) {
  const Json* v = get(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, *v, "one of " + enum_names(table));
  return parse_enum(table, v->get_ref<const std::string&>(), key_path(key));
}

}  // namespace dvrdiff
