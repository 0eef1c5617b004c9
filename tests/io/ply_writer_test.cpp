// PLY writing: header layout, every field type, and write → read round trips in every encoding.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/io/ply.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

std::string header_of(const std::vector<std::uint8_t>& bytes) {
  const std::string text(bytes.begin(), bytes.end());
  return text.substr(0, text.find("end_header\n") + 11);
}

/// A cloud with every attribute: normals, colours on the uchar grid, alpha, a field of each type
/// holding its extreme values, and triangles.
PointCloud full_cloud() {
  PointCloud c = test::sample_sphere(200, 2.0f, Vec3f(1, -2, 3));
  const std::size_t n = c.size();
  c.colors.resize(n);
  c.alpha.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.colors[i] = Vec3f(float(i % 256), float((3 * i) % 256), float((7 * i + 1) % 256)) / 255.f;
    c.alpha[i] = float((11 * i) % 256) / 255.f;
  }
  const std::pair<ScalarType, std::pair<double, double>> types[] = {
      {ScalarType::Int8, {-128, 127}},
      {ScalarType::UInt8, {0, 255}},
      {ScalarType::Int16, {-32768, 32767}},
      {ScalarType::UInt16, {0, 65535}},
      {ScalarType::Int32, {-2147483648.0, 2147483647.0}},
      {ScalarType::UInt32, {0, 4294967295.0}},
      {ScalarType::Float32, {-1.5f, 3.0e38f}},
      {ScalarType::Float64, {-1e300, 1.0 / 3.0}},
  };
  for (const auto& [type, range] : types) {
    ScalarField& f = c.add_field(std::string("f_") + scalar_name(type), type);
    for (std::size_t i = 0; i < n; ++i)
      f.values[i] = i % 3 == 0 ? range.first : i % 3 == 1 ? range.second : double(i % 100);
  }
  for (Index i = 0; i + 2 < n; i += 3)
    c.triangles.push_back({i, i + 1, i + 2});
  return c;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.positions[i], b.positions[i]) << i;
    EXPECT_EQ(a.normals[i], b.normals[i]) << i;
    EXPECT_EQ(a.colors[i], b.colors[i]) << i;
    EXPECT_EQ(a.alpha[i], b.alpha[i]) << i;
  }
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t k = 0; k < a.fields.size(); ++k) {
    EXPECT_EQ(a.fields[k].name, b.fields[k].name);
    EXPECT_EQ(a.fields[k].type, b.fields[k].type);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double expected = a.fields[k].type == ScalarType::Float32
                                  ? double(float(a.fields[k].values[i]))
                                  : a.fields[k].values[i];
      EXPECT_EQ(expected, b.fields[k].values[i]) << a.fields[k].name << " " << i;
    }
  }
  EXPECT_EQ(a.triangles, b.triangles);
}

class PlyWriteFormats : public ::testing::TestWithParam<PlyFormat> {};
INSTANTIATE_TEST_SUITE_P(AllEncodings, PlyWriteFormats,
                         ::testing::Values(PlyFormat::BinaryLittleEndian, PlyFormat::Ascii,
                                           PlyFormat::BinaryBigEndian));

TEST_P(PlyWriteFormats, RoundTripKeepsEveryAttributeExactly) {
  const PointCloud c = full_cloud();
  PlyWriteOptions options;
  options.format = GetParam();
  options.write_faces = true;
  options.comments = {"written by a test", "two\nlines"};
  const std::vector<std::uint8_t> bytes = encode_ply(c, options);
  const ReadResult r = read_ply_from_memory(bytes, "roundtrip.ply");
  expect_same(c, r.cloud);
  EXPECT_EQ(r.diagnostics.comments, (std::vector<std::string>{"written by a test", "two lines"}));
  EXPECT_TRUE(r.diagnostics.warnings.empty());
}

TEST_P(PlyWriteFormats, WritePlyWritesTheFileAtomically) {
  const auto dir = test::temp_dir("ply_writer");
  const auto path = dir / "out.ply";
  const PointCloud c = full_cloud();
  PlyWriteOptions options;
  options.format = GetParam();
  options.write_faces = true;
  write_ply(path, c, options);
  expect_same(c, read_ply(path).cloud);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);  // no temporary file left behind
}

