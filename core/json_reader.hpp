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

#include "core/enum_table.hpp"

namespace dvrdiff {

using Json = nlohmann::ordered_json;

// A short rendering of a JSON value for messages (strings quoted, long values cut).
std::string json_brief(const Json& value);

class ObjectReader {
 public:
  // `path` is the key path of this object ("" for the top level).
  ObjectReader(const Json& object, std::string path);

  const std::string& path() const noexcept { return path_; }
  std::string key_path(std::string_view key) const;
  bool has(std::string_view key) const;
  // The value at key (marked as read), or nullptr.
  const Json* get(std::string_view key);
  const Json& require(std::string_view key);

  double number(std::string_view key, double fallback);
  int integer(std::string_view key, int fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, const std::string& fallback);
  template <class E>
  E enumeration(std::span<const EnumEntry<E>> table, std::string_view key, E fallback);

  // Throws for keys nothing read.
  void finish() const;

  [[noreturn]] void fail(std::string_view key, const Json& value, std::string_view expected) const;

 private:
  const Json& object_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  mutable std::set<std::string, std::less<>> looked_up_;  // keys this object may hold
};

// Typed conversions of a value found at `path` (for array elements and nested values).
double json_number(const Json& value, const std::string& path);
int json_integer(const Json& value, const std::string& path);
std::string json_string(const Json& value, const std::string& path);
std::vector<double> json_numbers(const Json& value, const std::string& path,
                                 std::size_t min_count, std::size_t max_count);
[[noreturn]] void fail_value(const std::string& path, const Json& value,
                             std::string_view expected);

template <class E>
E ObjectReader::enumeration(std::span<const EnumEntry<E>> table, std::string_view key,
                            E fallback) {
  const Json* v = get(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, *v, "one of " + enum_names(table));
  return parse_enum(table, v->get_ref<const std::string&>(), key_path(key));
}

}  // namespace dvrdiff
