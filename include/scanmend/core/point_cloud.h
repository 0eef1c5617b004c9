#pragma once
// The plain point-cloud data struct every stage reads and writes. It owns no algorithms;
// stages are free functions taking a PointCloud and an options struct.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scanmend/core/types.h"

namespace scanmend {

/// Largest coordinate magnitude the stages accept. Beyond it squared distances overflow single
/// precision (3 · (2 · 10¹⁸)² ≈ 1.2 · 10³⁷ < 3.4 · 10³⁸): a point at 10³⁰ among points in [0, 1]
/// made every score of the outlier test infinite and the distance field index its bucket queue
/// with an infinite distance. Such values are a scanner's sentinels or corrupt data, never a
/// real position; the readers drop them as they drop NaN/Inf.
inline constexpr float kMaxCoordinate = 1e18f;

/// True when every coordinate of `p` is finite and within ±kMaxCoordinate.
inline bool is_usable_position(const Vec3f& p) {
  // Each comparison is false for NaN (Eigen's maxCoeff may skip a NaN).
  return std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate &&
         std::abs(p.z()) <= kMaxCoordinate;
}

/// Storage type of an extra per-point property, as PLY names them.
enum class ScalarType : std::uint8_t {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

/// Size in bytes of one value of `type`.
std::size_t scalar_size(ScalarType type);
/// PLY name of `type` ("char", "uchar", ..., "double").
const char* scalar_name(ScalarType type);

/// An extra per-point property kept from the input and written back out (e.g. `intensity`,
/// `confidence`, or the `hole_id` the filler adds). Every PLY scalar type is exact in a double.
struct ScalarField {
  std::string name;
  ScalarType type = ScalarType::Float32;
  std::vector<double> values;  ///< #P values, one per point
};

struct PointCloud {
  std::vector<Vec3f> positions;     ///< #P point locations
  std::vector<Vec3f> normals;       ///< empty, or #P unit normals
  std::vector<Vec3f> colors;        ///< empty, or #P RGB in [0, 1] as stored (sRGB-encoded)
  std::vector<float> alpha;         ///< empty, or #P opacities in [0, 1]
  std::vector<ScalarField> fields;  ///< extra per-point properties, each with #P values
  /// Surface triangles (#F, indices into positions) when the input had faces; polygons are
  /// fan-triangulated. Empty for a pure point set.
  std::vector<std::array<Index, 3>> triangles;
  /// For each point, its vertex index in the file it was read from, so that indices written out
  /// (hole boundaries) refer to the input file's vertex order even after NaN points were dropped
  /// or duplicates merged. Empty means the identity.
  std::vector<std::int64_t> source_index;
  /// Vertices of the source file (merged duplicates and dropped points included), so that files
  /// naming file indices (holes.json, plans) can be checked against it; 0 = unknown.
  std::int64_t source_points = 0;

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_colors() const { return !colors.empty(); }
  bool has_alpha() const { return !alpha.empty(); }

  /// Index in the source file of point `i`.
  std::int64_t source_index_of(Index i) const { return source_index.empty() ? i : source_index[i]; }
  /// Vertex count of the source file: source_points when known, never less than the largest
  /// source index + 1 nor than size().
  std::int64_t source_point_count() const;

  ScalarField* find_field(std::string_view name);
  const ScalarField* find_field(std::string_view name) const;
  /// Adds (or replaces) a field filled with `fill`.
  ScalarField& add_field(std::string name, ScalarType type, double fill = 0.0);

  /// Throws PreconditionError when per-point arrays disagree with positions.size() or a triangle
  /// indexes past the end.
  void validate() const;
};

/// Axis-aligned bounding box of the positions (empty box for an empty cloud).
Eigen::AlignedBox3f bounding_box(const PointCloud& cloud);

/// Mean of the points, summed in double precision (zero for no points).
Vec3f centroid(std::span<const Vec3f> points);

/// The points `indices` of `cloud`, with all their attributes, in the order given. Triangles are
/// kept when all three corners are selected (re-indexed); source indices are carried over.
PointCloud select_points(const PointCloud& cloud, std::span<const Index> indices);

/// Appends `tail` to `head`. Attributes present in only one of them are filled with defaults
/// (normal 0, colour 0.5 grey, alpha 1, field 0) so that the result stays consistent.
void append_points(PointCloud& head, const PointCloud& tail);

}  // namespace scanmend
