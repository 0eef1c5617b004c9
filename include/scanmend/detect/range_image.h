#pragma once
// Single-view depth frames (RGB-D cameras, one scan of a structured-light or time-of-flight
// sensor) keep the camera's pixel lattice: a point (x, y, z) in camera coordinates lies at
// (x / z, y / z) on a regular grid. Recovered from the points alone, that lattice shows holes
// down to two pixels across, far below what the distance field's cells resolve (docs/detect.md,
// "Session 8: depth frames"). Clouds that are not such frames are recognised as not being one.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct RangeImageOptions {
  /// Each axis's lattice must hold the points this tightly: |mean of exp(2πi u / pitch)| (1: every
  /// point on the lattice; a cloud that is no frame scores near 0).
  float min_coherence = 0.9f;
  /// Share of points allowed off the lattice (farther than a quarter pitch from a node) or
  /// sharing a node with another point.
  float max_irregular = 0.01f;
  /// The points must fill at least this share of their lattice's bounding rectangle.
  float min_fill = 0.2f;
  /// Larger lattices are not built (memory: 4 bytes per pixel).
  std::size_t max_pixels = std::size_t(1) << 24;
  std::size_t min_points = 1000;  ///< fewer points: not treated as a frame
};

inline constexpr Index kNoPixelPoint = ~Index(0);

/// A frame's pixel lattice: pixel (col, row) holds the point at
/// (u0 + col · pitch_u, v0 + row · pitch_v) in (x / z, y / z), or kNoPixelPoint.
struct RangeImage {
  int width = 0, height = 0;
  float pitch_u = 0, pitch_v = 0, u0 = 0, v0 = 0;
  std::vector<Index> pixels;  ///< width × height, row-major
  /// The viewing ray through pixel coordinates (col, row), as (x / z, y / z, 1).
  Vec3f ray(float col, float row) const { return {u0 + col * pitch_u, v0 + row * pitch_v, 1.0f}; }
  /// The pixel coordinates (col, row) a point in front of the camera (z > 0) projects to.
  Eigen::Vector2f pixel_of(const Vec3f& p) const {
    return {(p.x() / p.z() - u0) / pitch_u, (p.y() / p.z() - v0) / pitch_v};
  }
  /// Row-major index of pixel (col, row) in `pixels` (and in any per-pixel array).
  std::size_t index(int col, int row) const {
    return std::size_t(row) * std::size_t(width) + std::size_t(col);
  }
  Index at(int col, int row) const { return pixels[index(col, row)]; }
};

/// The lattice of `pts` when they are a depth frame seen from the origin along +z (every z > 0,
/// both axes' projections on a regular grid, few irregular points); nothing otherwise. The
/// pitch is read off each point's nearest neighbours in `graph` (a kNN graph over `pts`).
std::optional<RangeImage> recover_range_image(std::span<const Vec3f> pts, const KnnGraph& graph,
                                              const RangeImageOptions& options = {});

/// An enclosed gap of the frame: empty pixels, at least two pixels wide everywhere (a gap one
/// pixel wide is a line of dropped pixels its neighbours bridge), not connected to the image's
/// edge through such pixels.
struct ImageGap {
  std::vector<Index> rim;  ///< points of the valid pixels next to the gap, ordered around it
  std::size_t pixels = 0;  ///< empty pixels of the gap
  float center_col = 0, center_row = 0;  ///< centroid of its empty pixels
  /// Share of the rim polygon's length (consecutive rim points, closed) in depth jumps, edges
  /// longer than the `jump_length` given: 0 for a hole in one surface, near 1 for an
  /// occlusion shadow, whose rim runs along a silhouette and the surface behind it.
  float jump_share = 0;
};

/// Turns each of `normals` (#P, one per point of a depth frame in camera coordinates) to face
/// the camera at the origin, which sees every point of its frame.
void face_the_camera(std::span<const Vec3f> pts, std::span<Vec3f> normals);

/// The frame's outline: the points of the valid pixels on the image's edge or 8-adjacent to an
/// empty pixel connected to it (4-connected through empty pixels), increasing.
std::vector<Index> frame_outline(const RangeImage& image);

/// The frame's enclosed gaps, in the order of their first pixel (row-major).
std::vector<ImageGap> find_image_gaps(const RangeImage& image, std::span<const Vec3f> pts,
                                      float jump_length);

}  // namespace scanmend
