#pragma once
// Small helpers over pugixml (a DOM, so every SVG and HTML file written is well-formed and
// escaped) for the pictures of render.h and the plots of report.h: elements with attributes,
// and numbers written short.
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include <pugixml.hpp>

namespace echoloc::svg {

using Attributes = std::initializer_list<std::pair<const char*, std::string>>;

// v with at most two decimals and no trailing zeros ("12.5", "3", "-0.25").
std::string num(double v);

// The parts concatenated (path data: cat({"M", num(x), " ", num(y)})).
std::string cat(std::initializer_list<std::string_view> parts);

// Appends <name a="..." ...> to parent.
pugi::xml_node add(pugi::xml_node parent, const char* name, Attributes attributes = {});

// Appends <name ...>text</name>.
pugi::xml_node add_text(pugi::xml_node parent, const char* name, const std::string& text, Attributes attributes = {});

// Opens a standalone <svg> of width x height pixels (with its namespace) under parent.
pugi::xml_node open_svg(pugi::xml_node parent, double width, double height);

// The document as text: an XML declaration, then the nodes, indented.
std::string to_string(const pugi::xml_document& doc);

}  // namespace echoloc::svg