TEST(PlyWriter, DefaultHeaderIsBinaryLittleEndianWithFloatAndUcharProperties) {
  PointCloud c = test::sample_sphere(10);
  c.colors.assign(c.size(), Vec3f(1, 0.5f, 0));
  c.add_field("hole_id", ScalarType::Int32, -1);
  c.triangles.push_back({0, 1, 2});
  const std::string header = header_of(encode_ply(c));
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\nelement vertex 10\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property int hole_id\nend_header\n");
  PlyWriteOptions options;
  options.write_faces = true;
  options.write_normals = false;
  options.write_colors = false;
  options.write_fields = false;
  options.format = PlyFormat::Ascii;
  EXPECT_EQ(header_of(encode_ply(c, options)),
            "ply\nformat ascii 1.0\nelement vertex 10\n"
            "property float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
}

TEST(PlyWriter, BinaryBodySizeMatchesTheHeader) {
  PointCloud c = test::sample_sphere(100);
  c.colors.assign(c.size(), Vec3f(0.2f, 0.4f, 0.6f));
  c.alpha.assign(c.size(), 1.f);
  c.add_field("hole_id", ScalarType::Int32, 5);
  c.add_field("weight", ScalarType::Float64, 0.5);
  const auto bytes = encode_ply(c);
  EXPECT_EQ(bytes.size(), header_of(bytes).size() + 100 * (12 + 12 + 4 + 4 + 8));
}

TEST(PlyWriter, IntegerFieldsAreRoundedAndClampedAndColoursQuantised) {
  PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  c.colors = {{-0.5f, 2.f, std::nanf("")}, {0.5f, 0.2f, 1.f}, {0, 0, 0}, {1, 1, 1}};
  ScalarField& f = c.add_field("label", ScalarType::UInt8);
  f.values = {-3.0, 300.0, 2.6, std::numeric_limits<double>::quiet_NaN()};
  const ReadResult r = read_ply_from_memory(encode_ply(c), "q.ply");
  EXPECT_EQ(r.cloud.fields[0].values, (std::vector<double>{0, 255, 3, 0}));
  EXPECT_EQ(r.cloud.colors[0], Vec3f(0, 1, 0));
  EXPECT_EQ(r.cloud.colors[1], Vec3f(128 / 255.f, 51 / 255.f, 1));
}

TEST(PlyWriter, BadFieldNamesArePreconditionErrors) {
  PointCloud c = test::sample_sphere(4);
  c.add_field("has space", ScalarType::Float32);
  EXPECT_THROW(encode_ply(c), PreconditionError);
  PointCloud d = test::sample_sphere(4);
  d.add_field("nx", ScalarType::Float32);  // would repeat the normal's property
  EXPECT_THROW(encode_ply(d), PreconditionError);
  PlyWriteOptions no_normals;
  no_normals.write_normals = false;
  EXPECT_NO_THROW(encode_ply(d, no_normals));
}

TEST(PlyWriter, UnwritableDestinationIsProcessingError) {
  const auto dir = test::temp_dir("ply_writer_bad");
  EXPECT_THROW(write_ply(dir / "missing_folder" / "out.ply", test::sample_sphere(4)),
               ProcessingError);
}

TEST(PlyWriter, RealScanRoundTrip) {
  SCANMEND_REQUIRE_DATA(path, "room_fragment_rgb.ply");
  const ReadResult a = read_ply(path);
  PlyWriteOptions options;
  options.write_faces = true;
  const ReadResult b = read_ply_from_memory(encode_ply(a.cloud, options), "copy.ply");
  EXPECT_EQ(a.cloud.positions, b.cloud.positions);
  EXPECT_EQ(a.cloud.normals, b.cloud.normals);
  EXPECT_EQ(a.cloud.colors, b.cloud.colors);
  EXPECT_EQ(a.cloud.triangles, b.cloud.triangles);
}

}  // namespace
}  // namespace scanmend
