#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/io/clean.h"
#include "scanmend/io/obj.h"
#include "text_scan.h"

namespace scanmend {
namespace {

using io_detail::LineScanner;

constexpr std::int64_t kNone = -1;

// Resolves an OBJ index (1-based, or negative relative to the `defined` elements so far) to
// 0-based. Positive indices are checked against the final count once the file is read.
std::int64_t resolve_index(const LineScanner& scanner, std::string_view token,
                           std::uint64_t defined, const char* what) {
  const auto i = scanner.number<std::int64_t>(token, what);
  if (i == 0) scanner.fail_line(std::string(what) + " 0 (OBJ indices start at 1)");
  if (i > 0) return i - 1;
  if (static_cast<std::uint64_t>(-(i + 1)) >= defined)
    scanner.fail_line("relative " + std::string(what) + " " + std::to_string(i) + " but only " +
                      std::to_string(defined) + " defined so far");
  return static_cast<std::int64_t>(defined) + i;
}

struct Corner {
  std::int64_t vertex = kNone;
  std::int64_t normal = kNone;
  std::uint64_t line = 0;
};

}  // namespace

ReadResult read_obj_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name + ": empty file");
  ReadResult result;
  ReadDiagnostics& diagnostics = result.diagnostics;
  diagnostics.format = "obj";
  PointCloud& cloud = result.cloud;
  LineScanner scanner(bytes, name, options.progress, "read obj");
  std::vector<std::string_view> tokens;
  std::string_view line;

  std::vector<Vec3f> vn;
  std::vector<Corner> corners;       // of every face, in order
  std::vector<std::uint32_t> sizes;  // corners per face
  int has_colour = -1;               // unknown until the first vertex
  std::uint64_t colour_line = 0;
  float max_colour = 0.0f;
  bool any_corner_normal = false;

  while (scanner.next_content_line(line, &diagnostics.comments)) {
    io_detail::split_tokens(line, tokens);
    const std::string_view keyword = tokens.front();
    if (keyword == "v") {
      const std::size_t values = tokens.size() - 1;
      if (values != 3 && values != 4 && values != 6)
        scanner.fail_line("vertex with " + std::to_string(values) +
                          " values; expected x y z [w] or x y z r g b");
      const int colour = values == 6 ? 1 : 0;
      if (has_colour < 0) {
        has_colour = colour;
        colour_line = scanner.line_number();
      } else if (colour != has_colour) {
        scanner.fail_line(std::string("vertex ") + (colour ? "with" : "without") +
                          " a colour, but the vertex on line " + std::to_string(colour_line) +
                          (has_colour ? " has one" : " has none"));
      }
      if (cloud.positions.size() >= options.max_points)
        scanner.fail("more than max_points = " + std::to_string(options.max_points) + " vertices");
      auto value = [&](std::size_t k, const char* what) {
        return static_cast<float>(scanner.number<double>(tokens[k], what));
      };
      cloud.positions.emplace_back(value(1, "x"), value(2, "y"), value(3, "z"));
      if (values == 4) (void)value(4, "w");
      if (colour) {
        const Vec3f c(value(4, "red"), value(5, "green"), value(6, "blue"));
        for (int k = 0; k < 3; ++k)
          if (!(c[k] >= 0.0f && c[k] <= 255.0f))
            scanner.fail_line("colour value '" + io_detail::printable(tokens[4 + k]) +
                              "' outside 0..255");
        max_colour = std::max(max_colour, c.maxCoeff());
        cloud.colors.push_back(c);
      }
    } else if (keyword == "vn") {
      if (tokens.size() != 4) scanner.fail_line("vn needs 3 values");
      if (vn.size() >= options.max_points)
        scanner.fail("more than max_points = " + std::to_string(options.max_points) + " normals");
      vn.emplace_back(static_cast<float>(scanner.number<double>(tokens[1], "nx")),
                      static_cast<float>(scanner.number<double>(tokens[2], "ny")),
                      static_cast<float>(scanner.number<double>(tokens[3], "nz")));
    } else if (keyword == "f") {
      if (tokens.size() < 4)
        scanner.fail_line("face with " + std::to_string(tokens.size() - 1) + " corners");
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        // i, i/j, i//k or i/j/k
        std::string_view parts[3];
        std::size_t count = 0;
        std::string_view rest = tokens[k];
        for (;;) {
          const std::size_t slash = rest.find('/');
          if (count == 3)
            scanner.fail_line("corner '" + io_detail::printable(tokens[k]) +
                              "' has more than 3 parts");
          parts[count++] = rest.substr(0, slash);
          if (slash == std::string_view::npos) break;
          rest.remove_prefix(slash + 1);
        }
        Corner corner;
        corner.line = scanner.line_number();
        corner.vertex = resolve_index(scanner, parts[0], cloud.positions.size(), "vertex index");
        if (count >= 2 && !parts[1].empty())
          (void)scanner.number<std::int64_t>(parts[1], "texture index");
        if (count == 3) {
          if (parts[2].empty())
            scanner.fail_line("corner '" + io_detail::printable(tokens[k]) +
                              "' has an empty normal index");
          corner.normal = resolve_index(scanner, parts[2], vn.size(), "normal index");
          any_corner_normal = true;
        }
        corners.push_back(corner);
      }
      sizes.push_back(static_cast<std::uint32_t>(tokens.size() - 1));
    }
    // Everything else (vt, vp, g, o, s, usemtl, mtllib, l, p, curves) carries nothing a point
    // cloud keeps.
  }

  const std::size_t n = cloud.positions.size();
  diagnostics.declared_points = n;
  if (n == 0) scanner.fail("no vertices ('v' lines)");
  if (n > std::numeric_limits<Index>::max())
    scanner.fail("more vertices than a 32-bit index can address");
  for (const Corner& c : corners) {
    if (c.vertex >= static_cast<std::int64_t>(n))
      throw InputError(name + ": line " + std::to_string(c.line) + ": vertex index " +
                       std::to_string(c.vertex + 1) + " out of range (" + std::to_string(n) +
                       " vertices)");
    if (c.normal >= static_cast<std::int64_t>(vn.size()))
      throw InputError(name + ": line " + std::to_string(c.line) + ": normal index " +
                       std::to_string(c.normal + 1) + " out of range (" +
                       std::to_string(vn.size()) + " normals)");
  }
  if (has_colour == 1) {
    const float divisor = io_detail::colour_divisor(max_colour);
    for (auto& c : cloud.colors)
      c /= divisor;
  }

  // Normals: only an unambiguous vertex -> vn mapping becomes per-point normals.
  if (!vn.empty()) {
    std::vector<std::int64_t> normal_of(n, kNone);
    bool consistent = true;
    if (any_corner_normal) {
      for (const Corner& c : corners) {
        if (c.normal == kNone) continue;
        auto& slot = normal_of[static_cast<std::size_t>(c.vertex)];
        if (slot != kNone && slot != c.normal) consistent = false;
        slot = c.normal;
      }
    } else if (vn.size() == n) {
      for (std::size_t i = 0; i < n; ++i)
        normal_of[i] = static_cast<std::int64_t>(i);
    }
    const bool complete =
        std::none_of(normal_of.begin(), normal_of.end(), [](std::int64_t i) { return i == kNone; });
    if (consistent && complete) {
      cloud.normals.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        cloud.normals[i] = vn[static_cast<std::size_t>(normal_of[i])];
    } else {
      diagnostics.warnings.push_back(
          name + ": " + std::to_string(vn.size()) +
          " vn normals ignored (no one-to-one mapping from vertices to normals)");
    }
  }

  if (options.read_faces) {
    std::size_t at = 0;
    for (const std::uint32_t size : sizes) {
      const auto first = static_cast<Index>(corners[at].vertex);
      for (std::uint32_t k = 2; k < size; ++k)
        cloud.triangles.push_back({first, static_cast<Index>(corners[at + k - 1].vertex),
                                   static_cast<Index>(corners[at + k].vertex)});
      at += size;
    }
  }
  clean_point_cloud(result, options, name);
  return result;
}

ReadResult read_obj(const std::filesystem::path& path, const ReadOptions& options) {
  const auto bytes = io_detail::load_file(path);
  return read_obj_from_memory(bytes, path.string(), options);
}

}  // namespace scanmend
