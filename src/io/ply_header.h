#pragma once
// The PLY header: format, elements and their properties, comments. Parsed strictly (unknown
// keywords, types or formats are InputError) so that the body reader can trust every size.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "byte_reader.h"
#include "scanmend/core/point_cloud.h"

namespace scanmend::io_detail {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::Float32;  ///< value type (of the items, for a list)
  bool is_list = false;
  ScalarType count_type = ScalarType::UInt8;  ///< list length type (an integer type)
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;

  bool has_lists() const;
  /// Bytes of one binary record when there are no lists; the smallest possible record (every
  /// list empty) otherwise. Used to refuse counts the file cannot hold before any allocation.
  std::uint64_t min_binary_record_size() const;
  /// Index of the property called `name`, or -1.
  int find(std::string_view name) const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  std::vector<std::string> comments;  ///< comment and obj_info lines, in file order
};

/// PLY type name (both sets: char/int8 ... double/float64) to ScalarType.
std::optional<ScalarType> ply_scalar_type(std::string_view name);

/// "ascii", "binary_little_endian" or "binary_big_endian".
const char* ply_encoding_name(PlyEncoding encoding);

/// Parses the header from the start of `in` and leaves `in` at the first byte of the body (the
/// byte after end_header's '\n'). Throws InputError through `in` for: empty file, bad magic,
/// missing or unknown format, unknown keyword or type, property before any element, malformed
/// element/property lines, duplicate element or property names, no end_header.
PlyHeader parse_ply_header(ByteReader& in);

}  // namespace scanmend::io_detail
