// A small well-formedness checker for the XDMF sidecar (no XML library in the dependencies):
// prolog, comments, DOCTYPE without internal subset, elements, quoted attributes, text and
// the five predefined entities. Throws std::runtime_error at the first violation.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace sfrscc::io::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside, entities decoded
  std::vector<XmlElement> children;
};

XmlElement parse_xml(const std::string& document);

// Calls visit for element and every descendant, depth first.
void for_each_element(const XmlElement& element, const std::function<void(const XmlElement&)>& visit);

}  // namespace sfrscc::io::test
