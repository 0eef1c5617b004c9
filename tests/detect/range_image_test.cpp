// Depth frames (docs/detect.md, "Session 8: depth frames"): the pixel lattice of a single view
// recovered from its points, its enclosed gaps, and the holes detect_holes takes from them.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/range_image.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr int kWidth = 160, kHeight = 120;
constexpr float kPitch = 1.0f / 200.0f;  // a focal length of 200 pixels

// Where the synthetic frame has no depth, and why.
enum class Pixel { Valid, RoundHole, SquareHole, DroppedLine, Shadow, EdgeGap };

// A tilted wall 2 m away seen by a 160 × 120 camera, with a box 1 m away in front of it and the
// box's shadow (the projector's offset) a strip 3 pixels wide along its right side; a round
// dropout of radius 4 pixels and a 2 × 2 one on the wall, a line of single dropped pixels, and a
// gap at the image's edge.
Pixel pixel_kind(int col, int row) {
  const bool box = col >= 100 && col < 120 && row >= 30 && row < 70;
  if (box) return Pixel::Valid;
  if (col >= 120 && col < 123 && row >= 30 && row < 70) return Pixel::Shadow;
  if (std::hypot(float(col - 40), float(row - 40)) < 4.0f) return Pixel::RoundHole;
  if ((col == 60 || col == 61) && (row == 90 || row == 91)) return Pixel::SquareHole;
  if (row == 100 && col >= 20 && col < 50) return Pixel::DroppedLine;
  if (col < 6 && row >= 60 && row < 80) return Pixel::EdgeGap;
  return Pixel::Valid;
}

Vec3f pixel_ray(float col, float row) {
  return test::depth_frame_ray(kWidth, kHeight, kPitch, col, row);
}

// Depth along the ray: the box's front face, or the wall z = 2 + 0.3 x.
float pixel_depth(int col, int row) {
  if (col >= 100 && col < 120 && row >= 30 && row < 70) return 1.0f;
  const Vec3f d = pixel_ray(float(col), float(row));
  return 2.0f / (1.0f - 0.3f * d.x());
}

PointCloud synthetic_frame() {
  return test::sample_depth_frame(kWidth, kHeight, kPitch, pixel_depth, [](int col, int row) {
    return pixel_kind(col, row) == Pixel::Valid;
  });
}

Vec3f wall_point(float col, float row) {
  const Vec3f d = pixel_ray(col, row);
  return (2.0f / (1.0f - 0.3f * d.x())) * d;
}

std::optional<RangeImage> recover(const PointCloud& c) {
  const KdTree tree(c.positions);
  return recover_range_image(c.positions, build_knn_graph(tree, 16));
}

TEST(RangeImage, RecoversTheLatticeOfADepthFrame) {
  const PointCloud c = synthetic_frame();
  const auto image = recover(c);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->width, kWidth);
  EXPECT_EQ(image->height, kHeight);
  EXPECT_NEAR(image->pitch_u, kPitch, 1e-6f);
  EXPECT_NEAR(image->pitch_v, kPitch, 1e-6f);
  std::size_t filled = 0;
  for (int row = 0; row < kHeight; ++row)
    for (int col = 0; col < kWidth; ++col) {
      const Index p = image->at(col, row);
      ASSERT_EQ(p != kNoPixelPoint, pixel_kind(col, row) == Pixel::Valid) << col << ", " << row;
      if (p == kNoPixelPoint) continue;
      ++filled;
      const Vec3f& q = c.positions[p];
      EXPECT_NEAR(q.x() / q.z(), pixel_ray(float(col), float(row)).x(), 1e-5f);
      EXPECT_NEAR(q.y() / q.z(), pixel_ray(float(col), float(row)).y(), 1e-5f);
    }
  EXPECT_EQ(filled, c.size());
}

TEST(RangeImage, CloudsThatAreNoFrameHaveNone) {
  // Around the origin (z of both signs), and a random sampling in front of the camera.
  EXPECT_FALSE(recover(test::sample_sphere(20000, 1.0f)).has_value());
  EXPECT_FALSE(recover(test::sample_sphere(20000, 0.5f, Vec3f(0, 0, 3))).has_value());
  // A frame moved away from its camera's origin is no longer on a lattice of x / z, y / z.
  PointCloud moved = synthetic_frame();
  for (Vec3f& p : moved.positions)
    p += Vec3f(0.3f, -0.2f, 0.5f);
  EXPECT_FALSE(recover(moved).has_value());
  // Too few points to say, even with no lower bound on their number: two along one axis give
  // no pitch along the other.
  PointCloud two;
  two.positions = {Vec3f(0, 0, 1), Vec3f(0.01f, 0, 1)};
  const KdTree tree(two.positions);
  RangeImageOptions any;
  any.min_points = 0;
  EXPECT_FALSE(recover_range_image(two.positions, build_knn_graph(tree, 16), any).has_value());
}

