// One table per spec enum (Teem's airEnum): names, aliases and descriptions live here and
// everything else (parsing, printing, --help, docs, error messages) reads from the table.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"

namespace dvrdiff {

template <class E>
struct EnumEntry {
  E value;
  std::string_view name;         // canonical spelling (the paper's abbreviation)
  std::string_view description;  // one line, for --help and docs
  std::string_view alias = {};   // an accepted other spelling, or empty
};

// Edit distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` when it is close enough to be a plausible typo, else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// "A, B, C": the canonical names of a table.
template <class E>
std::string enum_names(std::span<const EnumEntry<E>> table) {
  std::string out;
  for (const auto& e : table) {
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

template <class E>
std::string_view enum_name(std::span<const EnumEntry<E>> table, E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// Parses `text` against the table (canonical names and aliases, exact and then
// case-insensitive). On failure throws a Spec error naming `key`, the value, a suggestion
// and the allowed names.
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
