// A depth frame's fill on its pixel lattice (docs/fill.md, "Session 8: depth frames"): one new
// point per empty pixel of the hole, on the pixel's ray, at the fill's surface.

#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/range_image.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr int kWidth = 120, kHeight = 100;
constexpr float kPitch = 1.0f / 200.0f;

// A tilted wall z = 2 + 0.3 x, 2 m away, with a round dropout of radius 7 pixels.
bool in_dropout(int col, int row) {
  return std::hypot(float(col - 60), float(row - 50)) < 7.0f;
}

float wall_depth(float col, float row) {
  const Vec3f d = test::depth_frame_ray(kWidth, kHeight, kPitch, col, row);
  return 2.0f / (1.0f - 0.3f * d.x());
}

PointCloud wall_with_dropout() {
  return test::sample_depth_frame(
      kWidth, kHeight, kPitch, [](int c, int r) { return wall_depth(float(c), float(r)); },
      [](int c, int r) { return !in_dropout(c, r); });
}

// The pixel a point projects to, when it lies within `tolerance` pixels of one.
std::optional<std::pair<int, int>> lattice_pixel(const Vec3f& p, float tolerance) {
  const float col = p.x() / p.z() / kPitch + 0.5f * kWidth;
  const float row = p.y() / p.z() / kPitch + 0.5f * kHeight;
  if (std::abs(col - std::round(col)) > tolerance || std::abs(row - std::round(row)) > tolerance)
    return std::nullopt;
  return std::make_pair(int(std::lround(col)), int(std::lround(row)));
}

TEST(FillLattice, NewPointsOfADepthFrameAreOnePerEmptyPixelOfTheHole) {
  const PointCloud frame = wall_with_dropout();
  const HoleDetectionResult holes = detect_holes(frame);
  ASSERT_EQ(holes.holes.size(), 1u);
  FillOptions options;
  options.method = FillMethod::Smooth;
  const FillResult fill = fill_holes(frame, holes, options);
  ASSERT_EQ(fill.holes.size(), 1u);
  EXPECT_TRUE(fill.holes[0].on_lattice);
  std::size_t dropout = 0;
  for (int r = 0; r < kHeight; ++r)
    for (int c = 0; c < kWidth; ++c)
      dropout += in_dropout(c, r);
  // Every new point on the ray of an empty pixel of the dropout, one per pixel, at the wall.
  std::set<std::pair<int, int>> seen;
  for (const Vec3f& p : fill.added.positions) {
    const auto px = lattice_pixel(p, 1e-3f);
    ASSERT_TRUE(px.has_value()) << p.transpose();
    EXPECT_TRUE(in_dropout(px->first, px->second)) << px->first << ", " << px->second;
    EXPECT_TRUE(seen.insert(*px).second)
        << "two points on pixel " << px->first << ", " << px->second;
    // The wall's points are 0.01 apart here: within a tenth of that.
    EXPECT_NEAR(p.z(), wall_depth(float(px->first), float(px->second)), 1e-3f);
  }
  EXPECT_EQ(fill.holes[0].points_added, fill.added.size());
  EXPECT_GE(seen.size(), dropout * 9 / 10);
  // The output is a frame again: input and new points on one lattice, no node shared.
  PointCloud out = frame;
  out.positions.insert(out.positions.end(), fill.added.positions.begin(),
                       fill.added.positions.end());
  const KdTree tree(out.positions);
  const auto image = recover_range_image(out.positions, build_knn_graph(tree, 16));
  ASSERT_TRUE(image.has_value());
  // Without the lattice, the fill's own samples (a hexagonal lattice in the hole's plane).
  options.depth_frame_lattice = false;
  const FillResult own = fill_holes(frame, holes, options);
  EXPECT_FALSE(own.holes[0].on_lattice);
  std::size_t on_nodes = 0;
  for (const Vec3f& p : own.added.positions)
    on_nodes += lattice_pixel(p, 1e-3f).has_value();
  EXPECT_LT(on_nodes, own.added.size() / 10);
}

// A frame's camera sees each of its points, so the fill's normals face it: the input's (written
// out for an input without normals) and the new points'. The scene is a bowl seen from above
// (its middle 2.4 away, its rim nearer): the MST's outward rule (orient_normals_mst) turns a
// concave sheet's normals away from its centroid, which lies on the camera's side.
TEST(FillLattice, NormalsOfADepthFrameFaceItsCamera) {
  const auto bowl = [](int c, int r) {
    const Vec3f d = test::depth_frame_ray(kWidth, kHeight, kPitch, float(c), float(r));
    return 2.4f - 3.0f * (d.x() * d.x() + d.y() * d.y());
  };
  const PointCloud frame = test::sample_depth_frame(kWidth, kHeight, kPitch, bowl,
                                                    [](int c, int r) { return !in_dropout(c, r); });
  const HoleDetectionResult holes = detect_holes(frame);
  ASSERT_EQ(holes.holes.size(), 1u);
  FillOptions options;
  options.method = FillMethod::Smooth;
  const FillResult fill = fill_holes(frame, holes, options);
  ASSERT_EQ(fill.input_normals.size(), frame.size());
  ASSERT_GT(fill.added.size(), 0u);
  std::size_t away = 0;
  for (std::size_t i = 0; i < frame.size(); ++i)
    away += fill.input_normals[i].dot(frame.positions[i]) >= 0;
  for (std::size_t i = 0; i < fill.added.size(); ++i)
    away += fill.added.normals[i].dot(fill.added.positions[i]) >= 0;
  EXPECT_EQ(away, 0u);
}

TEST(FillLattice, CloudsThatAreNoFrameKeepTheFillsOwnSamples) {
  // The same wall seen from elsewhere (moved off its camera's origin): no lattice.
  PointCloud moved = wall_with_dropout();
  for (Vec3f& p : moved.positions)
    p += Vec3f(0.4f, 0.1f, 0.3f);
  const HoleDetectionResult holes = detect_holes(moved);
  ASSERT_EQ(holes.holes.size(), 1u);
  FillOptions options;
  options.method = FillMethod::Smooth;
  const FillResult a = fill_holes(moved, holes, options);
  options.depth_frame_lattice = false;
  const FillResult b = fill_holes(moved, holes, options);
  EXPECT_FALSE(a.holes[0].on_lattice);
  EXPECT_EQ(a.added.positions, b.added.positions);
}

}  // namespace
}  // namespace scanmend