TEST(RangeImage, EnclosedGapsAreFoundAndShadowsMeasuredAsDepthJumps) {
  const PointCloud c = synthetic_frame();
  const auto image = recover(c);
  ASSERT_TRUE(image.has_value());
  // The wall's points are about 0.01 apart (2 m × 1/200), the box's 0.005.
  const auto gaps = find_image_gaps(*image, c.positions, 0.05f);
  // The round hole, the square one and the shadow; not the dropped line (one pixel wide, its
  // neighbours bridge it) nor the gap at the image's edge (outside the frame).
  ASSERT_EQ(gaps.size(), 3u);
  std::size_t round_pixels = 0;
  for (int row = 0; row < kHeight; ++row)
    for (int col = 0; col < kWidth; ++col)
      round_pixels += pixel_kind(col, row) == Pixel::RoundHole;
  int round = 0, square = 0, shadow = 0;
  for (const ImageGap& g : gaps) {
    const Pixel kind = pixel_kind(int(std::lround(g.center_col)), int(std::lround(g.center_row)));
    if (kind == Pixel::RoundHole) {
      ++round;
      EXPECT_EQ(g.pixels, round_pixels);
      EXPECT_LT(g.jump_share, 0.01f);
    } else if (kind == Pixel::SquareHole) {
      ++square;
      EXPECT_EQ(g.pixels, 4u);
      EXPECT_EQ(g.rim.size(), 12u);
      EXPECT_LT(g.jump_share, 0.01f);
    } else if (kind == Pixel::Shadow) {
      ++shadow;
      // The box's edge and the wall, a metre apart: above the occlusion threshold.
      EXPECT_GT(g.jump_share, DetectOptions{}.max_image_jump_share);
    }
    // The rim goes once around the gap: consecutive points are pixel neighbours (away from
    // the shadow's depth jumps).
    if (kind != Pixel::Shadow) {
      for (std::size_t i = 0; i < g.rim.size(); ++i) {
        EXPECT_LT((c.positions[g.rim[i]] - c.positions[g.rim[(i + 1) % g.rim.size()]]).norm(),
                  0.035f);
      }
    }
  }
  EXPECT_EQ(round, 1);
  EXPECT_EQ(square, 1);
  EXPECT_EQ(shadow, 1);
}

// Whether pixel (col, row) is valid and 8-adjacent to a pixel of `kind`.
bool next_to(int col, int row, Pixel kind) {
  if (pixel_kind(col, row) != Pixel::Valid) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = col + dx, y = row + dy;
      if (x >= 0 && y >= 0 && x < kWidth && y < kHeight && pixel_kind(x, y) == kind) return true;
    }
  return false;
}

TEST(RangeImage, OutlineIsTheImagesEdgeAndTheGapsOpenToIt) {
  const PointCloud c = synthetic_frame();
  const auto image = recover(c);
  ASSERT_TRUE(image.has_value());
  const std::vector<Index> outline = frame_outline(*image);
  std::vector<char> on(c.size(), 0);
  for (const Index p : outline)
    on[p] = 1;
  for (int row = 0; row < kHeight; ++row)
    for (int col = 0; col < kWidth; ++col) {
      const Index p = image->at(col, row);
      if (p == kNoPixelPoint) continue;
      const bool edge = col == 0 || row == 0 || col == kWidth - 1 || row == kHeight - 1 ||
                        next_to(col, row, Pixel::EdgeGap);
      EXPECT_EQ(bool(on[p]), edge) << col << ", " << row;
    }
}

// The image column and row a point projects to.
Eigen::Vector2f pixel_of(const Vec3f& p) {
  return {p.x() / p.z() / kPitch + 80.0f, p.y() / p.z() / kPitch + 60.0f};
}

TEST(DetectHoles, DepthFrameGapsAreHolesAndItsShadowIsNot) {
  const PointCloud c = synthetic_frame();
  const HoleDetectionResult r = detect_holes(c);
  EXPECT_TRUE(r.diagnostics.range_image);
  const Vec3f round = wall_point(40, 40), square = wall_point(60.5f, 90.5f);
  int at_round = 0, at_square = 0;
  for (const Hole& h : r.holes) {
    at_round += (h.center - round).norm() < 0.5f * 0.04f;
    at_square += (h.center - square).norm() < 0.5f * 0.015f;
    // Nothing in the shadow, nor in the part of the wall the box hides.
    const Eigen::Vector2f px = pixel_of(h.center);
    EXPECT_FALSE(px.x() > 97 && px.x() < 126 && px.y() > 27 && px.y() < 73) << h.center.transpose();
  }
  EXPECT_EQ(at_round, 1);
  // The 2 × 2 dropout has a rim of 12 points (≥ min_hole_points 8); the field's cells
  // (1.5 spacings) do not resolve it.
  EXPECT_EQ(at_square, 1);
  // The shadow's gap, and the wall's gap behind the box, which the field finds as a hole of the
  // wall's sheet: its centre's pixel shows the box in front of it.
  EXPECT_EQ(r.diagnostics.image_occlusions, 2u);
  // The border: the frame's outline, the shadow's rim, and nothing near the holes.
  const auto image = recover(c);
  ASSERT_TRUE(image.has_value());
  const std::vector<Index> outline = frame_outline(*image);
  EXPECT_TRUE(std::includes(r.border.begin(), r.border.end(), outline.begin(), outline.end()));
  for (const ImageGap& g : find_image_gaps(*image, c.positions, 0.05f)) {
    std::vector<Index> rim = g.rim;
    std::sort(rim.begin(), rim.end());
    const bool shadow = g.jump_share >= DetectOptions{}.max_image_jump_share;
    const bool on_border = std::includes(r.border.begin(), r.border.end(), rim.begin(), rim.end());
    EXPECT_EQ(on_border, shadow);
  }
  for (const Index p : r.border) {
    const Eigen::Vector2f px = pixel_of(c.positions[p]);
    const bool near_box = px.x() > 97 && px.x() < 126 && px.y() > 27 && px.y() < 73;
    EXPECT_TRUE(near_box || std::binary_search(outline.begin(), outline.end(), p))
        << px.transpose();
  }
  DetectOptions without;
  without.range_image_holes = false;
  const HoleDetectionResult field_only = detect_holes(c, without);
  EXPECT_FALSE(field_only.diagnostics.range_image);
  int field_square = 0;
  for (const Hole& h : field_only.holes)
    field_square += (h.center - square).norm() < 0.5f * 0.015f;
  EXPECT_EQ(field_square, 0);
}

