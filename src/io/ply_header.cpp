#include "ply_header.h"

#include <string>

namespace scanmend::io_detail {
namespace {

bool is_integer(ScalarType t) {
  return t != ScalarType::Float32 && t != ScalarType::Float64;
}

/// `line` with its first `n` tokens removed and surrounding blanks trimmed (the free text of a
/// comment or obj_info line).
std::string_view rest_after_keyword(std::string_view line, std::string_view keyword) {
  std::string_view rest = line.substr(line.find(keyword) + keyword.size());
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t'))
    rest.remove_prefix(1);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t' || rest.back() == '\r'))
    rest.remove_suffix(1);
  return rest;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::string_view token;
  while (next_token(line, token))
    tokens.push_back(token);
  return tokens;
}

}  // namespace

bool PlyElement::has_lists() const {
  for (const auto& p : properties)
    if (p.is_list) return true;
  return false;
}

std::uint64_t PlyElement::min_binary_record_size() const {
  std::uint64_t size = 0;
  for (const auto& p : properties)
    size += scalar_size(p.is_list ? p.count_type : p.type);
  return size;
}

int PlyElement::find(std::string_view property) const {
  for (std::size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return int(i);
  return -1;
}

std::optional<ScalarType> ply_scalar_type(std::string_view name) {
  struct Entry {
    std::string_view a, b;
    ScalarType type;
  };
  static constexpr Entry kTypes[] = {
      {"char", "int8", ScalarType::Int8},        {"uchar", "uint8", ScalarType::UInt8},
      {"short", "int16", ScalarType::Int16},     {"ushort", "uint16", ScalarType::UInt16},
      {"int", "int32", ScalarType::Int32},       {"uint", "uint32", ScalarType::UInt32},
      {"float", "float32", ScalarType::Float32}, {"double", "float64", ScalarType::Float64},
  };
  for (const auto& e : kTypes)
    if (name == e.a || name == e.b) return e.type;
  return std::nullopt;
}

const char* ply_encoding_name(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::Ascii:
      return "ascii";
    case PlyEncoding::BinaryLittleEndian:
      return "binary_little_endian";
    case PlyEncoding::BinaryBigEndian:
      return "binary_big_endian";
  }
  return "?";
}

PlyHeader parse_ply_header(ByteReader& in) {
  if (in.size() == 0) in.fail("empty file");
  std::string_view line;
  in.next_line(line);
  // Some writers pad the magic line with blanks; anything else is not PLY.
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t'))
    line.remove_suffix(1);
  if (line != "ply") in.fail("not a PLY file (the first line is not 'ply')");

  PlyHeader header;
  bool have_format = false;
  std::size_t line_number = 1;
  const auto fail_at = [&](const std::string& problem) {
    in.fail("header line " + std::to_string(line_number) + ": " + problem);
  };
  while (in.next_line(line)) {
    ++line_number;
    const std::vector<std::string_view> tok = split(line);
    if (tok.empty()) continue;  // blank lines are harmless
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") {
      const std::string text(rest_after_keyword(line, key));
      header.comments.push_back(key == "comment" ? text : "obj_info " + text);
    } else if (key == "format") {
      if (have_format) fail_at("second format line");
      if (tok.size() != 3) fail_at("malformed format line (expected 'format <type> 1.0')");
      if (tok[1] == "ascii")
        header.encoding = PlyEncoding::Ascii;
      else if (tok[1] == "binary_little_endian")
        header.encoding = PlyEncoding::BinaryLittleEndian;
      else if (tok[1] == "binary_big_endian")
        header.encoding = PlyEncoding::BinaryBigEndian;
      else
        fail_at("unknown format '" + printable(tok[1]) + "'");
      if (tok[2] != "1.0" && tok[2] != "1")
        fail_at("unsupported PLY version '" + printable(tok[2]) + "'");
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3) fail_at("malformed element line (expected 'element <name> <count>')");
      PlyElement element;
      element.name = std::string(tok[1]);
      element.count = parse_number<std::uint64_t>(
          tok[2], in, "the count of element '" + printable(tok[1]) + "'");
      for (const auto& e : header.elements)
        if (e.name == element.name) fail_at("duplicate element '" + printable(tok[1]) + "'");
      header.elements.push_back(std::move(element));
    } else if (key == "property") {
      if (header.elements.empty()) fail_at("property before any element");
      PlyElement& element = header.elements.back();
      PlyProperty property;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5)
          fail_at("malformed list property (expected 'property list <count type> <type> <name>')");
        const auto count_type = ply_scalar_type(tok[2]);
        const auto type = ply_scalar_type(tok[3]);
        if (!count_type) fail_at("unknown type '" + printable(tok[2]) + "'");
        if (!type) fail_at("unknown type '" + printable(tok[3]) + "'");
        if (!is_integer(*count_type))
          fail_at("list count type '" + printable(tok[2]) + "' is not an integer type");
        property.is_list = true;
        property.count_type = *count_type;
        property.type = *type;
        property.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3) fail_at("malformed property line (expected 'property <type> <name>')");
        const auto type = ply_scalar_type(tok[1]);
        if (!type) fail_at("unknown type '" + printable(tok[1]) + "'");
        property.type = *type;
        property.name = std::string(tok[2]);
      }
      if (element.find(property.name) >= 0)
        fail_at("duplicate property '" + printable(property.name) + "' in element '" +
                printable(element.name) + "'");
      element.properties.push_back(std::move(property));
    } else if (key == "end_header") {
      if (tok.size() != 1) fail_at("malformed end_header line");
      if (!have_format) in.fail("no format line in the PLY header");
      return header;
    } else {
      fail_at("unknown header keyword '" + printable(key) + "'");
    }
  }
  in.fail("no end_header line (the PLY header is incomplete)");
}

}  // namespace scanmend::io_detail
