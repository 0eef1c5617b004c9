// Reading the real scans of ../shared/data (counts from its README); skipped when absent.

#include <gtest/gtest.h>

#include "scanmend/io/ply.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

struct Expectation {
  const char* file;
  std::size_t vertices, faces;
  bool normals, colors;
};

void check(const Expectation& e) {
  SCANMEND_REQUIRE_DATA(path, e.file);
  const ReadResult r = read_ply(path);
  EXPECT_EQ(r.diagnostics.format, "ply binary_little_endian");
  EXPECT_EQ(r.diagnostics.declared_points, e.vertices);
  EXPECT_EQ(r.cloud.size() + r.diagnostics.merged_duplicates + r.diagnostics.dropped_nonfinite,
            e.vertices);
  EXPECT_EQ(r.cloud.triangles.size() + r.diagnostics.dropped_faces, e.faces);
  EXPECT_EQ(r.cloud.has_normals(), e.normals);
  EXPECT_EQ(r.cloud.has_colors(), e.colors);
  EXPECT_FALSE(r.cloud.has_alpha());
  EXPECT_TRUE(r.cloud.fields.empty());
  r.cloud.validate();
  ASSERT_EQ(r.cloud.source_index.size(), r.cloud.size());
  for (std::size_t i = 1; i < r.cloud.size(); ++i)
    ASSERT_LT(r.cloud.source_index[i - 1], r.cloud.source_index[i]);
  if (e.colors) {
    bool coloured = false;  // not all black: the colours were really read
    for (const auto& c : r.cloud.colors) {
      ASSERT_TRUE(c.minCoeff() >= 0.f && c.maxCoeff() <= 1.f);
      coloured = coloured || c.maxCoeff() > 0.f;
    }
    EXPECT_TRUE(coloured);
  }
}

TEST(PlyRealScan, BunnyClosed) {
  check({"bunny_closed.ply", 37706, 75408, false, false});
}
TEST(PlyRealScan, Armadillo) {
  check({"armadillo.ply", 26002, 52000, false, false});
}
TEST(PlyRealScan, RockerArm) {
  check({"rocker_arm.ply", 10044, 20088, false, false});
}
TEST(PlyRealScan, BunnyScan) {
  check({"bunny_scan.ply", 34834, 69451, false, false});
}
TEST(PlyRealScan, RoomFragmentHasNormalsAndColours) {
  check({"room_fragment_rgb.ply", 64365, 127229, true, true});
}
TEST(PlyRealScan, Chameleon) {
  check({"chameleon_rgb.ply", 4594, 0, true, true});
}
TEST(PlyRealScan, KinectTabletop) {
  check({"kinect_tabletop_rgb.ply", 241407, 0, false, true});
}

TEST(PlyRealScan, ClosedBunnyHasNoDuplicatesOrDroppedFaces) {
  SCANMEND_REQUIRE_DATA(path, "bunny_closed.ply");
  const ReadResult r = read_ply(path);
  EXPECT_EQ(r.cloud.size(), 37706u);
  EXPECT_EQ(r.cloud.triangles.size(), 75408u);
}

}  // namespace
}  // namespace scanmend
