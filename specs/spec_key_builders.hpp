// The typed builders the key table (spec_keys.cpp) is written with: each makes one row
// whose read, write and range check follow from the member's type, so a row states a key
// once. Internal to specs/.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "specs/spec_key_table.hpp"

// A key's member, for a spec `s` and the index `i` of the array element it sits in (0
// outside arrays); const or not, as the spec passed.
#define DVRDIFF_FIELD(expr) [](auto& s, std::size_t i) -> auto& { (void)i; return expr; }

namespace dvrdiff::detail {

// The variant a row belongs to: in words (the reference's "when"), as a JSON patch over the
// default spec that selects it (so the reference can compute the row's default), and as a
// test on a spec.
struct Variant {
  const char* when;
  const char* context;
  Applies applies;
};
inline constexpr Variant kAlways{"", "{}", nullptr};

constexpr std::optional<SpecBound> at_least(double v) { return SpecBound{v, false}; }
constexpr std::optional<SpecBound> above(double v) { return SpecBound{v, true}; }
constexpr std::optional<SpecBound> at_most(double v) { return SpecBound{v, false}; }
constexpr std::optional<SpecBound> below(double v) { return SpecBound{v, true}; }
inline constexpr std::nullopt_t kNone = std::nullopt;

// The values a number may take, each number of a vector or a table row alike. `finite`:
// NaN and ±Inf are refused even without bounds; `expected` replaces the message's words.
struct Range {
  std::optional<SpecBound> min;
  std::optional<SpecBound> max;
  const char* expected = nullptr;
  bool finite = false;
  bool any() const { return min || max || finite; }
};

// Shortest text that reads back as the same double.
inline std::string number_text_exact(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

[[noreturn]] inline void bad_value(const std::string& path, const std::string& value,
                                   const std::string& expected) {
  throw Error(ErrorKind::Spec, path + ": " + value + " (expected " + expected + ")");
}

inline bool inside(double v, const Range& r) {
  if (r.min && !(r.min->open ? v > r.min->value : v >= r.min->value)) return false;
  if (r.max && !(r.max->open ? v < r.max->value : v <= r.max->value)) return false;
  // A half-open range, or none, says nothing about NaN and ±Inf: they are refused here.
  if (!(r.min && r.max) && !std::isfinite(v)) return false;
  return true;
}

// "a finite number > 0", "a number in [0, 1]", "an integer in [1, 16384]", "an integer >= 0".
inline std::string range_words(const Range& r, bool integer) {
  if (r.expected) return r.expected;
  const auto text = [](double v) { return number_text_exact(v); };
  std::string out = integer ? "an integer" : (r.min && r.max ? "a number" : "a finite number");
  if (r.min && r.max)
    return out + " in " + (r.min->open ? "(" : "[") + text(r.min->value) + ", " +
           text(r.max->value) + (r.max->open ? ")" : "]");
  if (r.min) return out + (r.min->open ? " > " : " >= ") + text(r.min->value);
  if (r.max) return out + (r.max->open ? " < " : " <= ") + text(r.max->value);
  return out;
}

inline void check_number(const std::string& path, double v, const Range& r) {
  if (!inside(v, r)) bad_value(path, number_text_exact(v), range_words(r, false));
}

inline void check_integer(const std::string& path, long long v, const Range& r) {
  if (!inside(static_cast<double>(v), r)) bad_value(path, std::to_string(v), range_words(r, true));
}

// The three numbers of a Vec3 member, or null for an unset std::optional<Vec3>.
inline const Vec3* vec3_of(const Vec3& v) { return &v; }
inline const Vec3* vec3_of(const std::optional<Vec3>& v) { return v ? &*v : nullptr; }

class KeyTable {
 public:
  KeyRow& add(const Variant& v, std::string path, KeyKind kind, std::string type,
              std::string meaning) {
    KeyRow r;
    const auto dot = path.rfind('.');
    r.parent = dot == std::string::npos ? "" : path.substr(0, dot);
    r.key = path.substr(dot == std::string::npos ? 0 : dot + 1);
    r.path = path;
    r.kind = kind;
    r.applies = v.applies;
    r.reference.path = path;
    r.reference.group = path.substr(0, path.find('.'));
    r.reference.type = std::move(type);
    r.reference.when = v.when;
    r.reference.meaning = std::move(meaning);
    r.reference.context = Json::parse(v.context);
    rows_.push_back(std::move(r));
    return rows_.back();
  }

  // A group object that the reference does not list ("reconstruction.sampling").
  KeyRow& group(const Variant& v, std::string path) {
    KeyRow& r = add(v, std::move(path), KeyKind::Object, "object", "");
    r.listed = false;
    return r;
  }
  KeyRow& object(const Variant& v, std::string path, std::string type, std::string range,
                 std::string meaning) {
    KeyRow& r = add(v, std::move(path), KeyKind::Object, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    return r;
  }
  // An array of objects whose count is std::vector-like (size, clear, resize) or fixed.
  template <class F>
  KeyRow& array(const Variant& v, std::string path, F field, std::string type, std::string range,
                std::string meaning, std::string items_expected) {
    KeyRow& r = add(v, std::move(path), KeyKind::Array, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.items_expected = std::move(items_expected);
    r.size = [field](const Spec& s) { return field(s, 0).size(); };
    r.resize = [field](Spec& s, std::size_t n) {
      auto& a = field(s, 0);
      if constexpr (requires { a.clear(); }) {
        a.clear();
        a.resize(n);
      }
    };
    return r;
  }

  template <class F>
  KeyRow& number(const Variant& v, std::string path, F field, Range range, std::string meaning) {
    return scalar<false>(v, std::move(path), field, range, std::move(meaning));
  }
  template <class F>
  KeyRow& integer(const Variant& v, std::string path, F field, Range range, std::string meaning) {
    return scalar<true>(v, std::move(path), field, range, std::move(meaning));
  }
  template <class F>
  KeyRow& boolean(const Variant& v, std::string path, F field, std::string meaning) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, "boolean", std::move(meaning));
    r.read = [field](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      if (!j.is_boolean()) fail_value(p, j, "true or false");
      field(s, i) = j.get<bool>();
    };
    r.write = [field](const Spec& s, std::size_t i) { return Json(field(s, i)); };
    return r;
  }
  // A string; `nullable`: null reads as, and the empty string writes as, null.
  template <class F>
  KeyRow& string(const Variant& v, std::string path, F field, std::string type, std::string range,
                 std::string meaning, bool nullable = false) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.read = [field, nullable](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      field(s, i) = nullable && j.is_null() ? std::string() : json_string(j, p);
    };
    r.write = [field, nullable](const Spec& s, std::size_t i) {
      const std::string& text = field(s, i);
      return nullable && text.empty() ? Json(nullptr) : Json(text);
    };
    return r;
  }
  // An enum by its table's names. `restart`, for a variant's selector: called after the
  // value changes, to start the object afresh from the new variant's defaults.
  template <class E, std::size_t N, class F>
  KeyRow& enumeration(const Variant& v, std::string path, const EnumEntry<E> (&table)[N], F field,
                      std::string meaning, void (*restart)(Spec&, std::size_t) = nullptr) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, "enum", std::move(meaning));
    const std::span<const EnumEntry<E>> names(table);
    for (const auto& e : names)
      r.reference.values.push_back(
          {std::string(e.name), std::string(e.alias), std::string(e.description)});
    r.read = [names, field, restart](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      if (!j.is_string()) fail_value(p, j, "one of " + enum_names(names));
      const E value = parse_enum(names, j.get_ref<const std::string&>(), p);
      if (value == field(s, i)) return;
      field(s, i) = value;
      if (restart) restart(s, i);
    };
    r.write = [names, field](const Spec& s, std::size_t i) {
      return Json(std::string(enum_name(names, field(s, i))));
    };
    return r;
  }
  // Three numbers; `grey`: one number g stands for [g, g, g].
  template <class F>
  KeyRow& vec3(const Variant& v, std::string path, F field, std::string type, std::string range,
               std::string meaning, Range each = {}, bool grey = false) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.read = [field, grey](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      auto& dst = field(s, i);
      if (grey && j.is_number()) {
        const double g = json_number(j, p);
        dst = Vec3{g, g, g};
        return;
      }
      const auto n = json_numbers(j, p, 3, 3);
      dst = Vec3{n[0], n[1], n[2]};
    };
    r.write = [field](const Spec& s, std::size_t i) {
      const Vec3* v = vec3_of(field(s, i));
      return v ? Json::array({(*v)[0], (*v)[1], (*v)[2]}) : Json(Json::value_t::discarded);
    };
    if (each.any())
      r.check = [field, each](const Spec& s, std::size_t i, const std::string& p) {
        if (const Vec3* v = vec3_of(field(s, i)))
          for (int a = 0; a < 3; ++a) check_number(p + "[" + std::to_string(a) + "]", (*v)[a], each);
      };
    return r;
  }
  template <class F>
  KeyRow& color(const Variant& v, std::string path, F field, std::string meaning) {
    return vec3(v, std::move(path), field, "[r, g, b]", kColorWords, std::move(meaning),
                Range{at_least(0), at_most(1)}, true);
  }
  // Three integers ([nx, ny, nz], a block's [dx, dy, dz]).
  template <class F>
  KeyRow& integers3(const Variant& v, std::string path, F field, std::string type,
                    std::string range, std::string meaning, Range each = {}) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.read = [field](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      const auto n = json_numbers(j, p, 3, 3);
      auto& dst = field(s, i);
      for (int a = 0; a < 3; ++a) dst[a] = json_integer(Json(n[a]), p);
    };
    r.write = [field](const Spec& s, std::size_t i) {
      const auto& value = field(s, i);
      return Json::array({value[0], value[1], value[2]});
    };
    if (each.any())
      r.check = [field, each](const Spec& s, std::size_t i, const std::string& p) {
        const auto& value = field(s, i);
        for (int a = 0; a < 3; ++a) check_integer(p + "[" + std::to_string(a) + "]", value[a], each);
      };
    return r;
  }
  // Two numbers ([low, high], [k1, k2]); their relation is a rule of validate().
  template <class F>
  KeyRow& pair(const Variant& v, std::string path, F field, std::string type, std::string range,
               std::string meaning) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.read = [field](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      const auto n = json_numbers(j, p, 2, 2);
      field(s, i) = {n[0], n[1]};
    };
    r.write = [field](const Spec& s, std::size_t i) {
      const auto& value = field(s, i);
      return Json::array({value[0], value[1]});
    };
    return r;
  }
  // A piecewise-linear table, rows [value, ...] of N numbers with values nondecreasing;
  // the numbers from column `first` on lie in `each`; `empty_expected`: the message when the
  // table is empty (empty allowed when nullptr).
  template <std::size_t N, class F>
  KeyRow& points(const Variant& v, std::string path, F field, std::string type, std::string range,
                 std::string meaning, std::size_t first, Range each, const char* empty_expected) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, std::move(type), std::move(meaning));
    r.reference.range = std::move(range);
    r.read = [field](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      if (!j.is_array()) fail_value(p, j, "an array of [value, ...] points");
      std::vector<std::array<double, N>> out;
      for (std::size_t k = 0; k < j.size(); ++k) {
        const auto n = json_numbers(j[k], p + "[" + std::to_string(k) + "]", N, N);
        std::array<double, N> row{};
        for (std::size_t c = 0; c < N; ++c) row[c] = n[c];
        out.push_back(row);
      }
      field(s, i) = std::move(out);
    };
    r.write = [field](const Spec& s, std::size_t i) {
      Json out = Json::array();
      for (const auto& row : field(s, i)) {
        Json numbers = Json::array();
        for (double x : row) numbers.push_back(x);
        out.push_back(numbers);
      }
      return out;
    };
    r.check = [field, first, each, empty_expected](const Spec& s, std::size_t i,
                                                   const std::string& p) {
      const auto& rows = field(s, i);
      if (rows.empty() && empty_expected) bad_value(p, "[]", empty_expected);
      for (std::size_t k = 1; k < rows.size(); ++k)
        if (rows[k][0] < rows[k - 1][0])
          bad_value(p + "[" + std::to_string(k) + "][0]", number_text_exact(rows[k][0]),
                    "values in nondecreasing order (previous is " +
                        number_text_exact(rows[k - 1][0]) + ")");
      for (std::size_t k = 0; k < rows.size(); ++k)
        for (std::size_t c = first; c < N; ++c)
          check_number(p + "[" + std::to_string(k) + "][" + std::to_string(c) + "]", rows[k][c],
                       each);
    };
    return r;
  }

  std::vector<KeyRow> take() { return std::move(rows_); }

  static constexpr const char* kColorWords = "each in [0, 1]; one number g means [g, g, g]";

 private:
  // A number or an integer (an integral JSON number within int's range), in `range`.
  template <bool Integer, class F>
  KeyRow& scalar(const Variant& v, std::string path, F field, Range range, std::string meaning) {
    KeyRow& r = add(v, std::move(path), KeyKind::Value, Integer ? "integer" : "number",
                    std::move(meaning));
    r.reference.min = range.min;
    r.reference.max = range.max;
    r.read = [field](const Json& j, const std::string& p, Spec& s, std::size_t i) {
      if constexpr (Integer)
        field(s, i) = json_integer(j, p);
      else
        field(s, i) = json_number(j, p);
    };
    r.write = [field](const Spec& s, std::size_t i) { return Json(field(s, i)); };
    if (range.any())
      r.check = [field, range](const Spec& s, std::size_t i, const std::string& p) {
        if constexpr (Integer)
          check_integer(p, field(s, i), range);
        else
          check_number(p, field(s, i), range);
      };
    return r;
  }

  std::vector<KeyRow> rows_;
};

// Starts `object` afresh from its defaults, keeping only its selector.
template <class T, class K>
void restart_object(T& object, K T::*selector) {
  const K kept = object.*selector;
  object = T{};
  object.*selector = kept;
}

}  // namespace dvrdiff::detail
