#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

PointCloud three_points() {
  PointCloud c;
  c.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  c.colors = {Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1)};
  c.add_field("intensity", ScalarType::UInt16, 7.0);
  c.triangles = {{0, 1, 2}};
  return c;
}

TEST(PointCloud, ValidateCatchesInconsistentSizes) {
  PointCloud c = three_points();
  EXPECT_NO_THROW(c.validate());
  c.normals.resize(2);
  EXPECT_THROW(c.validate(), PreconditionError);
  c.normals.clear();
  c.triangles.push_back({0, 1, 3});
  EXPECT_THROW(c.validate(), PreconditionError);
}

TEST(PointCloud, SelectKeepsAttributesAndReindexesTriangles) {
  PointCloud c = three_points();
  const std::vector<Index> pick{2, 0, 1};
  PointCloud s = select_points(c, pick);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.positions[0], Vec3f(0, 1, 0));
  EXPECT_EQ(s.colors[0], Vec3f(0, 0, 1));
  EXPECT_EQ(s.source_index_of(0), 2);
  ASSERT_EQ(s.triangles.size(), 1u);
  EXPECT_EQ(s.triangles[0], (std::array<Index, 3>{1, 2, 0}));
  const std::vector<Index> two{0, 1};
  EXPECT_TRUE(select_points(c, two).triangles.empty());
  EXPECT_EQ(select_points(c, two).find_field("intensity")->values.size(), 2u);
}

TEST(PointCloud, AppendFillsMissingAttributes) {
  PointCloud a = three_points();
  PointCloud b;
  b.positions = {Vec3f(5, 5, 5)};
  b.normals = {Vec3f(0, 0, 1)};
  b.source_index = {-1};
  append_points(a, b);
  EXPECT_NO_THROW(a.validate());
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a.normals[0], Vec3f::Zero());
  EXPECT_EQ(a.normals[3], Vec3f(0, 0, 1));
  EXPECT_EQ(a.colors[3], Vec3f::Constant(0.5f));
  EXPECT_EQ(a.find_field("intensity")->values[3], 0.0);
  EXPECT_EQ(a.source_index_of(1), 1);
  EXPECT_EQ(a.source_index_of(3), -1);
}

TEST(PointCloud, BoundingBoxOfSphere) {
  PointCloud s = test::sample_sphere(2000, 2.0f, Vec3f(1, 2, 3));
  const auto box = bounding_box(s);
  EXPECT_NEAR(box.min().x(), -1.0f, 0.05f);
  EXPECT_NEAR(box.max().z(), 5.0f, 0.05f);
}

TEST(ScalarType, SizesAndNames) {
  EXPECT_EQ(scalar_size(ScalarType::Float64), 8u);
  EXPECT_EQ(scalar_size(ScalarType::Int16), 2u);
  EXPECT_STREQ(scalar_name(ScalarType::UInt8), "uchar");
}

}  // namespace
}  // namespace scanmend
