// A check of one enum table (base/enum_table.hpp) for the tests of every module that has one.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "base/enum_table.hpp"

namespace dvrdiff::test {

// Every table row: its name parses back to its value, and names are unique.
template <class E>
inline void check_table(std::span<const EnumEntry<E>> table) {
  std::vector<std::string> spellings;
  for (const auto& e : table) {
    spellings.emplace_back(e.name);
    if (!e.alias.empty()) spellings.emplace_back(e.alias);
  }
  std::sort(spellings.begin(), spellings.end());
  EXPECT_EQ(std::adjacent_find(spellings.begin(), spellings.end()), spellings.end()) << "a spelling twice";
  for (const auto& e : table) {
    EXPECT_EQ(parse_enum(table, e.name, "k"), e.value) << e.name;
    if (!e.alias.empty()) {
      EXPECT_EQ(parse_enum(table, e.alias, "k"), e.value) << e.alias;
    }
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(enum_name(table, e.value), e.name);
  }
}

}  // namespace dvrdiff::test
