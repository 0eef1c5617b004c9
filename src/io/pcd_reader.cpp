#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "scanmend/io/clean.h"
#include "scanmend/io/lzf.h"
#include "scanmend/io/pcd.h"
#include "text_scan.h"

namespace scanmend {
namespace {

using io_detail::LineScanner;

enum class PcdData { Ascii, Binary, Compressed };

struct PcdField {
  std::string name;
  char type = 'F';           // F, I or U
  std::uint32_t size = 4;    // bytes per element
  std::uint32_t count = 1;   // elements
  std::uint64_t offset = 0;  // bytes before this field in a row-wise record
  std::uint64_t bytes() const { return std::uint64_t{size} * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::uint64_t record_size = 0;  // bytes per point
  std::uint64_t elements = 0;     // values per point
  std::uint64_t data_size = 0;    // points x record_size, checked
  PcdData data = PcdData::Ascii;
};

// Values per point a header may declare: PCL's largest descriptors (VFH: 308) fit many times;
// a hostile COUNT cannot turn a small file into millions of fields.
constexpr std::uint64_t kMaxElements = 4096;
// liblzf's longest chunk is 3 bytes expanding to 264: no stream inflates more than this.
constexpr std::uint64_t kMaxLzfRatio = 88;

bool valid_type(char type, std::uint32_t size) {
  if (type == 'F') return size == 4 || size == 8;
  if (type == 'I' || type == 'U') return size == 1 || size == 2 || size == 4 || size == 8;
  return false;
}

PcdHeader parse_header(LineScanner& scanner, const ReadOptions& options,
                       ReadDiagnostics& diagnostics) {
  PcdHeader header;
  std::vector<std::string_view> tokens;
  std::string_view line;
  std::vector<std::string> names;
  std::vector<std::uint32_t> sizes, counts;
  std::vector<char> types;
  bool seen_width = false, seen_points = false, seen_fields = false, seen_size = false,
       seen_type = false, seen_count = false, seen_height = false, seen_viewpoint = false,
       seen_version = false;
  auto once = [&](bool& seen, std::string_view keyword) {
    if (seen) scanner.fail_line("repeated header keyword " + std::string(keyword));
    seen = true;
  };
  for (;;) {
    if (!scanner.next_line(line)) scanner.fail("file ends inside the header (no DATA line)");
    io_detail::split_tokens(line, tokens);
    if (tokens.empty()) continue;
    if (tokens.front().starts_with("#")) {
      if (diagnostics.comments.size() < LineScanner::kMaxComments)
        diagnostics.comments.push_back(
            io_detail::printable(LineScanner::trim(line.substr(1)), 200));
      continue;
    }
    const std::string_view keyword = tokens.front();
    const std::size_t values = tokens.size() - 1;
    auto need_values = [&](std::size_t n) {
      if (values != n)
        scanner.fail_line(std::string(keyword) + " needs " + std::to_string(n) + " value" +
                          (n == 1 ? "" : "s") + ", got " + std::to_string(values));
    };
    auto need_some = [&] {
      if (values == 0) scanner.fail_line(std::string(keyword) + " without values");
    };
    if (keyword == "VERSION") {
      once(seen_version, keyword);
      need_values(1);
    } else if (keyword == "FIELDS" || keyword == "COLUMNS") {
      once(seen_fields, "FIELDS");
      need_some();
      for (std::size_t k = 1; k < tokens.size(); ++k)
        names.emplace_back(tokens[k]);
    } else if (keyword == "SIZE") {
      once(seen_size, keyword);
      need_some();
      for (std::size_t k = 1; k < tokens.size(); ++k)
        sizes.push_back(scanner.number<std::uint32_t>(tokens[k], "SIZE"));
    } else if (keyword == "TYPE") {
      once(seen_type, keyword);
      need_some();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        if (tokens[k].size() != 1)
          scanner.fail_line("TYPE '" + io_detail::printable(tokens[k]) + "' is not F, I or U");
        types.push_back(tokens[k][0]);
      }
    } else if (keyword == "COUNT") {
      once(seen_count, keyword);
      need_some();
      for (std::size_t k = 1; k < tokens.size(); ++k)
        counts.push_back(scanner.number<std::uint32_t>(tokens[k], "COUNT"));
    } else if (keyword == "WIDTH") {
      once(seen_width, keyword);
      need_values(1);
      header.width = scanner.number<std::uint64_t>(tokens[1], "WIDTH");
    } else if (keyword == "HEIGHT") {
      once(seen_height, keyword);
      need_values(1);
      header.height = scanner.number<std::uint64_t>(tokens[1], "HEIGHT");
    } else if (keyword == "VIEWPOINT") {
      once(seen_viewpoint, keyword);
      need_values(7);
      for (std::size_t k = 1; k < tokens.size(); ++k)
        (void)scanner.number<double>(tokens[k], "VIEWPOINT");
      diagnostics.comments.push_back(io_detail::printable(LineScanner::trim(line), 200));
    } else if (keyword == "POINTS") {
      once(seen_points, keyword);
      need_values(1);
      header.points = scanner.number<std::uint64_t>(tokens[1], "POINTS");
    } else if (keyword == "DATA") {
      need_values(1);
      if (tokens[1] == "ascii")
        header.data = PcdData::Ascii;
      else if (tokens[1] == "binary")
        header.data = PcdData::Binary;
      else if (tokens[1] == "binary_compressed")
        header.data = PcdData::Compressed;
      else
        scanner.fail_line("unknown DATA type '" + io_detail::printable(tokens[1]) + "'");
      break;
    } else {
      scanner.fail_line("unknown header keyword '" + io_detail::printable(keyword) + "'");
    }
  }

