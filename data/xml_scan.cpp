#include <cstdint>

#include "base/error.hpp"
#include "data/xml_scan_impl.hpp"

namespace dvrdiff::data::detail {
namespace {

constexpr std::size_t kMaxDepth = 64;

bool name_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':';
}
bool name_char(char c) { return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }
bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& what) : text_(text), what_(what) {}

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    throw_input_error(what_ + ": byte " + std::to_string(at) + ": " + message);
  }

  bool starts(std::size_t at, std::string_view s) const {
    return text_.size() - at >= s.size() && text_.compare(at, s.size(), s) == 0;
  }

  // The end of the construct at `at` that ends with `close` (after it).
  std::size_t skip_to(std::size_t at, std::string_view close, const char* what) const {
    const std::size_t end = text_.find(close, at);
    if (end == std::string_view::npos) fail(at, std::string("unterminated ") + what);
    return end + close.size();
  }

  std::size_t read_name(std::size_t at, std::string& name) const {
    if (at >= text_.size() || !name_start(text_[at])) fail(at, "expected an element or attribute name");
    std::size_t end = at;
    while (end < text_.size() && name_char(text_[end])) ++end;
    name.assign(text_.substr(at, end - at));
    return end;
  }

  std::size_t skip_space(std::size_t at) const {
    while (at < text_.size() && space(text_[at])) ++at;
    return at;
  }

  std::string decode(std::size_t at, std::string_view raw) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos || semi - i > 10) fail(at, "unterminated entity in a value");
      const std::string_view entity = raw.substr(i + 1, semi - i - 1);
      if (entity == "lt") out += '<';
      else if (entity == "gt") out += '>';
      else if (entity == "amp") out += '&';
      else if (entity == "quot") out += '"';
      else if (entity == "apos") out += '\'';
      else fail(at, "unknown entity &" + std::string(entity) + "; (expected &lt; &gt; &amp; &quot; &apos;)");
      i = semi;
    }
    return out;
  }

  // Reads the attributes and the end of a start tag at `at`; returns the position after it.
  std::size_t read_attributes(std::size_t at, XmlElement& e, bool& empty) const {
    while (true) {
      const std::size_t before = at;
      at = skip_space(at);
      if (at >= text_.size()) fail(e.offset, "unterminated start tag <" + e.name + ">");
      if (text_[at] == '>') return at + 1;
      if (starts(at, "/>")) {
        empty = true;
        return at + 2;
      }
      if (at == before) fail(at, "expected a space, > or /> in <" + e.name + ">");
      std::string key;
      const std::size_t key_at = at;
      at = skip_space(read_name(at, key));
      if (at >= text_.size() || text_[at] != '=') fail(at, "expected = after attribute " + key);
      at = skip_space(at + 1);
      if (at >= text_.size() || (text_[at] != '"' && text_[at] != '\''))
        fail(at, "expected a quoted value for attribute " + key);
      const std::size_t end = text_.find(text_[at], at + 1);
      if (end == std::string_view::npos) fail(at, "unterminated value of attribute " + key);
      const std::string_view raw = text_.substr(at + 1, end - at - 1);
      if (raw.find('<') != std::string_view::npos) fail(at, "< in the value of attribute " + key);
      if (e.attribute(key)) fail(key_at, "attribute " + key + " given twice in <" + e.name + ">");
      e.attributes.emplace_back(key, decode(at, raw));
      at = end + 1;
    }
  }

  XmlDocument scan(std::string_view stop) {
    XmlDocument doc;
    std::vector<int> open;
    std::size_t at = 0;
    auto add_text = [&](std::size_t b, std::size_t e) {
      if (!open.empty() && e > b) doc.elements[static_cast<std::size_t>(open.back())].text.emplace_back(b, e);
    };
    while (at < text_.size()) {
      const std::size_t lt = text_.find('<', at);
      if (lt == std::string_view::npos) {
        add_text(at, text_.size());
        break;
      }
      add_text(at, lt);
      if (starts(lt, "<?")) {
        at = skip_to(lt + 2, "?>", "processing instruction");
      } else if (starts(lt, "<!--")) {
        at = skip_to(lt + 4, "-->", "comment");
      } else if (starts(lt, "<![CDATA[")) {
        at = skip_to(lt + 9, "]]>", "CDATA section");
        add_text(lt + 9, at - 3);
      } else if (starts(lt, "<!")) {
        at = skip_to(lt + 2, ">", "declaration");
      } else if (starts(lt, "</")) {
        std::string name;
        at = skip_space(read_name(lt + 2, name));
        if (at >= text_.size() || text_[at] != '>') fail(lt, "unterminated end tag </" + name + ">");
        if (open.empty()) fail(lt, "end tag </" + name + "> without a start tag");
        const std::string& top = doc.elements[static_cast<std::size_t>(open.back())].name;
        if (name != top) fail(lt, "end tag </" + name + "> (expected </" + top + ">)");
        open.pop_back();
        ++at;
      } else {
        XmlElement e;
        e.offset = lt;
        e.parent = open.empty() ? -1 : open.back();
        const std::size_t name_end = read_name(lt + 1, e.name);
        if (open.empty() && !doc.elements.empty()) fail(lt, "a second root element <" + e.name + ">");
        bool empty = false;
        at = read_attributes(name_end, e, empty);
        const bool stopping = !stop.empty() && e.name == stop;
        doc.elements.push_back(std::move(e));
        if (stopping) {
          doc.stop_end = at;
          return doc;
        }
        if (!empty) {
          if (open.size() == kMaxDepth) fail(lt, "elements nested deeper than 64 levels");
          open.push_back(static_cast<int>(doc.elements.size() - 1));
        }
      }
    }
    if (!open.empty())
      fail(text_.size(), "unterminated element <" +
                             doc.elements[static_cast<std::size_t>(open.back())].name + ">");
    if (doc.elements.empty()) fail(0, "no XML element");
    return doc;
  }

 private:
  std::string_view text_;
  const std::string& what_;
};

}  // namespace

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

XmlDocument scan_xml(std::string_view text, std::string_view stop, const std::string& what) {
  return Scanner(text, what).scan(stop);
}

}  // namespace dvrdiff::data::detail
