#include "report/svg.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace echoloc::svg {

std::string num(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", std::abs(v) < 0.005 ? 0.0 : v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string cat(std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (const std::string_view p : parts) n += p.size();
  std::string out;
  out.reserve(n);
  for (const std::string_view p : parts) out.append(p);
  return out;
}

pugi::xml_node add(pugi::xml_node parent, const char* name, Attributes attributes) {
  pugi::xml_node node = parent.append_child(name);
  for (const auto& [key, value] : attributes) node.append_attribute(key).set_value(value.c_str());
  return node;
}

pugi::xml_node add_text(pugi::xml_node parent, const char* name, const std::string& text, Attributes attributes) {
  pugi::xml_node node = add(parent, name, attributes);
  node.append_child(pugi::node_pcdata).set_value(text.c_str());
  return node;
}

pugi::xml_node open_svg(pugi::xml_node parent, double width, double height) {
  return add(parent, "svg",
             {{"xmlns", "http://www.w3.org/2000/svg"},
              {"width", num(width)},
              {"height", num(height)},
              {"viewBox", "0 0 " + num(width) + " " + num(height)},
              {"font-family", "sans-serif"}});
}

std::string to_string(const pugi::xml_document& doc) {
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

}  // namespace echoloc::svg