  if (!seen_fields) scanner.fail_line("header has no FIELDS");
  if (!seen_size) scanner.fail_line("header has no SIZE");
  if (!seen_type) scanner.fail_line("header has no TYPE");
  if (!seen_width) scanner.fail_line("header has no WIDTH");
  if (sizes.size() != names.size() || types.size() != names.size() ||
      (seen_count && counts.size() != names.size()))
    scanner.fail_line("FIELDS, SIZE, TYPE and COUNT list different numbers of fields (" +
                      std::to_string(names.size()) + ", " + std::to_string(sizes.size()) + ", " +
                      std::to_string(types.size()) + ", " +
                      (seen_count ? std::to_string(counts.size()) : std::string("-")) + ")");
  for (std::size_t f = 0; f < names.size(); ++f) {
    PcdField field;
    field.name = names[f];
    field.type = types[f];
    field.size = sizes[f];
    field.count = seen_count ? counts[f] : 1;
    if (!valid_type(field.type, field.size))
      scanner.fail_line("field '" + io_detail::printable(field.name) + "' has TYPE " +
                        io_detail::printable(std::string_view(&field.type, 1)) + " with SIZE " +
                        std::to_string(field.size));
    if (field.count == 0)
      scanner.fail_line("field '" + io_detail::printable(field.name) + "' has COUNT 0");
    header.elements += field.count;
    if (header.elements > kMaxElements)
      scanner.fail_line("more than " + std::to_string(kMaxElements) + " values per point");
    field.offset = header.record_size;
    header.record_size += field.bytes();  // bounded: <= 8 * kMaxElements
    if (field.name != "_")
      for (const PcdField& other : header.fields)
        if (other.name == field.name)
          scanner.fail_line("field '" + io_detail::printable(field.name) + "' listed twice");
    header.fields.push_back(std::move(field));
  }
  for (const char* axis : {"x", "y", "z"}) {
    const PcdField* found = nullptr;
    for (const PcdField& f : header.fields)
      if (f.name == axis) found = &f;
    if (!found) scanner.fail_line(std::string("FIELDS has no '") + axis + "'");
    if (found->count != 1) scanner.fail_line(std::string("field '") + axis + "' has COUNT > 1");
  }
  std::uint64_t product = 0;
  if (!io_detail::checked_multiply(header.width, header.height, product))
    scanner.fail_line("WIDTH x HEIGHT overflows");
  if (seen_points && header.points != product)
    scanner.fail_line("POINTS " + std::to_string(header.points) + " is not WIDTH x HEIGHT = " +
                      std::to_string(header.width) + " x " + std::to_string(header.height));
  header.points = product;
  if (header.points > options.max_points)
    scanner.fail_line("header declares " + std::to_string(header.points) +
                      " points, more than max_points = " + std::to_string(options.max_points));
  if (!io_detail::checked_multiply(header.points, header.record_size, header.data_size))
    scanner.fail_line("POINTS x record size overflows 64 bits");
  return header;
}

// Stores one ascii value in the little-endian binary form of its field, so that ascii, binary
// and compressed data share one decoder.
template <class T>
void store(std::uint8_t* out, T value) {
  if constexpr (io_detail::needs_swap(io_detail::Endian::Little))
    value = io_detail::byte_swap(value);
  std::memcpy(out, &value, sizeof(T));
}

template <class T>
T parse_integer(const LineScanner& scanner, std::string_view token, const PcdField& field) {
  using Wide = std::conditional_t<std::is_signed_v<T>, std::int64_t, std::uint64_t>;
  const Wide wide = scanner.number<Wide>(token, "field " + io_detail::printable(field.name));
  if (wide < static_cast<Wide>(std::numeric_limits<T>::min()) ||
      wide > static_cast<Wide>(std::numeric_limits<T>::max()))
    scanner.fail_line("value '" + io_detail::printable(token) + "' out of range for field " +
                      io_detail::printable(field.name) + " (" + field.type +
                      std::to_string(field.size) + ")");
  return static_cast<T>(wide);
}

bool is_packed_colour(const PcdField& field) {
  return (field.name == "rgb" || field.name == "rgba") && field.size == 4 && field.count == 1;
}

void encode_ascii_value(const LineScanner& scanner, std::string_view token, const PcdField& field,
                        std::uint8_t* out) {
  const std::string what = "field " + io_detail::printable(field.name);
  if (field.type == 'F' && field.size == 4) {
    // PCL's ascii writer prints packed colours as their uint32 bit pattern; older files print
    // the float itself. A plain integer token is therefore the pattern.
    std::uint32_t bits = 0;
    if (is_packed_colour(field) &&
        io_detail::parse_token(token, bits) == io_detail::NumberStatus::Ok) {
      store(out, bits);
      return;
    }
    store(out, static_cast<float>(scanner.number<double>(token, what)));
  } else if (field.type == 'F') {
    store(out, scanner.number<double>(token, what));
  } else if (field.type == 'I') {
    switch (field.size) {
      case 1:
        store(out, parse_integer<std::int8_t>(scanner, token, field));
        break;
      case 2:
        store(out, parse_integer<std::int16_t>(scanner, token, field));
        break;
      case 4:
        store(out, parse_integer<std::int32_t>(scanner, token, field));
        break;
      default:
        store(out, parse_integer<std::int64_t>(scanner, token, field));
        break;
    }
  } else {
    switch (field.size) {
      case 1:
        store(out, parse_integer<std::uint8_t>(scanner, token, field));
        break;
      case 2:
        store(out, parse_integer<std::uint16_t>(scanner, token, field));
        break;
      case 4:
        store(out, parse_integer<std::uint32_t>(scanner, token, field));
        break;
      default:
        store(out, parse_integer<std::uint64_t>(scanner, token, field));
        break;
    }
  }
}

std::vector<std::uint8_t> parse_ascii(LineScanner& scanner, const PcdHeader& header) {
  // Each value takes at least one character and one separator: refuse counts the remaining
  // bytes cannot hold before allocating.
  const std::uint64_t remaining = scanner.reader().remaining();
  std::uint64_t min_bytes = 0;
  if (header.points > 0 &&
      (!io_detail::checked_multiply(header.points, header.elements * 2, min_bytes) ||
       min_bytes - 1 > remaining))
    scanner.fail("header declares " + std::to_string(header.points) + " points of " +
                 std::to_string(header.elements) + " values but only " + std::to_string(remaining) +
                 " bytes remain");
  std::vector<std::uint8_t> records(static_cast<std::size_t>(header.points * header.record_size));
  std::vector<std::string_view> tokens;
  std::string_view line;
  for (std::uint64_t p = 0; p < header.points; ++p) {
    do {
      if (!scanner.next_line(line))
        scanner.fail("truncated data: file ends after " + std::to_string(p) + " of " +
                     std::to_string(header.points) + " points");
      io_detail::split_tokens(line, tokens);
    } while (tokens.empty());
    if (tokens.size() != header.elements)
      scanner.fail_line(std::to_string(tokens.size()) + " values, expected " +
                        std::to_string(header.elements));
    std::uint8_t* record = records.data() + p * header.record_size;
    std::size_t t = 0;
    for (const PcdField& field : header.fields)
      for (std::uint32_t e = 0; e < field.count; ++e)
        encode_ascii_value(scanner, tokens[t++], field, record + field.offset + e * field.size);
  }
  return records;
}

// Where each field's values live: value e of point p of field f is at
// base + start[f] + p * stride[f] + e * size.
struct Layout {
  const std::uint8_t* base = nullptr;
  std::vector<std::uint64_t> start, stride;
};

Layout row_layout(const std::uint8_t* base, const PcdHeader& header) {
  Layout layout{base, {}, {}};
  for (const PcdField& f : header.fields) {
    layout.start.push_back(f.offset);
    layout.stride.push_back(header.record_size);
  }
  return layout;
}

// binary_compressed stores all values of the first field, then all of the second, ...
Layout column_layout(const std::uint8_t* base, const PcdHeader& header) {
  Layout layout{base, {}, {}};
  for (const PcdField& f : header.fields) {
    layout.start.push_back(f.offset * header.points);
    layout.stride.push_back(f.bytes());
  }
  return layout;
}

double load_value(const std::uint8_t* p, const PcdField& field) {
  constexpr bool swap = io_detail::needs_swap(io_detail::Endian::Little);
  using io_detail::load_unaligned;
  if (field.type == 'F')
    return field.size == 4 ? load_unaligned<float, swap>(p) : load_unaligned<double, swap>(p);
  if (field.type == 'I') {
    switch (field.size) {
      case 1:
        return load_unaligned<std::int8_t, swap>(p);
      case 2:
        return load_unaligned<std::int16_t, swap>(p);
      case 4:
        return load_unaligned<std::int32_t, swap>(p);
      default:
        return static_cast<double>(load_unaligned<std::int64_t, swap>(p));
    }
  }
  switch (field.size) {
    case 1:
      return load_unaligned<std::uint8_t, swap>(p);
    case 2:
      return load_unaligned<std::uint16_t, swap>(p);
    case 4:
      return load_unaligned<std::uint32_t, swap>(p);
    default:
      return static_cast<double>(load_unaligned<std::uint64_t, swap>(p));
  }
}

ScalarType scalar_type_of(const PcdField& field) {
  if (field.type == 'F') return field.size == 4 ? ScalarType::Float32 : ScalarType::Float64;
  if (field.type == 'I')
    return field.size == 1   ? ScalarType::Int8
           : field.size == 2 ? ScalarType::Int16
           : field.size == 4 ? ScalarType::Int32
                             : ScalarType::Float64;
  return field.size == 1   ? ScalarType::UInt8
         : field.size == 2 ? ScalarType::UInt16
         : field.size == 4 ? ScalarType::UInt32
                           : ScalarType::Float64;
}

void decode(const PcdHeader& header, const Layout& layout, PointCloud& cloud) {
  const std::size_t n = static_cast<std::size_t>(header.points);
  auto find = [&](std::string_view field_name) -> int {
    for (std::size_t f = 0; f < header.fields.size(); ++f)
      if (header.fields[f].name == field_name) return static_cast<int>(f);
    return -1;
  };
  const int xyz[3] = {find("x"), find("y"), find("z")};
  SCANMEND_CHECK(xyz[0] >= 0 && xyz[1] >= 0 && xyz[2] >= 0, "parse_header checks x y z");
  int normal[3] = {find("normal_x"), find("normal_y"), find("normal_z")};
  bool has_normals = true;
  for (int f : normal)
    has_normals = has_normals && f >= 0 && header.fields[f].count == 1;
  const int rgb = find("rgb") >= 0 ? find("rgb") : find("rgba");
  const bool has_rgb = rgb >= 0 && is_packed_colour(header.fields[rgb]);
  const bool has_alpha = has_rgb && header.fields[rgb].name == "rgba";

  auto at = [&](int f, std::size_t p, std::uint32_t e = 0) {
    return layout.base + layout.start[f] + p * layout.stride[f] + e * header.fields[f].size;
  };
  cloud.positions.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    cloud.positions[p] =
        Vec3f(static_cast<float>(load_value(at(xyz[0], p), header.fields[xyz[0]])),
              static_cast<float>(load_value(at(xyz[1], p), header.fields[xyz[1]])),
              static_cast<float>(load_value(at(xyz[2], p), header.fields[xyz[2]])));
  if (has_normals) {
    cloud.normals.resize(n);
    for (std::size_t p = 0; p < n; ++p)
      for (int k = 0; k < 3; ++k)
        cloud.normals[p][k] =
            static_cast<float>(load_value(at(normal[k], p), header.fields[normal[k]]));
  }
  if (has_rgb) {
    cloud.colors.resize(n);
    if (has_alpha) cloud.alpha.resize(n);
    constexpr bool swap = io_detail::needs_swap(io_detail::Endian::Little);
    for (std::size_t p = 0; p < n; ++p) {
      const auto bits = io_detail::load_unaligned<std::uint32_t, swap>(at(rgb, p));
      cloud.colors[p] =
          Vec3f(static_cast<float>((bits >> 16) & 0xff), static_cast<float>((bits >> 8) & 0xff),
                static_cast<float>(bits & 0xff)) /
          255.0f;
      if (has_alpha) cloud.alpha[p] = static_cast<float>(bits >> 24) / 255.0f;
    }
  }
  for (std::size_t f = 0; f < header.fields.size(); ++f) {
    const PcdField& field = header.fields[f];
    const int fi = static_cast<int>(f);
    const bool used = fi == xyz[0] || fi == xyz[1] || fi == xyz[2] || (has_rgb && fi == rgb) ||
                      (has_normals && (fi == normal[0] || fi == normal[1] || fi == normal[2]));
    if (used || field.name == "_") continue;
    for (std::uint32_t e = 0; e < field.count; ++e) {
      ScalarField& out = cloud.fields.emplace_back();
      out.name = field.count == 1 ? field.name : field.name + "_" + std::to_string(e);
      out.type = scalar_type_of(field);
      out.values.resize(n);
      for (std::size_t p = 0; p < n; ++p)
        out.values[p] = load_value(at(fi, p, e), field);
    }
  }
}

}  // namespace

ReadResult read_pcd_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name + ": empty file");
  ReadResult result;
  LineScanner scanner(bytes, name, options.progress, "read pcd");
  const PcdHeader header = parse_header(scanner, options, result.diagnostics);
  result.diagnostics.declared_points = header.points;
  io_detail::ByteReader& in = scanner.reader();
  const std::uint64_t data_size = header.data_size;

  switch (header.data) {
    case PcdData::Ascii: {
      result.diagnostics.format = "pcd ascii";
      const auto records = parse_ascii(scanner, header);
      decode(header, row_layout(records.data(), header), result.cloud);
      break;
    }
    case PcdData::Binary: {
      result.diagnostics.format = "pcd binary";
      in.require_records(header.points, header.record_size, "point");
      decode(header, row_layout(in.take(data_size, "binary point data").data(), header),
             result.cloud);
      break;
    }
    case PcdData::Compressed: {
      result.diagnostics.format = "pcd binary_compressed";
      const auto compressed_size =
          in.read<std::uint32_t>(io_detail::Endian::Little, "the compressed size");
      const auto uncompressed_size =
          in.read<std::uint32_t>(io_detail::Endian::Little, "the uncompressed size");
      if (uncompressed_size != data_size)
        in.fail("uncompressed size " + std::to_string(uncompressed_size) +
                " differs from POINTS x record size = " + std::to_string(header.points) + " x " +
                std::to_string(header.record_size));
      if (compressed_size > in.remaining())
        in.fail("truncated data: compressed size " + std::to_string(compressed_size) +
                " but only " + std::to_string(in.remaining()) + " bytes remain");
      if (uncompressed_size > std::uint64_t{compressed_size} * kMaxLzfRatio)
        in.fail("uncompressed size " + std::to_string(uncompressed_size) +
                " impossible for LZF data of " + std::to_string(compressed_size) + " bytes");
      const auto compressed = in.take(compressed_size, "compressed data");
      std::vector<std::uint8_t> records(uncompressed_size);
      const LzfResult lzf = lzf_decompress(compressed, records);
      if (!lzf.ok()) in.fail(lzf.error);
      if (lzf.size != records.size())
        in.fail("LZF data decompresses to " + std::to_string(lzf.size) + " bytes, expected " +
                std::to_string(records.size()));
      decode(header, column_layout(records.data(), header), result.cloud);
      break;
    }
  }
  clean_point_cloud(result, options, name);
  return result;
}

ReadResult read_pcd(const std::filesystem::path& path, const ReadOptions& options) {
  const auto bytes = io_detail::load_file(path);
  return read_pcd_from_memory(bytes, path.string(), options);
}

}  // namespace scanmend
