// Internal to data/: a small XML scanner for VTK's XML files. It reads elements, their
// attributes and their text, checks that tags nest, and can stop after the start tag of a
// named element (VTK's AppendedData, whose raw bytes are not XML). No DTDs, no namespaces;
// every position is checked, so any input gives elements or an Input error.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dvrdiff::data::detail {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;  // in order, entities decoded
  int parent = -1;    // index into XmlDocument::elements, -1 for the root
  std::size_t offset = 0;  // byte of its '<'
  std::vector<std::pair<std::size_t, std::size_t>> text;  // [begin, end) of its own text

  // The attribute's value, or nullptr.
  const std::string* attribute(std::string_view key) const;
};

struct XmlDocument {
  std::vector<XmlElement> elements;  // in document order
  std::size_t stop_end = std::string::npos;  // after the stop element's start tag, if met
};

// Scans `text`. Scanning ends after the start tag of the first element named `stop` (when
// not empty); elements still open then are not an error. Errors: "<what>: byte N: ...".
XmlDocument scan_xml(std::string_view text, std::string_view stop, const std::string& what);

}  // namespace dvrdiff::data::detail
