#include "scanmend/io/clean.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

ReadResult make(std::vector<Vec3f> positions) {
  ReadResult r;
  r.cloud.positions = std::move(positions);
  return r;
}

TEST(CleanPointCloud, KeepsCleanCloudAndFillsIdentitySourceIndex) {
  ReadResult r = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  r.cloud.triangles = {{0, 1, 2}};
  clean_point_cloud(r, {}, "a.ply");
  EXPECT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{0, 1, 2}));
  ASSERT_EQ(r.cloud.triangles.size(), 1u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 1, 2}));
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 0u);
  EXPECT_EQ(r.diagnostics.merged_duplicates, 0u);
  EXPECT_TRUE(r.diagnostics.warnings.empty());
}

TEST(CleanPointCloud, DropsNonFinitePointsWithAttributesAndFaces) {
  ReadResult r = make({{0, 0, 0}, {kNaN, 0, 0}, {1, 0, 0}, {0, kInf, 0}, {0, 1, 0}, {1, 1, 0}});
  r.cloud.colors = {{0, 0, 0}, {.1f, 0, 0}, {.2f, 0, 0}, {.3f, 0, 0}, {.4f, 0, 0}, {.5f, 0, 0}};
  r.cloud.normals.assign(6, Vec3f::UnitZ());
  r.cloud.alpha = {0, .1f, .2f, .3f, .4f, .5f};
  r.cloud.fields.push_back({"intensity", ScalarType::UInt16, {10, 11, 12, 13, 14, 15}});
  r.cloud.triangles = {{0, 2, 4}, {0, 1, 2}, {2, 5, 4}, {3, 4, 5}};
  clean_point_cloud(r, {}, "a.ply");
  ASSERT_EQ(r.cloud.size(), 4u);
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{0, 2, 4, 5}));
  EXPECT_FLOAT_EQ(r.cloud.colors[1].x(), .2f);
  EXPECT_FLOAT_EQ(r.cloud.colors[3].x(), .5f);
  EXPECT_FLOAT_EQ(r.cloud.alpha[2], .4f);
  EXPECT_EQ(r.cloud.fields[0].values, (std::vector<double>{10, 12, 14, 15}));
  EXPECT_EQ(r.cloud.normals.size(), 4u);
  ASSERT_EQ(r.cloud.triangles.size(), 2u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 1, 2}));
  EXPECT_EQ(r.cloud.triangles[1], (std::array<Index, 3>{1, 3, 2}));
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 2u);
  EXPECT_EQ(r.diagnostics.dropped_faces, 2u);
  EXPECT_EQ(r.diagnostics.warnings.size(), 2u);
  r.cloud.validate();
}

TEST(CleanPointCloud, NonFiniteIsErrorWhenAsked) {
  ReadResult r = make({{0, 0, 0}, {0, 0, kNaN}});
  ReadOptions options;
  options.nonfinite_is_error = true;
  try {
    clean_point_cloud(r, options, "scan.pcd");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scan.pcd: point 1"), std::string::npos) << e.what();
  }
}

TEST(CleanPointCloud, DropsCoordinatesBeyondTheUsableRange) {
  ReadResult r = make({{0, 0, 0}, {1e30f, 0, 0}, {0, -2e18f, 0}, {1e18f, 0, 1}, {0, 1, 0}});
  clean_point_cloud(r, {}, "a.ply");
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{0, 3, 4}));
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 2u);
  ASSERT_EQ(r.diagnostics.warnings.size(), 1u);
  EXPECT_NE(r.diagnostics.warnings[0].find("out-of-range"), std::string::npos);
  EXPECT_FALSE(is_usable_position(Vec3f(0, 0, kNaN)));
  EXPECT_FALSE(is_usable_position(Vec3f(-kInf, 0, 0)));
  EXPECT_TRUE(is_usable_position(Vec3f(-kMaxCoordinate, kMaxCoordinate, 0)));
}

