#pragma once
// Well-formedness check of an XML document for the SVG tests (Boost.PropertyTree's parser, which
// throws on malformed input), plus element counting.
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <cstddef>
#include <sstream>
#include <string>

namespace tacit::soccer::test {

/// Parses `xml`; throws boost::property_tree::xml_parser_error if it is not well-formed.
inline boost::property_tree::ptree parse_xml(const std::string& xml) {
  std::istringstream in(xml);
  boost::property_tree::ptree tree;
  boost::property_tree::read_xml(in, tree);
  return tree;
}

/// Number of elements named `name` anywhere below `tree`.
inline std::size_t count_elements(const boost::property_tree::ptree& tree,
                                  const std::string& name) {
  std::size_t n = 0;
  for (const auto& [key, child] : tree) {
    if (key == name) ++n;
    if (key != "<xmlattr>") n += count_elements(child, name);
  }
  return n;
}

}  // namespace tacit::soccer::test
