#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scanmend/io/clean.h"
#include "scanmend/io/xyz.h"
#include "text_scan.h"

namespace scanmend {
namespace {

using io_detail::LineScanner;

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == ',';
}

// Splits a data line on spaces, tabs and commas. Returns false when two commas have no value
// between them (or a comma starts or ends the line): an empty CSV field is not a zero.
bool split_columns(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  bool comma_pending = true;  // a comma before the first value is an empty field too
  bool seen_comma = false;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    if (line[i] == ',') {
      if (comma_pending) return false;
      comma_pending = true;
      seen_comma = true;
      ++i;
    } else if (is_separator(line[i])) {
      ++i;
    } else {
      std::size_t j = i;
      while (j < n && !is_separator(line[j]))
        ++j;
      tokens.push_back(line.substr(i, j - i));
      comma_pending = false;
      i = j;
    }
  }
  return !(seen_comma && comma_pending);
}

bool starts_like_a_name(std::string_view token) {
  const char c = token.front();
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

struct Rows {
  std::size_t columns = 0;
  std::vector<float> values;                // row-major, columns per row
  std::vector<std::uint64_t> line_numbers;  // file line of each row, for messages
  std::size_t size() const { return line_numbers.size(); }
  float at(std::size_t row, std::size_t column) const { return values[row * columns + column]; }
};

// The first row whose columns [c, c+3) are neither a unit vector nor the zero vector (an unknown
// normal), or rows.size().
std::size_t first_non_normal_row(const Rows& rows, std::size_t c) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double a = rows.at(r, c), b = rows.at(r, c + 1), d = rows.at(r, c + 2);
    const double n2 = a * a + b * b + d * d;
    if (n2 != 0.0 && !(std::abs(std::sqrt(n2) - 1.0) <= 0.01)) return r;
  }
  return rows.size();
}

// True when columns [c, c+3) are normals on every row and non-zero on at least one.
bool is_normal_triple(const Rows& rows, std::size_t c) {
  if (first_non_normal_row(rows, c) < rows.size()) return false;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows.at(r, c) != 0.0f || rows.at(r, c + 1) != 0.0f || rows.at(r, c + 2) != 0.0f)
      return true;
  return false;
}

// The first row whose columns [c, c+3) are not all in [0, 255], or rows.size().
std::size_t first_non_colour_row(const Rows& rows, std::size_t c) {
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t k = c; k < c + 3; ++k) {
      const float v = rows.at(r, k);
      if (!(v >= 0.0f && v <= 255.0f)) return r;
    }
  return rows.size();
}

void take_triple(const Rows& rows, std::size_t c, std::vector<Vec3f>& out, float divisor = 1.0f) {
  out.resize(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out[r] = Vec3f(rows.at(r, c), rows.at(r, c + 1), rows.at(r, c + 2)) / divisor;
}

void take_colours(const Rows& rows, std::size_t c, const std::string& name, PointCloud& cloud) {
  const std::size_t bad = first_non_colour_row(rows, c);
  if (bad < rows.size())
    throw InputError(name + ": line " + std::to_string(rows.line_numbers[bad]) + ": columns " +
                     std::to_string(c + 1) + "-" + std::to_string(c + 3) +
                     " are neither a unit normal nor a colour in 0..255");
  float max_value = 0.0f;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t k = c; k < c + 3; ++k)
      max_value = std::max(max_value, rows.at(r, k));
  take_triple(rows, c, cloud.colors, io_detail::colour_divisor(max_value));
}

