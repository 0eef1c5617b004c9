#include "scanmend/io/obj.h"

#include <gtest/gtest.h>

#include <charconv>
#include <fstream>
#include <string>

#include "scanmend/core/error.h"
#include "scanmend/io/read_point_cloud.h"
#include "support/data_path.h"
#include "support/reader_testing.h"

namespace scanmend {
namespace {

using test::bytes_of;

ReadResult read(const std::string& text, const ReadOptions& options = {}) {
  return read_obj_from_memory(bytes_of(text), "mesh.obj", options);
}

void expect_error(const std::string& text, std::initializer_list<const char*> parts,
                  const ReadOptions& options = {}) {
  test::expect_input_error([&] { read(text, options); }, "mesh.obj", parts, text);
}

using Tri = std::array<Index, 3>;

TEST(Obj, VerticesAndEveryFaceCornerForm) {
  const auto r = read(
      "# exported\nmtllib a.mtl\no thing\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1 1.0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\n"
      "g group\nusemtl m\ns off\n"
      "f 1 2 3\n"
      "f 1/1 3/3 4/2\n"
      "f 1//1 2//1 5//1\n"
      "f 2/2/1 3/3/1 5/1/1\n"
      "f -5 -3 -2\n"
      "f 1 2 3 4 5\n"
      "vn 0 0 1\n"
      "l 1 2\np 3\n");
  EXPECT_EQ(r.diagnostics.format, "obj");
  ASSERT_EQ(r.cloud.size(), 5u);
  EXPECT_EQ(r.cloud.positions[4], Vec3f(0, 0, 1));
  ASSERT_EQ(r.cloud.triangles.size(), 8u);
  EXPECT_EQ(r.cloud.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r.cloud.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(r.cloud.triangles[2], (Tri{0, 1, 4}));
  EXPECT_EQ(r.cloud.triangles[3], (Tri{1, 2, 4}));
  EXPECT_EQ(r.cloud.triangles[4], (Tri{0, 2, 3}));  // -5 -3 -2 with 5 vertices
  EXPECT_EQ(r.cloud.triangles[5], (Tri{0, 1, 2}));  // pentagon fan
  EXPECT_EQ(r.cloud.triangles[7], (Tri{0, 3, 4}));
  EXPECT_EQ(r.diagnostics.comments, std::vector<std::string>{"exported"});
  // One vn shared by a few vertices only: no one-to-one mapping, so no normals.
  EXPECT_FALSE(r.cloud.has_normals());
  EXPECT_EQ(r.diagnostics.warnings.size(), 1u);
}

TEST(Obj, NegativeIndicesAreRelativeToTheVerticesSoFar) {
  const auto r = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -3 -2 -1\n");
  ASSERT_EQ(r.cloud.triangles.size(), 2u);
  EXPECT_EQ(r.cloud.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r.cloud.triangles[1], (Tri{1, 2, 3}));
}

TEST(Obj, VertexColoursIn01And8Bit) {
  const auto unit = read("v 0 0 0 1 0.5 0\nv 1 0 0 0 0 0.25\n");
  ASSERT_TRUE(unit.cloud.has_colors());
  EXPECT_EQ(unit.cloud.colors[0], Vec3f(1, 0.5f, 0));
  EXPECT_EQ(unit.cloud.colors[1], Vec3f(0, 0, 0.25f));
  const auto bytes = read("v 0 0 0 255 0 51\nv 1 0 0 0 0 0\n");
  EXPECT_EQ(bytes.cloud.colors[0], Vec3f(1, 0, 0.2f));
}

TEST(Obj, NormalsWhenTheMappingIsUnambiguous) {
  // Faces give every vertex one normal (vn order differs from v order).
  const auto faces = read(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 1 0\nvn 1 0 0\nvn 0 0 1\n"
      "f 1//3 2//2 3//1\n");
  ASSERT_TRUE(faces.cloud.has_normals());
  EXPECT_EQ(faces.cloud.normals[0], Vec3f(0, 0, 1));
  EXPECT_EQ(faces.cloud.normals[1], Vec3f(1, 0, 0));
  EXPECT_EQ(faces.cloud.normals[2], Vec3f(0, 1, 0));
  EXPECT_TRUE(faces.diagnostics.warnings.empty());

  // A point cloud: one vn per v, no faces.
  const auto points = read("vn 0 0 1\nv 0 0 0\nvn 0 1 0\nv 1 0 0\n");
  ASSERT_TRUE(points.cloud.has_normals());
  EXPECT_EQ(points.cloud.normals[1], Vec3f(0, 1, 0));

  // Vertex 1 has two different normals: ambiguous, dropped with a warning.
  const auto split = read(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 0 0 -1\n"
      "f 1//1 2//1 3//1\nf 1//2 3//2 4//2\n");
  EXPECT_FALSE(split.cloud.has_normals());
  ASSERT_EQ(split.diagnostics.warnings.size(), 1u);
  EXPECT_NE(split.diagnostics.warnings[0].find("mesh.obj"), std::string::npos);
}

TEST(Obj, ReadFromAFileWithCrlf) {
  const auto path = test::temp_dir("obj") / "tri.obj";
  std::ofstream(path, std::ios::binary) << "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n";
  const auto r = read_obj(path);
  EXPECT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.triangles.size(), 1u);
}

TEST(Obj, MalformedFiles) {
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", {"line 4", "vertex index 0"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", {"line 4", "vertex index 4 out of range"});
  expect_error("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n", {"line 3", "relative vertex index -3"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", {"line 4", "face with 2 corners"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", {"line 4", "more than 3 parts"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1// 2 3\n", {"line 4", "empty normal index"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//5 2 3\nvn 0 0 1\n", {"line 4", "normal index 5"});
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", {"line 4", "'x'"});
  expect_error("v 0 0\n", {"line 1", "2 values"});
  expect_error("v 0 0 0\nv 1 zero 0\n", {"line 2", "'zero'", "y"});
  expect_error("v 0 0 0 1 1 1\nv 1 0 0\n", {"line 2", "without a colour", "line 1"});
  expect_error("v 0 0 0 -1 0 0\n", {"line 1", "outside 0..255"});
  expect_error("vn 0 0 1\n# nothing else\n", {"no vertices"});
  expect_error("vn 0 0\nv 0 0 0\n", {"line 1", "vn needs 3"});
}

TEST(Obj, MaxPointsIsRespected) {
  ReadOptions options;
  options.max_points = 1;
  expect_error("v 0 0 0\nv 1 0 0\n", {"max_points = 1"}, options);
}

TEST(Obj, RealMeshRoundTripWithNegativeIndices) {
  SCANMEND_REQUIRE_DATA(path, "rocker_arm.ply");
  const PointCloud mesh = read_point_cloud(path).cloud;
  ASSERT_FALSE(mesh.triangles.empty());
  auto shortest = [](float v) {
    char b[32];
    return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
  };
  // All vertices first, then faces with negative (relative) indices: -n is the first vertex.
  std::string text = "# rocker arm\n";
  for (const Vec3f& p : mesh.positions)
    text += "v " + shortest(p.x()) + " " + shortest(p.y()) + " " + shortest(p.z()) + "\n";
  const auto n = static_cast<std::int64_t>(mesh.size());
  for (const auto& t : mesh.triangles)
    text += "f " + std::to_string(std::int64_t(t[0]) - n) + " " +
            std::to_string(std::int64_t(t[1]) + 1) + "/1 " +
            std::to_string(std::int64_t(t[2]) - n) + "//1\n";
  text += "vt 0 0\nvn 0 0 1\n";
  const auto r = read(text);
  EXPECT_EQ(r.cloud.positions, mesh.positions);
  EXPECT_EQ(r.cloud.triangles, mesh.triangles);
}

}  // namespace
}  // namespace scanmend
