// One table per spec enum (Teem's airEnum): names, aliases and descriptions live here and
// everything else (parsing, printing, --help, docs, error messages) reads from the table.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.hpp"

namespace dvrdiff {

// One row of an enum table: an enumerator with its spellings and meaning. Tables are
// `inline constexpr EnumEntry<E> kNames[] = {...}` arrays beside their enum, one row per
// enumerator, in the order they are listed to users.
template <class E>
struct EnumEntry {
  E value;
  std::string_view name;         // canonical spelling (the paper's abbreviation)
  std::string_view description;  // one line, for --help and docs
  std::string_view alias = {};   // an accepted other spelling, or empty
};

// Levenshtein distance between a and b (insertions, deletions and substitutions each
// count 1; letters compare case-insensitively), for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` by edit_distance() when it is a plausible typo (at most a
// third of the longer word's letters differ, and at least one edit is allowed), else "".
// Ties go to the earlier candidate.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// "A, B, C": the canonical names of a table, in table order (aliases are not listed).
template <class E>
std::string enum_names(std::span<const EnumEntry<E>> table) {
  std::string out;
  for (const auto& e : table) {
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

// The canonical name of `value` in `table`, or "?" when the table has no row for it.
template <class E>
std::string_view enum_name(std::span<const EnumEntry<E>> table, E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// Parses `text` against the table (canonical names and aliases, exact and then
// case-insensitive). On failure throws a Spec error naming `key` (the key path, used only
// for the message), the value, a suggestion and the allowed names:
// `pipeline_order: unknown value "COLR"; did you mean "COLOR"? expected DATA, COLOR, COLOR_OW`.
template <class E>
E parse_enum(std::span<const EnumEntry<E>> table, std::string_view text, std::string_view key);

namespace detail {
bool iequals(std::string_view a, std::string_view b);
[[noreturn]] void throw_unknown_enum(std::string_view key, std::string_view text,
                                     const std::vector<std::string>& names,
                                     const std::string& allowed);
}  // namespace detail

template <class E>
E parse_enum(std::span<const EnumEntry<E>> table, std::string_view text, std::string_view key) {
  for (const auto& e : table)
    if (e.name == text || (!e.alias.empty() && e.alias == text)) return e.value;
  for (const auto& e : table)
    if (detail::iequals(e.name, text) || (!e.alias.empty() && detail::iequals(e.alias, text)))
      return e.value;
  std::vector<std::string> names;
  for (const auto& e : table) names.emplace_back(e.name);
  detail::throw_unknown_enum(key, text, names, enum_names(table));
}

}  // namespace dvrdiff
