#include "base/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace dvrdiff {

const Json* find_dotted(const Json& j, std::string_view path) {
  const Json* at = &j;
  while (!path.empty()) {
    const std::size_t dot = path.find('.');
    const std::string part(path.substr(0, dot));
    if (!at->is_object()) return nullptr;
    const auto it = at->find(part);
    if (it == at->end()) return nullptr;
    at = &*it;
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
  }
  return at;
}

std::string json_dump(const Json& value, int indent, bool ascii) {
  return value.dump(indent, ' ', ascii, nlohmann::json::error_handler_t::replace);
}

namespace {

// Line and column (from 1) of byte `offset` of `text`.
std::string line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Where the number literal `literal` (from a number-overflow message) starts in `text`:
// its first occurrence not inside a longer number.
std::size_t find_number(const std::string& text, const std::string& literal) {
  auto numeric = [](char c) { return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'; };
  for (std::size_t at = text.find(literal); at != std::string::npos; at = text.find(literal, at + 1)) {
    const bool starts = at == 0 || !numeric(text[at - 1]);
    const bool ends = at + literal.size() >= text.size() || !numeric(text[at + literal.size()]);
    if (starts && ends) return at;
  }
  return 0;
}

struct TooDeep {};
struct DuplicateKey {
  std::string key;
};

}  // namespace

Json parse_json_text(const std::string& text, const std::string& source, bool string_if_invalid) {
  // nlohmann's parser is iterative; the callback stops it at kMaxJsonDepth, before the
  // recursive copy, dump and comparison of the value could exhaust the stack.
  // It also refuses a key given twice in one object (JSON leaves that undefined; nlohmann
  // would keep the last silently).
  std::vector<std::set<std::string>> keys;
  const Json::parser_callback_t check = [&keys](int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    if (depth >= kMaxJsonDepth && (event == E::object_start || event == E::array_start)) throw TooDeep{};
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end && !keys.empty()) keys.pop_back();
    if (event == E::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
      throw DuplicateKey{parsed.get<std::string>()};
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const TooDeep&) {
    throw Error(ErrorKind::Spec, source + ": invalid JSON: nested deeper than " +
                                     std::to_string(kMaxJsonDepth) + " levels");
  } catch (const DuplicateKey& d) {
    if (string_if_invalid) return Json(text);
    throw Error(ErrorKind::Spec, source + ": invalid JSON: key " + json_dump(Json(d.key)) +
                                     " given twice in one object");
  } catch (const nlohmann::json::parse_error& e) {
    if (string_if_invalid) return Json(text);
    // Keep nlohmann's reason, without its own prefix and position.
    std::string reason = e.what();
    const auto at = reason.find(", column ");
    const auto colon = at == std::string::npos ? at : reason.find(": ", at);
    if (colon != std::string::npos) reason = reason.substr(colon + 2);
    throw Error(ErrorKind::Spec, source + ": " + line_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                                     ": invalid JSON: " + reason);
  } catch (const nlohmann::json::out_of_range& e) {
    if (string_if_invalid) return Json(text);
    // 406: "number overflow parsing '1e400'", which carries no position.
    std::string literal;
    const std::string what = e.what();
    const auto q0 = what.find('\'');
    const auto q1 = q0 == std::string::npos ? q0 : what.find('\'', q0 + 1);
    if (q1 != std::string::npos) literal = what.substr(q0 + 1, q1 - q0 - 1);
    throw Error(ErrorKind::Spec, source + ": " + line_column(text, find_number(text, literal)) +
                                     ": invalid JSON: number " + literal +
                                     " (expected a number within the double range)");
  }
}

std::string json_brief(const Json& value) {
  std::string text = json_dump(value);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void fail_value(const std::string& path, const Json& value, std::string_view expected) {
  throw Error(ErrorKind::Spec,
              path + ": " + json_brief(value) + " (expected " + std::string(expected) + ")");
}

double json_number(const Json& value, const std::string& path) {
  if (!value.is_number()) fail_value(path, value, "a number");
  const double d = value.get<double>();
  if (!std::isfinite(d)) fail_value(path, value, "a finite number");
  return d;
}

int json_integer(const Json& value, const std::string& path) {
  if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max())
      return static_cast<int>(i);
  } else if (value.is_number_float()) {
    const double d = value.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 2e9) return static_cast<int>(d);
  }
  fail_value(path, value, "an integer");
}