// A frame's camera sits at the origin and sees every point, so each normal faces it; and its
// holes are all found on the lattice, so the field's band is narrowed (frame_band_cells) with
// the same holes found as at the full band.
TEST(DetectHoles, DepthFrameNormalsFaceTheCameraAndItsBandIsNarrow) {
  const PointCloud c = synthetic_frame();
  const HoleDetectionResult r = detect_holes(c);
  ASSERT_TRUE(r.diagnostics.range_image);
  EXPECT_EQ(r.diagnostics.band_cells, DetectOptions{}.frame_band_cells);
  std::size_t facing = 0, oriented = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (r.oriented_normals[i].isZero()) continue;
    ++oriented;
    facing += r.oriented_normals[i].dot(c.positions[i]) < 0;
  }
  EXPECT_GT(oriented, c.size() * 9 / 10);
  EXPECT_EQ(facing, oriented);
  for (const Hole& h : r.holes)
    EXPECT_LT(h.normal.dot(h.center), 0) << h.center.transpose();
  DetectOptions full;
  full.frame_band_cells = full.max_band_cells;
  const HoleDetectionResult wide = detect_holes(c, full);
  EXPECT_GT(wide.diagnostics.band_cells, r.diagnostics.band_cells);
  ASSERT_EQ(wide.holes.size(), r.holes.size());
  for (std::size_t k = 0; k < r.holes.size(); ++k) {
    EXPECT_LT((wide.holes[k].center - r.holes[k].center).norm(), 1e-6f);
    EXPECT_EQ(wide.holes[k].boundary, r.holes[k].boundary);
  }
}

struct TrueHole {
  Vec3f center;
  float radius;
};

TEST(DetectHolesRealData, KinectFrameSmallHolesAreFoundFromItsPixelLattice) {
  SCANMEND_REQUIRE_DATA(path, "kinect_tabletop_rgb.ply");
  const PointCloud cloud = read_ply(path).cloud;
  const HoleDetectionResult r = detect_holes(cloud);
  // The benchmark's truth (bench/fidelity/cases.py: boundary loops of the frame's image-plane
  // mesh that are no occlusion outlines, mean radius ≥ 1.5 s), and its two minor loops.
  const std::vector<TrueHole> scored = {{Vec3f(-0.19850f, -0.02812f, 0.66999f), 0.02056f},
                                        {Vec3f(-0.24045f, -0.06626f, 0.60324f), 0.00524f},
                                        {Vec3f(-0.41357f, 0.03947f, 0.75390f), 0.00809f},
                                        {Vec3f(-0.38118f, 0.08060f, 0.69567f), 0.00543f}};
  const std::vector<TrueHole> minor = {{Vec3f(0.10538f, 0.19472f, 0.53167f), 0.00224f},
                                       {Vec3f(-0.23250f, -0.06772f, 0.60160f), 0.00253f}};
  EXPECT_TRUE(r.diagnostics.range_image);
  EXPECT_EQ(r.diagnostics.image_size[0], 602);
  EXPECT_EQ(r.diagnostics.image_size[1], 448);
  EXPECT_GE(r.diagnostics.image_occlusions, 20u);  // the objects' shadows
  for (const TrueHole& t : scored) {
    int n = 0;
    for (const Hole& h : r.holes)
      n += (h.center - t.center).norm() < 0.5f * t.radius;
    EXPECT_EQ(n, 1) << t.center.transpose();
  }
  // Every other hole is one of the minor loops (the benchmark's matching rule).
  for (const Hole& h : r.holes) {
    bool known = false;
    for (const TrueHole& t : scored)
      known = known || (h.center - t.center).norm() < 0.5f * t.radius;
    for (const TrueHole& t : minor)
      known = known || (h.center - t.center).norm() < t.radius + 0.5f * h.radius;
    EXPECT_TRUE(known) << h.center.transpose();
  }
  EXPECT_FALSE(r.border.empty());
}

}  // namespace
}  // namespace scanmend