Rows parse_rows(LineScanner& scanner, const ReadOptions& options, ReadDiagnostics& diagnostics) {
  Rows rows;
  std::vector<std::string_view> tokens;
  std::string_view line;
  bool first = true;
  std::uint64_t first_row_line = 0;
  while (scanner.next_content_line(line, &diagnostics.comments)) {
    if (!split_columns(line, tokens)) scanner.fail_line("empty field between commas");
    if (first) {
      first = false;
      // A Leica .pts count line, or a CSV line of column names: skipped, not data.
      std::uint64_t count = 0;
      if (tokens.size() == 1 &&
          io_detail::parse_token(tokens[0], count) == io_detail::NumberStatus::Ok)
        continue;
      bool names = true, all_numbers = true;
      for (auto t : tokens) {
        double v;
        names = names && starts_like_a_name(t);
        all_numbers = all_numbers && io_detail::parse_token(t, v) == io_detail::NumberStatus::Ok;
      }
      if (names && !all_numbers) {
        diagnostics.comments.push_back("columns: " + io_detail::printable(line, 200));
        continue;
      }
    }
    if (rows.columns == 0) {
      const std::size_t c = tokens.size();
      if (!(c == 3 || c == 4 || c == 6 || c == 7 || c == 9))
        scanner.fail_line(std::to_string(c) +
                          " columns; expected 3 (x y z), 4 (x y z intensity), 6 (x y z + normals "
                          "or colour), 7 (x y z intensity r g b) or 9 (x y z + normals + colour)");
      rows.columns = c;
      first_row_line = scanner.line_number();
    } else if (tokens.size() != rows.columns) {
      scanner.fail_line(std::to_string(tokens.size()) + " columns but line " +
                        std::to_string(first_row_line) + " has " + std::to_string(rows.columns));
    }
    if (rows.size() >= options.max_points)
      scanner.fail("more than max_points = " + std::to_string(options.max_points) + " points");
    static constexpr const char* kWhat[] = {
        "x", "y", "z", "column 4", "column 5", "column 6", "column 7", "column 8", "column 9"};
    for (std::size_t k = 0; k < tokens.size(); ++k)
      rows.values.push_back(static_cast<float>(scanner.number<double>(tokens[k], kWhat[k])));
    rows.line_numbers.push_back(scanner.line_number());
  }
  if (rows.size() == 0) scanner.fail("no points (no data line)");
  return rows;
}

}  // namespace

ReadResult read_xyz_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name + ": empty file");
  ReadResult result;
  result.diagnostics.format = "xyz";
  LineScanner scanner(bytes, name, options.progress, "read xyz");
  const Rows rows = parse_rows(scanner, options, result.diagnostics);
  result.diagnostics.declared_points = rows.size();

  PointCloud& cloud = result.cloud;
  take_triple(rows, 0, cloud.positions);
  switch (rows.columns) {
    case 3:
      break;
    case 4:
    case 7: {
      ScalarField& intensity = cloud.fields.emplace_back();
      intensity.name = "intensity";
      intensity.type = ScalarType::Float32;
      intensity.values.resize(rows.size());
      for (std::size_t r = 0; r < rows.size(); ++r)
        intensity.values[r] = rows.at(r, 3);
      if (rows.columns == 7) take_colours(rows, 4, name, cloud);
      break;
    }
    case 6:
      if (is_normal_triple(rows, 3))
        take_triple(rows, 3, cloud.normals);
      else
        take_colours(rows, 3, name, cloud);
      break;
    case 9:
      if (is_normal_triple(rows, 3)) {
        take_triple(rows, 3, cloud.normals);
        take_colours(rows, 6, name, cloud);
      } else if (is_normal_triple(rows, 6)) {
        take_colours(rows, 3, name, cloud);
        take_triple(rows, 6, cloud.normals);
      } else {
        const std::size_t bad =
            std::max(first_non_normal_row(rows, 3), first_non_normal_row(rows, 6));
        throw InputError(name + ": line " +
                         std::to_string(rows.line_numbers[std::min(bad, rows.size() - 1)]) +
                         ": neither columns 4-6 nor columns 7-9 hold unit normals on every line");
      }
      break;
  }
  clean_point_cloud(result, options, name);
  return result;
}

ReadResult read_xyz(const std::filesystem::path& path, const ReadOptions& options) {
  const auto bytes = io_detail::load_file(path);
  return read_xyz_from_memory(bytes, path.string(), options);
}

}  // namespace scanmend
