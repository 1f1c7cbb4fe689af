#include "xml_check.h"

#include <cstring>
#include <stdexcept>

namespace sfrscc::io::test {
namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  XmlElement document() {
    skip_misc();
    if (!starts("<")) fail("no root element");
    XmlElement root = element();
    skip_misc();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML not well-formed at offset " + std::to_string(i_) + ": " + what);
  }
  bool starts(const char* prefix) const { return s_.compare(i_, std::strlen(prefix), prefix) == 0; }
  void expect(const char* token) {
    if (!starts(token)) fail(std::string("expected '") + token + "'");
    i_ += std::strlen(token);
  }
  void skip_until(const char* end) {
    const std::size_t at = s_.find(end, i_);
    if (at == std::string::npos) fail(std::string("unterminated, no '") + end + "'");
    i_ = at + std::strlen(end);
  }
  void skip_space() {
    while (i_ < s_.size() && std::strchr(" \t\r\n", s_[i_]) != nullptr) ++i_;
  }
  // XML declaration, comments, processing instructions and a DOCTYPE around the root.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<!--")) {
        skip_until("-->");
      } else if (starts("<?")) {
        skip_until("?>");
      } else if (starts("<!DOCTYPE")) {
        const std::size_t bracket = s_.find('[', i_);
        const std::size_t close = s_.find('>', i_);
        if (bracket != std::string::npos && bracket < close) {
          i_ = bracket;
          skip_until("]");
          skip_space();
          expect(">");
        } else {
          skip_until(">");
        }
      } else {
        return;
      }
    }
  }
  static bool name_char(char c, bool first) {
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
    return first ? letter : letter || (c >= '0' && c <= '9') || c == '-' || c == '.';
  }
  std::string name() {
    const std::size_t start = i_;
    if (i_ >= s_.size() || !name_char(s_[i_], true)) fail("expected a name");
    while (i_ < s_.size() && name_char(s_[i_], false)) ++i_;
    return s_.substr(start, i_ - start);
  }
  std::string decode(const std::string& raw) {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') fail("'<' in character data");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const std::size_t end = raw.find(';', k);
      if (end == std::string::npos) fail("unterminated entity");
      const std::string entity = raw.substr(k + 1, end - k - 1);
      if (entity == "amp") {
        out += '&';
      } else if (entity == "lt") {
        out += '<';
      } else if (entity == "gt") {
        out += '>';
      } else if (entity == "quot") {
        out += '"';
      } else if (entity == "apos") {
        out += '\'';
      } else {
        fail("unknown entity &" + entity + ";");
      }
      k = end;
    }
    return out;
  }
  XmlElement element() {
    expect("<");
    XmlElement e;
    e.name = name();
    for (;;) {
      const std::size_t before = i_;
      skip_space();
      if (starts("/>")) {
        i_ += 2;
        return e;
      }
      if (starts(">")) {
        ++i_;
        break;
      }
      if (i_ == before) fail("expected whitespace before an attribute");
      const std::string key = name();
      skip_space();
      expect("=");
      skip_space();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) fail("unquoted attribute value");
      const char quote = s_[i_++];
      const std::size_t end = s_.find(quote, i_);
      if (end == std::string::npos) fail("unterminated attribute value");
      const std::string value = decode(s_.substr(i_, end - i_));
      i_ = end + 1;
      if (!e.attributes.emplace(key, value).second) fail("duplicate attribute " + key);
    }
    for (;;) {
      if (i_ >= s_.size()) fail("element <" + e.name + "> not closed");
      if (starts("</")) {
        i_ += 2;
        if (name() != e.name) fail("mismatched end tag for <" + e.name + ">");
        skip_space();
        expect(">");
        return e;
      }
      if (starts("<!--")) {
        skip_until("-->");
      } else if (starts("<")) {
        e.children.push_back(element());
      } else {
        const std::size_t end = std::min(s_.find('<', i_), s_.size());
        e.text += decode(s_.substr(i_, end - i_));
        i_ = end;
      }
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace

XmlElement parse_xml(const std::string& document) { return Parser(document).document(); }

void for_each_element(const XmlElement& element, const std::function<void(const XmlElement&)>& visit) {
  visit(element);
  for (const XmlElement& child : element.children) for_each_element(child, visit);
}

}  // namespace sfrscc::io::test
