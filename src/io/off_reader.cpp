#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/io/clean.h"
#include "scanmend/io/off.h"
#include "text_scan.h"

namespace scanmend {
namespace {

using io_detail::LineScanner;

struct OffVariant {
  bool texture = false;  // ST: s t per vertex
  bool colour = false;   // C: r g b [a] per vertex
  bool normal = false;   // N: nx ny nz per vertex
};

// Parses the header keyword [ST][C][N][4][n]OFF; false when `word` is not an OFF keyword.
bool parse_keyword(std::string_view word, OffVariant& variant, bool& unsupported) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  unsupported = false;
  if (prefix.starts_with("ST")) variant.texture = true, prefix.remove_prefix(2);
  if (prefix.starts_with("C")) variant.colour = true, prefix.remove_prefix(1);
  if (prefix.starts_with("N")) variant.normal = true, prefix.remove_prefix(1);
  if (prefix == "4" || prefix == "n" || prefix == "4n") {
    unsupported = true;
    return true;
  }
  return prefix.empty();
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

}  // namespace

ReadResult read_off_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name + ": empty file");
  ReadResult result;
  ReadDiagnostics& diagnostics = result.diagnostics;
  PointCloud& cloud = result.cloud;
  LineScanner scanner(bytes, name, options.progress, "read off");
  std::vector<std::string_view> tokens;
  std::string_view line;

  // Header keyword, with the counts possibly on the same line.
  if (!scanner.next_content_line(line, &diagnostics.comments)) scanner.fail("no OFF header");
  io_detail::split_tokens(line, tokens);
  OffVariant variant;
  bool unsupported = false;
  if (!parse_keyword(tokens.front(), variant, unsupported))
    scanner.fail_line("not an OFF file (header '" + io_detail::printable(tokens.front()) + "')");
  if (unsupported)
    scanner.fail_line("unsupported OFF variant '" + io_detail::printable(tokens.front()) +
                      "' (only 3D [ST][C][N]OFF)");
  diagnostics.format = lower(tokens.front());
  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  if (!counts.empty() && counts.front() == "BINARY")
    scanner.fail_line("binary OFF is not supported");
  if (counts.empty()) {
    if (!scanner.next_content_line(line, &diagnostics.comments))
      scanner.fail("file ends before the vertex and face counts");
    io_detail::split_tokens(line, counts);
  }
  if (counts.size() < 2 || counts.size() > 3)
    scanner.fail_line("expected '#vertices #faces [#edges]', got " + std::to_string(counts.size()) +
                      " values");
  const auto vertex_count = scanner.number<std::uint64_t>(counts[0], "the vertex count");
  const auto face_count = scanner.number<std::uint64_t>(counts[1], "the face count");
  if (counts.size() == 3) (void)scanner.number<std::uint64_t>(counts[2], "the edge count");
  diagnostics.declared_points = vertex_count;

  // Never allocate from an unchecked count: every vertex line is at least "0 0 0\n" (the last
  // one may lack its newline). Faces are not allocated from their count; the loop below stops at
  // the end of the data.
  if (vertex_count > options.max_points)
    scanner.fail_line("header declares " + std::to_string(vertex_count) +
                      " vertices, more than max_points = " + std::to_string(options.max_points));
  if (vertex_count > std::numeric_limits<Index>::max())
    scanner.fail_line("header declares more vertices than a 32-bit index can address");
  const std::uint64_t remaining = scanner.reader().remaining();
  std::uint64_t vertex_bytes = 0;
  if (vertex_count > 0 &&
      (!io_detail::checked_multiply(vertex_count, 6, vertex_bytes) || vertex_bytes - 1 > remaining))
    scanner.fail_line("header declares " + std::to_string(vertex_count) + " vertices but only " +
                      std::to_string(remaining) + " bytes remain");

  const std::size_t base = 3 + (variant.normal ? 3 : 0) + (variant.texture ? 2 : 0);
  const std::size_t n = static_cast<std::size_t>(vertex_count);
  cloud.positions.resize(n);
  if (variant.normal) cloud.normals.resize(n);
  if (variant.colour) cloud.colors.resize(n);
  std::size_t colour_values = 0;  // 3 or 4, fixed by the first vertex
  float max_colour = 0.0f;
  for (std::size_t v = 0; v < n; ++v) {
    if (!scanner.next_content_line(line, &diagnostics.comments))
      scanner.fail("file ends after " + std::to_string(v) + " of " + std::to_string(n) +
                   " vertices");
    io_detail::split_tokens(line, tokens);
    std::size_t expected = base;
    if (variant.colour) {
      if (colour_values == 0) {
        colour_values = tokens.size() == base + 4 ? 4 : 3;
        if (colour_values == 4) cloud.alpha.resize(n);
      }
      expected += colour_values;
    }
    if (tokens.size() != expected)
      scanner.fail_line("vertex " + std::to_string(v) + " has " + std::to_string(tokens.size()) +
                        " values, expected " + std::to_string(expected));
    auto value = [&](std::size_t k, const char* what) {
      return static_cast<float>(scanner.number<double>(tokens[k], what));
    };
    cloud.positions[v] = Vec3f(value(0, "x"), value(1, "y"), value(2, "z"));
    std::size_t k = 3;
    if (variant.normal) {
      cloud.normals[v] = Vec3f(value(3, "nx"), value(4, "ny"), value(5, "nz"));
      k += 3;
    }
    if (variant.texture) {
      (void)value(k, "s");
      (void)value(k + 1, "t");
      k += 2;
    }
    if (variant.colour) {
      float rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
      for (std::size_t c = 0; c < colour_values; ++c) {
        rgba[c] = value(k + c, "a colour");
        if (!(rgba[c] >= 0.0f && rgba[c] <= 255.0f))
          scanner.fail_line("colour value '" + io_detail::printable(tokens[k + c]) +
                            "' outside 0..255");
        max_colour = std::max(max_colour, rgba[c]);
      }
      cloud.colors[v] = Vec3f(rgba[0], rgba[1], rgba[2]);
      if (colour_values == 4) cloud.alpha[v] = rgba[3];
    }
  }
  if (variant.colour) {
    const float divisor = io_detail::colour_divisor(max_colour);
    for (auto& c : cloud.colors)
      c /= divisor;
    for (auto& a : cloud.alpha)
      a /= divisor;
  }

  if (options.read_faces) {
    for (std::uint64_t f = 0; f < face_count; ++f) {
      if (!scanner.next_content_line(line, &diagnostics.comments))
        scanner.fail("file ends after " + std::to_string(f) + " of " + std::to_string(face_count) +
                     " faces");
      io_detail::split_tokens(line, tokens);
      const auto corners = scanner.number<std::uint64_t>(tokens[0], "the face's vertex count");
      if (corners < 3) scanner.fail_line("face with " + std::to_string(corners) + " vertices");
      if (corners > tokens.size() - 1)
        scanner.fail_line("face declares " + std::to_string(corners) + " vertices but lists " +
                          std::to_string(tokens.size() - 1));
      // Extra values after the indices are a face colour, which a point cloud has no use for.
      auto corner = [&](std::size_t c) {
        const auto i = scanner.number<std::uint64_t>(tokens[1 + c], "a vertex index");
        if (i >= vertex_count)
          scanner.fail_line("vertex index " + std::to_string(i) + " out of range (" +
                            std::to_string(vertex_count) + " vertices)");
        return static_cast<Index>(i);
      };
      const Index first = corner(0);
      Index previous = corner(1);
      for (std::size_t c = 2; c < corners; ++c) {
        const Index next = corner(c);
        cloud.triangles.push_back({first, previous, next});
        previous = next;
      }
    }
  }
  clean_point_cloud(result, options, name);
  return result;
}

ReadResult read_off(const std::filesystem::path& path, const ReadOptions& options) {
  const auto bytes = io_detail::load_file(path);
  return read_off_from_memory(bytes, path.string(), options);
}

}  // namespace scanmend