TEST(CleanPointCloud, NoFinitePointIsAnError) {
  ReadResult r = make({{kNaN, 0, 0}});
  EXPECT_THROW(clean_point_cloud(r, {}, "a.ply"), InputError);
  ReadResult empty = make({});
  EXPECT_THROW(clean_point_cloud(empty, {}, "a.ply"), InputError);
}

TEST(CleanPointCloud, MergesBitIdenticalDuplicatesKeepingTheFirst) {
  ReadResult r = make({{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {-0.0f, 0, 0}});
  r.cloud.colors = {{0, 0, 0}, {.1f, 0, 0}, {.2f, 0, 0}, {.3f, 0, 0}, {.4f, 0, 0}, {.5f, 0, 0}};
  // Triangle 0 uses the duplicates (remapped to the first occurrences); triangle 1 collapses.
  r.cloud.triangles = {{2, 4, 3}, {0, 2, 3}};
  clean_point_cloud(r, {}, "a.ply");
  ASSERT_EQ(r.cloud.size(), 4u);  // -0.0 differs from 0.0 bitwise: kept
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{0, 1, 3, 5}));
  EXPECT_FLOAT_EQ(r.cloud.colors[1].x(), .1f);  // the first occurrence's colour
  EXPECT_EQ(r.diagnostics.merged_duplicates, 2u);
  EXPECT_EQ(r.diagnostics.dropped_faces, 1u);
  ASSERT_EQ(r.cloud.triangles.size(), 1u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 1, 2}));
}

TEST(CleanPointCloud, TrailingDuplicatesStillCountAsFileVertices) {
  // The file's last vertices merge into earlier ones: files that name file indices (holes.json)
  // must still be checked against the file's 5 vertices, not against the largest kept index.
  ReadResult r = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 0}});
  clean_point_cloud(r, {}, "a.ply");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.source_points, 5);
  EXPECT_EQ(r.cloud.source_point_count(), 5);
  EXPECT_EQ(select_points(r.cloud, std::vector<Index>{1}).source_point_count(), 5);
}

TEST(CleanPointCloud, MergeCanBeTurnedOff) {
  ReadResult r = make({{0, 0, 0}, {0, 0, 0}});
  ReadOptions options;
  options.merge_duplicates = false;
  clean_point_cloud(r, options, "a.ply");
  EXPECT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.diagnostics.merged_duplicates, 0u);
}

TEST(CleanPointCloud, ComposesAnExistingSourceIndex) {
  ReadResult r = make({{0, 0, 0}, {kNaN, 0, 0}, {2, 0, 0}});
  r.cloud.source_index = {10, 11, 12};
  clean_point_cloud(r, {}, "a.pcd");
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{10, 12}));
}

TEST(CleanPointCloud, TriangleOutOfRangeIsInputError) {
  ReadResult r = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  r.cloud.triangles = {{0, 1, 3}};
  EXPECT_THROW(clean_point_cloud(r, {}, "a.obj"), InputError);
}

TEST(CleanPointCloud, ManyPointsWithDuplicatesMatchABruteForceCount) {
  // 200k points on a coarse grid so that many collide; the count of distinct positions is known.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 99);
  std::vector<Vec3f> pts(200'000);
  std::vector<std::uint8_t> seen(100 * 100 * 10, 0);
  std::size_t distinct = 0;
  for (auto& p : pts) {
    const int a = cell(rng), b = cell(rng), c = cell(rng) % 10;
    p = Vec3f(float(a), float(b), float(c));
    distinct += !seen[(a * 100 + b) * 10 + c]++;
  }
  ReadResult r = make(pts);
  clean_point_cloud(r, {}, "grid.ply");
  EXPECT_EQ(r.cloud.size(), distinct);
  EXPECT_EQ(r.diagnostics.merged_duplicates, pts.size() - distinct);
  for (std::size_t k = 0; k < r.cloud.size(); ++k)
    EXPECT_EQ(pts[r.cloud.source_index[k]], r.cloud.positions[k]);
}

}  // namespace
}  // namespace scanmend
