#include "scanmend/io/xyz.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include "scanmend/core/error.h"
#include "scanmend/io/read_point_cloud.h"
#include "support/data_path.h"
#include "support/fixtures.h"
#include "support/reader_testing.h"

namespace scanmend {
namespace {

using test::bytes_of;

ReadResult read(const std::string& text, const ReadOptions& options = {}) {
  return read_xyz_from_memory(bytes_of(text), "scan.xyz", options);
}

void expect_error(const std::string& text, std::initializer_list<const char*> parts,
                  const ReadOptions& options = {}) {
  test::expect_input_error([&] { read(text, options); }, "scan.xyz", parts, text);
}

std::string shortest(float v) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

TEST(Xyz, PlainPointsWithCommentsBlankLinesTabsAndCrlf) {
  const auto r =
      read("# a scan\r\n\r\n1 2 3\r\n4\t5\t6  # trailing comment\r\n  \t\r\n-7.5 8e1 +9\r\n");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.positions[0], Vec3f(1, 2, 3));
  EXPECT_EQ(r.cloud.positions[1], Vec3f(4, 5, 6));
  EXPECT_EQ(r.cloud.positions[2], Vec3f(-7.5f, 80.0f, 9.0f));
  EXPECT_FALSE(r.cloud.has_colors());
  EXPECT_FALSE(r.cloud.has_normals());
  EXPECT_EQ(r.diagnostics.format, "xyz");
  EXPECT_EQ(r.diagnostics.declared_points, 3u);
  ASSERT_EQ(r.diagnostics.comments.size(), 1u);
  EXPECT_EQ(r.diagnostics.comments[0], "a scan");
}

TEST(Xyz, CommaSeparatedWithHeaderLineAndNoFinalNewline) {
  const auto r = read("x,y,z,red,green,blue\n0.5, 1.5, 2.5, 255, 0, 128\n3,4,5,10,20,30");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.positions[0], Vec3f(0.5f, 1.5f, 2.5f));
  EXPECT_EQ(r.cloud.positions[1], Vec3f(3, 4, 5));
  ASSERT_TRUE(r.cloud.has_colors());
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1.0f, 0.0f, 128.0f / 255.0f));
  EXPECT_EQ(r.cloud.colors[1], Vec3f(10.0f / 255, 20.0f / 255, 30.0f / 255));
}

TEST(Xyz, ColourScaleIsDecidedPerFile) {
  // All values <= 1: floats in [0, 1], kept as they are.
  const auto unit = read("0 0 0 0.25 0.5 1\n1 0 0 0 0.125 0.75\n");
  ASSERT_TRUE(unit.cloud.has_colors());
  EXPECT_EQ(unit.cloud.colors[0], Vec3f(0.25f, 0.5f, 1.0f));
  EXPECT_EQ(unit.cloud.colors[1], Vec3f(0.0f, 0.125f, 0.75f));
  // One value above 1 makes the whole file 8-bit, including its 0 and 1 values.
  const auto bytes = read("0 0 0 1 0 1\n1 0 0 2 255 0\n");
  EXPECT_EQ(bytes.cloud.colors[0], Vec3f(1.0f / 255, 0, 1.0f / 255));
  EXPECT_EQ(bytes.cloud.colors[1], Vec3f(2.0f / 255, 1.0f, 0));
}

TEST(Xyz, SixColumnsOfUnitVectorsAreNormals) {
  const auto r = read("0 0 0 0 0 1\n1 0 0 -0.6 0.8 0\n2 0 0 0 0 0\n");
  ASSERT_TRUE(r.cloud.has_normals());
  EXPECT_FALSE(r.cloud.has_colors());
  EXPECT_EQ(r.cloud.normals[0], Vec3f(0, 0, 1));
  EXPECT_EQ(r.cloud.normals[1], Vec3f(-0.6f, 0.8f, 0));
  EXPECT_EQ(r.cloud.normals[2], Vec3f(0, 0, 0));  // an unknown normal stays zero
}

TEST(Xyz, NineColumnsInEitherOrder) {
  const auto normals_first = read("0 0 0 0 1 0 255 128 0\n1 0 0 1 0 0 0 0 255\n");
  ASSERT_TRUE(normals_first.cloud.has_normals() && normals_first.cloud.has_colors());
  EXPECT_EQ(normals_first.cloud.normals[0], Vec3f(0, 1, 0));
  EXPECT_EQ(normals_first.cloud.colors[0], Vec3f(1.0f, 128.0f / 255, 0));
  EXPECT_EQ(normals_first.cloud.colors[1], Vec3f(0, 0, 1.0f));

  const auto colour_first = read("0 0 0 255 128 0 0 1 0\n1 0 0 0 0 255 1 0 0\n");
  EXPECT_EQ(colour_first.cloud.normals, normals_first.cloud.normals);
  EXPECT_EQ(colour_first.cloud.colors, normals_first.cloud.colors);
}

TEST(Xyz, IntensityAndLeicaPtsWithCountLine) {
  const auto four = read("1 2 3 0.5\n4 5 6 -2\n");
  ASSERT_EQ(four.cloud.fields.size(), 1u);
  EXPECT_EQ(four.cloud.fields[0].name, "intensity");
  EXPECT_EQ(four.cloud.fields[0].values, (std::vector<double>{0.5, -2.0}));

  const auto pts =
      read_xyz_from_memory(bytes_of("2\n1 2 3 -1200 10 20 30\n4 5 6 300 0 0 255\n"), "scan.pts");
  ASSERT_EQ(pts.cloud.size(), 2u);
  EXPECT_EQ(pts.cloud.fields[0].values, (std::vector<double>{-1200.0, 300.0}));
  EXPECT_EQ(pts.cloud.colors[1], Vec3f(0, 0, 1.0f));
}