std::string json_string(const Json& value, const std::string& path) {
  if (!value.is_string()) fail_value(path, value, "a string");
  return value.get<std::string>();
}

std::vector<double> json_numbers(const Json& value, const std::string& path,
                                 std::size_t min_count, std::size_t max_count) {
  auto expected = [&] {
    if (min_count == max_count) return "an array of " + std::to_string(min_count) + " numbers";
    return "an array of " + std::to_string(min_count) + " to " + std::to_string(max_count) +
           " numbers";
  };
  if (!value.is_array() || value.size() < min_count || value.size() > max_count)
    fail_value(path, value, expected());
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i)
    out.push_back(json_number(value[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

ObjectReader::ObjectReader(const Json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) fail_value(path_.empty() ? "spec" : path_, object_, "an object");
}

std::string ObjectReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ObjectReader::has(std::string_view key) const {
  looked_up_.insert(std::string(key));
  return object_.find(std::string(key)) != object_.end();
}

const Json* ObjectReader::get(std::string_view key) {
  looked_up_.insert(std::string(key));
  const auto it = object_.find(std::string(key));
  if (it == object_.end()) return nullptr;
  read_.insert(std::string(key));
  return &*it;
}

const Json& ObjectReader::require(std::string_view key) {
  const Json* v = get(key);
  if (!v) throw Error(ErrorKind::Spec, key_path(key) + ": missing (this key is required here)");
  return *v;
}

double ObjectReader::number(std::string_view key, double fallback) {
  const Json* v = get(key);
  return v ? json_number(*v, key_path(key)) : fallback;
}

int ObjectReader::integer(std::string_view key, int fallback) {
  const Json* v = get(key);
  return v ? json_integer(*v, key_path(key)) : fallback;
}

bool ObjectReader::boolean(std::string_view key, bool fallback) {
  const Json* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, *v, "true or false");
  return v->get<bool>();
}

std::string ObjectReader::string(std::string_view key, const std::string& fallback) {
  const Json* v = get(key);
  return v ? json_string(*v, key_path(key)) : fallback;
}

void ObjectReader::fail(std::string_view key, const Json& value, std::string_view expected) const {
  fail_value(key_path(key), value, expected);
}

namespace {

// `known` sorted.
[[noreturn]] void fail_unknown_key(const std::string& path, const std::string& key,
                                   const std::vector<std::string>& known) {
  std::string message = (path.empty() ? std::string("spec") : path) + ": unknown key \"" + key + "\"";
  const std::string suggestion = closest_match(key, known);
  if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
  std::string allowed;
  for (const auto& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
  message += " expected one of " + allowed;
  throw Error(ErrorKind::Spec, message);
}

}  // namespace

void check_known_keys(const Json& object, const std::string& path, std::vector<std::string> known) {
  if (!object.is_object()) return;
  std::sort(known.begin(), known.end());
  for (auto it = object.begin(); it != object.end(); ++it)
    if (!std::binary_search(known.begin(), known.end(), it.key())) fail_unknown_key(path, it.key(), known);
}

void ObjectReader::finish() const {
  // Suggest among the keys this object may hold (those that were looked up); a key looked up
  // but not read (one that does not apply here) is refused too.
  const std::vector<std::string> known(looked_up_.begin(), looked_up_.end());
  for (auto it = object_.begin(); it != object_.end(); ++it)
    if (!read_.count(it.key())) fail_unknown_key(path_, it.key(), known);
}

}  // namespace dvrdiff
