#include "scanmend/io/off.h"

#include <gtest/gtest.h>

#include <charconv>
#include <fstream>
#include <limits>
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
  return read_off_from_memory(bytes_of(text), "mesh.off", options);
}

void expect_error(const std::string& text, std::initializer_list<const char*> parts,
                  const ReadOptions& options = {}) {
  test::expect_input_error([&] { read(text, options); }, "mesh.off", parts, text);
}

const char* kCube =
    "OFF\n"
    "# unit cube\n"
    "8 6 12\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";

TEST(Off, CubeQuadsAreFanTriangulated) {
  const auto r = read(kCube);
  EXPECT_EQ(r.diagnostics.format, "off");
  EXPECT_EQ(r.diagnostics.declared_points, 8u);
  ASSERT_EQ(r.cloud.size(), 8u);
  EXPECT_EQ(r.cloud.positions[6], Vec3f(1, 1, 1));
  ASSERT_EQ(r.cloud.triangles.size(), 12u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 3, 2}));
  EXPECT_EQ(r.cloud.triangles[1], (std::array<Index, 3>{0, 2, 1}));
  EXPECT_EQ(r.cloud.triangles[11], (std::array<Index, 3>{3, 4, 7}));
  ASSERT_EQ(r.diagnostics.comments.size(), 1u);
  EXPECT_EQ(r.diagnostics.comments[0], "unit cube");
  r.cloud.validate();

  ReadOptions no_faces;
  no_faces.read_faces = false;
  const auto points = read(kCube, no_faces);
  EXPECT_EQ(points.cloud.size(), 8u);
  EXPECT_TRUE(points.cloud.triangles.empty());
}