TEST(Xyz, NonFinitePointsAreDroppedAndSourceIndicesKept) {
  const auto r = read("0 0 0\nnan nan nan\n1 1 1\ninf 0 0\n2 2 2\n");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 2u);
  EXPECT_EQ(r.cloud.source_index_of(0), 0);
  EXPECT_EQ(r.cloud.source_index_of(1), 2);
  EXPECT_EQ(r.cloud.source_index_of(2), 4);
  ReadOptions strict;
  strict.nonfinite_is_error = true;
  expect_error("0 0 0\nnan nan nan\n", {}, strict);
}

TEST(Xyz, RoundTripOfAColouredSphereThroughAFile) {
  PointCloud sphere = test::sample_sphere(300, 2.5f, Vec3f(1, -2, 3));
  std::string text = "# sphere\n";
  for (std::size_t i = 0; i < sphere.size(); ++i) {
    const Vec3f& p = sphere.positions[i];
    const Vec3f& n = sphere.normals[i];
    text += shortest(p.x()) + "," + shortest(p.y()) + "," + shortest(p.z()) + "," +
            shortest(n.x()) + "," + shortest(n.y()) + "," + shortest(n.z()) + "," +
            std::to_string(i % 256) + "," + std::to_string((7 * i) % 256) + ",200\n";
  }
  const auto path = test::temp_dir("xyz") / "sphere.csv";
  std::ofstream(path, std::ios::binary) << text;
  const auto r = read_xyz(path);
  ASSERT_EQ(r.cloud.size(), sphere.size());
  EXPECT_EQ(r.cloud.positions, sphere.positions);
  EXPECT_EQ(r.cloud.normals, sphere.normals);
  for (std::size_t i = 0; i < sphere.size(); ++i)
    EXPECT_EQ(r.cloud.colors[i],
              Vec3f(float(i % 256) / 255.0f, float((7 * i) % 256) / 255.0f, 200.0f / 255.0f));
}

TEST(Xyz, InconsistentColumnCountNamesTheLine) {
  expect_error("1 2 3\n4 5 6\n\n7 8 9 1\n", {"line 4", "4 columns", "line 1 has 3"});
}

TEST(Xyz, BadNumberNamesTheLineAndToken) {
  expect_error("1 2 3\n4 5 six\n", {"line 2", "'six'", "z"});
  expect_error("1 2 3\n4 5 0x10\n", {"line 2", "'0x10'"});
  expect_error("1 2 3\n4 5 1e999\n", {"line 2", "out of range"});
}

TEST(Xyz, MalformedLayouts) {
  expect_error("1,,2,3\n", {"line 1", "empty field"});
  expect_error("1,2,3,\n", {"line 1", "empty field"});
  expect_error("1 2 3 4 5\n", {"line 1", "5 columns"});
  expect_error("1 2\n", {"line 1", "2 columns"});
  expect_error("0 0 0 -1 300 2\n0 0 0 0 0 1\n", {"line 1", "neither a unit normal nor a colour"});
  expect_error("0 0 0 1 2 3 4 5 6\n", {"line 1", "neither columns 4-6 nor columns 7-9"});
  expect_error("# only a comment\n\n", {"no points"});
  expect_error("1 2 3\n\x01\x02\x03\n", {"line 2"});
}

TEST(Xyz, MaxPointsIsRespected) {
  ReadOptions options;
  options.max_points = 2;
  EXPECT_EQ(read("1 2 3\n4 5 6\n", options).cloud.size(), 2u);
  expect_error("1 2 3\n4 5 6\n7 8 9\n", {"max_points = 2"}, options);
}

TEST(Xyz, MissingDirectoryAndEmptyFiles) {
  const auto dir = test::temp_dir("xyz-files");
  auto message = [](const std::filesystem::path& path) {
    try {
      read_xyz(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir / "absent.xyz").find("absent.xyz: no such file"), std::string::npos);
  EXPECT_NE(message(dir).find("is a directory"), std::string::npos);
  std::ofstream(dir / "empty.xyz").close();
  EXPECT_NE(message(dir / "empty.xyz").find("empty.xyz: empty file"), std::string::npos);
}

TEST(Xyz, RealColouredScanRoundTrip) {
  SCANMEND_REQUIRE_DATA(path, "chameleon_rgb.ply");
  const PointCloud scan = read_point_cloud(path).cloud;
  ASSERT_TRUE(scan.has_colors() && scan.has_normals());
  std::string text;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      text += shortest(scan.positions[i][k]) + " ";
    for (int k = 0; k < 3; ++k)
      text += shortest(scan.normals[i][k]) + " ";
    for (int k = 0; k < 3; ++k)
      text += std::to_string(std::lround(scan.colors[i][k] * 255.0f)) + (k < 2 ? " " : "\n");
  }
  const auto r = read(text);
  ASSERT_EQ(r.cloud.size(), scan.size());
  EXPECT_EQ(r.cloud.positions, scan.positions);
  EXPECT_EQ(r.cloud.normals, scan.normals);
  for (std::size_t i = 0; i < scan.size(); ++i)
    ASSERT_LE((r.cloud.colors[i] - scan.colors[i]).cwiseAbs().maxCoeff(), 1e-6f) << i;
}

}  // namespace
}  // namespace scanmend