TEST(Off, CountsOnTheHeaderLineAndCrlf) {
  const auto r = read("OFF 3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.triangles.size(), 1u);
}

TEST(Off, ColouredVerticesWithAlphaIn8BitAndFloat) {
  const auto bytes = read(
      "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 128\n0 1 0 0 0 255 0\n"
      "3 0 1 2 10 20 30\n");
  EXPECT_EQ(bytes.diagnostics.format, "coff");
  ASSERT_TRUE(bytes.cloud.has_colors() && bytes.cloud.has_alpha());
  EXPECT_EQ(bytes.cloud.colors[0], Vec3f(1, 0, 0));
  EXPECT_EQ(bytes.cloud.colors[2], Vec3f(0, 0, 1));
  EXPECT_EQ(bytes.cloud.alpha, (std::vector<float>{1.0f, 128.0f / 255.0f, 0.0f}));
  EXPECT_EQ(bytes.cloud.triangles.size(), 1u);

  const auto unit = read("COFF\n2 0 0\n0 0 0 0.5 0.25 1\n1 0 0 0 0 0\n");
  EXPECT_FALSE(unit.cloud.has_alpha());
  EXPECT_EQ(unit.cloud.colors[0], Vec3f(0.5f, 0.25f, 1.0f));
}

TEST(Off, NormalsAndNormalsWithColour) {
  const auto n = read("NOFF\n2 0 0\n0 0 0 0 0 1\n1 0 0 0 1 0\n");
  EXPECT_EQ(n.diagnostics.format, "noff");
  ASSERT_TRUE(n.cloud.has_normals());
  EXPECT_EQ(n.cloud.normals[1], Vec3f(0, 1, 0));

  const auto cn = read("CNOFF\n2 0 0\n0 0 0 0 0 1 255 255 255\n1 0 0 0 1 0 0 0 0\n");
  ASSERT_TRUE(cn.cloud.has_normals() && cn.cloud.has_colors());
  EXPECT_EQ(cn.cloud.colors[0], Vec3f(1, 1, 1));
  EXPECT_EQ(cn.cloud.normals[0], Vec3f(0, 0, 1));

  const auto st = read("STOFF\n1 0 0\n1 2 3 0.5 0.5\n");
  EXPECT_EQ(st.cloud.positions[0], Vec3f(1, 2, 3));
}

TEST(Off, RoundTripOfATorusThroughAFile) {
  const PointCloud torus = test::sample_torus(24, 12, 2.0f, 0.5f);
  auto shortest = [](float v) {
    char b[32];
    return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
  };
  std::string text =
      "NOFF\n" + std::to_string(torus.size()) + " " + std::to_string(24 * 12) + " 0\n";
  for (std::size_t i = 0; i < torus.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      text += shortest(torus.positions[i][k]) + " ";
    for (int k = 0; k < 3; ++k)
      text += shortest(torus.normals[i][k]) + (k < 2 ? " " : "\n");
  }
  // Grid quads (u, v) -> (u+1, v) -> (u+1, v+1) -> (u, v+1), wrapping around.
  for (int u = 0; u < 24; ++u)
    for (int v = 0; v < 12; ++v) {
      auto id = [](int a, int b) { return std::to_string(((a + 24) % 24) * 12 + (b + 12) % 12); };
      text +=
          "4 " + id(u, v) + " " + id(u + 1, v) + " " + id(u + 1, v + 1) + " " + id(u, v + 1) + "\n";
    }
  const auto path = test::temp_dir("off") / "torus.off";
  std::ofstream(path, std::ios::binary) << text;
  const auto r = read_off(path);
  EXPECT_EQ(r.cloud.positions, torus.positions);
  EXPECT_EQ(r.cloud.normals, torus.normals);
  EXPECT_EQ(r.cloud.triangles.size(), 2u * 24 * 12);
  r.cloud.validate();
}

TEST(Off, MalformedFiles) {
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", {"line 6", "index 3 out of range"});
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", {"line 6", "face with 2 vertices"});
  expect_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", {"line 6", "declares 4"});
  expect_error("OFF\n3 0 0\n0 0 0\n1 0 0\n", {"line 2", "3 vertices but only 12 bytes remain"});
  expect_error("OFF\n3 0 0\n0 0 0\n1 0 0\n# padding beyond the minimum size\n",
               {"ends after 2 of 3 vertices"});
  expect_error("OFF\n3 0 0\n0 0 0\n1 0\n0 1 0\n# padding\n", {"line 4", "2 values, expected 3"});
  expect_error("OFF\n3 0 0\n0 0 0\n1 0 zero\n0 1 0\n", {"line 4", "'zero'"});
  expect_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", {"ends after 1 of 2 faces"});
  expect_error("OFF\n99999999999 1 0\n0 0 0\n", {"line 2", "max_points"});
  ReadOptions unlimited;
  unlimited.max_points = std::numeric_limits<std::uint64_t>::max();
  expect_error("OFF\n999999999 1 0\n0 0 0\n", {"line 2", "bytes remain"}, unlimited);
  expect_error("OFF\n4294967296 1 0\n0 0 0\n", {"line 2", "32-bit index"}, unlimited);
  expect_error("OFF\n1 18446744073709551615 0\n0 0 0\n",
               {"ends after 0 of 18446744073709551615 faces"});
  expect_error("OFF\n1 99999999999999999999 0\n", {"line 2", "out of range"});
  expect_error("OFF\n-1 0 0\n", {"line 2"});
  expect_error("OFF\n3\n", {"line 2", "#vertices #faces"});
  expect_error("4OFF\n1 0 0\n0 0 0 0\n", {"line 1", "unsupported OFF variant"});
  expect_error("OFF BINARY\n", {"binary OFF"});
  expect_error("OFX\n1 0 0\n0 0 0\n", {"not an OFF file"});
  expect_error("COFF\n1 0 0\n0 0 0 300 0 0\n", {"line 3", "outside 0..255"});
  expect_error("OFF\n", {"vertex and face counts"});
}

TEST(Off, MaxPointsIsCheckedAgainstTheDeclaredCount) {
  ReadOptions options;
  options.max_points = 7;
  expect_error(kCube, {"8 vertices", "max_points = 7"}, options);
}

TEST(Off, RealMeshRoundTrip) {
  SCANMEND_REQUIRE_DATA(path, "bunny_closed.ply");
  const PointCloud mesh = read_point_cloud(path).cloud;
  ASSERT_FALSE(mesh.triangles.empty());
  auto shortest = [](float v) {
    char b[32];
    return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
  };
  std::string text =
      "OFF\n" + std::to_string(mesh.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n";
  for (const Vec3f& p : mesh.positions)
    text += shortest(p.x()) + " " + shortest(p.y()) + " " + shortest(p.z()) + "\n";
  for (const auto& t : mesh.triangles)
    text += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
            "\n";
  const auto r = read(text);
  EXPECT_EQ(r.cloud.positions, mesh.positions);
  EXPECT_EQ(r.cloud.triangles, mesh.triangles);
}

}  // namespace
}  // namespace scanmend
