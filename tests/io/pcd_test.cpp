#include "scanmend/io/pcd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "scanmend/core/error.h"
#include "scanmend/io/read_point_cloud.h"
#include "support/data_path.h"
#include "support/fixtures.h"
#include "support/reader_testing.h"

namespace scanmend {
namespace {

using Bytes = std::vector<std::uint8_t>;
using test::bytes_of;

struct Field {
  std::string name;
  char type;
  int size;
  int count = 1;
};

std::string header(const std::vector<Field>& fields, std::size_t width, std::size_t height,
                   const std::string& data) {
  std::string names, sizes, types, counts;
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on " " + std::string&&.
  for (const Field& f : fields) {
    names.append(" ").append(f.name);
    sizes.append(" ").append(std::to_string(f.size));
    types.append(" ").push_back(f.type);
    counts.append(" ").append(std::to_string(f.count));
  }
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS" + names + "\nSIZE" +
         sizes + "\nTYPE" + types + "\nCOUNT" + counts + "\nWIDTH " + std::to_string(width) +
         "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(width * height) + "\nDATA " + data + "\n";
}

template <class T>
void put(Bytes& out, T value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

std::uint32_t pack(std::uint32_t r, std::uint32_t g, std::uint32_t b, std::uint32_t a = 0) {
  return (a << 24) | (r << 16) | (g << 8) | b;
}

// A cloud stored both row-wise (binary) and column-wise (binary_compressed): every field of
// `fields` is filled by value(point, field, element) in its type.
struct Table {
  std::vector<Field> fields;
  std::size_t points;
  std::function<double(std::size_t, std::size_t, int)> value;

  void put_value(Bytes& out, std::size_t p, std::size_t f, int e) const {
    const Field& field = fields[f];
    const double v = value(p, f, e);
    if (field.type == 'F' && field.size == 4) put(out, static_cast<float>(v));
    if (field.type == 'F' && field.size == 8) put(out, v);
    if (field.type == 'U' && field.size == 1) put(out, static_cast<std::uint8_t>(v));
    if (field.type == 'U' && field.size == 4) put(out, static_cast<std::uint32_t>(v));
    if (field.type == 'I' && field.size == 2) put(out, static_cast<std::int16_t>(v));
    if (field.type == 'I' && field.size == 8) put(out, static_cast<std::int64_t>(v));
  }
  Bytes rows() const {
    Bytes out;
    for (std::size_t p = 0; p < points; ++p)
      for (std::size_t f = 0; f < fields.size(); ++f)
        for (int e = 0; e < fields[f].count; ++e)
          put_value(out, p, f, e);
    return out;
  }
  Bytes columns() const {
    Bytes out;
    for (std::size_t f = 0; f < fields.size(); ++f)
      for (std::size_t p = 0; p < points; ++p)
        for (int e = 0; e < fields[f].count; ++e)
          put_value(out, p, f, e);
    return out;
  }
};

Bytes concat(const std::string& head, const Bytes& body) {
  Bytes out(head.begin(), head.end());
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

Bytes compressed_file(const std::string& head, const Bytes& columns, std::size_t* refs = nullptr) {
  std::size_t references = 0;
  const Bytes packed = test::lzf_compress(columns, &references);
  if (refs) *refs = references;
  Bytes body;
  put(body, static_cast<std::uint32_t>(packed.size()));
  put(body, static_cast<std::uint32_t>(columns.size()));
  body.insert(body.end(), packed.begin(), packed.end());
  return concat(head, body);
}

ReadResult read(std::span<const std::uint8_t> bytes, const ReadOptions& options = {}) {
  return read_pcd_from_memory(bytes, "scan.pcd", options);
}

void expect_error(std::span<const std::uint8_t> bytes, std::initializer_list<const char*> parts,
                  const ReadOptions& options = {}) {
  test::expect_input_error([&] { read(bytes, options); }, "scan.pcd", parts);
}
void expect_error(const std::string& text, std::initializer_list<const char*> parts,
                  const ReadOptions& options = {}) {
  expect_error(bytes_of(text), parts, options);
}

float float_bits(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

TEST(Pcd, AsciiWithPackedRgbNormalsAndIntensity) {
  // PCL prints packed colours as their integer bit pattern; older writers print the float.
  char float_text[64];
  std::snprintf(float_text, sizeof float_text, "%.9g", float_bits(pack(10, 20, 30)));
  const std::string text = header({{"x", 'F', 4},
                                   {"y", 'F', 4},
                                   {"z", 'F', 4},
                                   {"rgb", 'F', 4},
                                   {"normal_x", 'F', 4},
                                   {"normal_y", 'F', 4},
                                   {"normal_z", 'F', 4},
                                   {"intensity", 'F', 4}},
                                  3, 1, "ascii") +
                           "1 2 3 " + std::to_string(pack(255, 0, 128)) + " 0 0 1 0.5\r\n" +
                           "4 5 6 " + float_text + " 0 1 0 7\n\n-1 -2 -3e2 0 1 0 0 -1\n";
  const auto r = read(bytes_of(text));
  EXPECT_EQ(r.diagnostics.format, "pcd ascii");
  EXPECT_EQ(r.diagnostics.declared_points, 3u);
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.positions[2], Vec3f(-1, -2, -300));
  ASSERT_TRUE(r.cloud.has_colors() && r.cloud.has_normals());
  EXPECT_FALSE(r.cloud.has_alpha());
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1, 0, 128.0f / 255.0f));
  EXPECT_EQ(r.cloud.colors[1], Vec3f(10.0f / 255.0f, 20.0f / 255.0f, 30.0f / 255.0f));
  EXPECT_EQ(r.cloud.colors[2], Vec3f(0, 0, 0));
  EXPECT_EQ(r.cloud.normals[1], Vec3f(0, 1, 0));
  ASSERT_EQ(r.cloud.fields.size(), 1u);
  EXPECT_EQ(r.cloud.fields[0].name, "intensity");
  EXPECT_EQ(r.cloud.fields[0].type, ScalarType::Float32);
  EXPECT_EQ(r.cloud.fields[0].values, (std::vector<double>{0.5, 7.0, -1.0}));
  EXPECT_EQ(r.diagnostics.comments.front(), ".PCD v0.7 - Point Cloud Data file format");
}

// x y z as float, packed rgba as uint32, normals, a double, a short, a 3-element histogram, an
// int64 and padding: every way a field can be stored.
Table mixed_table(const PointCloud& source) {
  Table t;
  t.fields = {{"x", 'F', 4},        {"y", 'F', 4},         {"z", 'F', 4},
              {"rgba", 'U', 4},     {"normal_x", 'F', 4},  {"normal_y", 'F', 4},
              {"normal_z", 'F', 4}, {"curvature", 'F', 8}, {"label", 'I', 2},
              {"hist", 'F', 4, 3},  {"_", 'U', 1, 3},      {"stamp", 'I', 8}};
  t.points = source.size();
  t.value = [&source](std::size_t p, std::size_t f, int e) -> double {
    switch (f) {
      case 0:
      case 1:
      case 2:
        return source.positions[p][f];
      case 3:
        return pack(p % 256, (3 * p) % 256, 200, 255 - p % 256);
      case 4:
      case 5:
      case 6:
        return source.normals[p][f - 4];
      case 7:
        return 0.1 * double(p);
      case 8:
        return -int(p % 7);
      case 9:
        return p * 10 + e;
      case 10:
        return 0;
      default:
        return -1'000'000'000'000.0 + double(p);
    }
  };
  return t;
}

void expect_mixed_cloud(const ReadResult& r, const PointCloud& source) {
  const std::size_t n = source.size();
  ASSERT_EQ(r.cloud.size(), n);
  EXPECT_EQ(r.cloud.positions, source.positions);
  EXPECT_EQ(r.cloud.normals, source.normals);
  ASSERT_TRUE(r.cloud.has_colors() && r.cloud.has_alpha());
  for (std::size_t p = 0; p < n; ++p) {
    ASSERT_EQ(r.cloud.colors[p],
              Vec3f(float(p % 256) / 255.0f, float((3 * p) % 256) / 255.0f, 200.0f / 255.0f));
    ASSERT_EQ(r.cloud.alpha[p], float(255 - p % 256) / 255.0f);
  }
  ASSERT_EQ(r.cloud.fields.size(), 6u);  // curvature, label, hist_0..2, stamp; no padding
  const auto* curvature = r.cloud.find_field("curvature");
  const auto* label = r.cloud.find_field("label");
  const auto* hist2 = r.cloud.find_field("hist_2");
  const auto* stamp = r.cloud.find_field("stamp");
  ASSERT_TRUE(curvature && label && hist2 && stamp && r.cloud.find_field("hist_0"));
  EXPECT_EQ(curvature->type, ScalarType::Float64);
  EXPECT_EQ(label->type, ScalarType::Int16);
  EXPECT_EQ(stamp->type, ScalarType::Float64);
  for (std::size_t p = 0; p < n; ++p) {
    ASSERT_EQ(curvature->values[p], 0.1 * double(p));
    ASSERT_EQ(label->values[p], -double(p % 7));
    ASSERT_EQ(hist2->values[p], double(p * 10 + 2));
    ASSERT_EQ(stamp->values[p], -1'000'000'000'000.0 + double(p));
  }
}

TEST(Pcd, BinaryWithEveryKindOfField) {
  const PointCloud source = test::sample_sphere(120);
  const Table t = mixed_table(source);
  const auto file = concat(header(t.fields, t.points, 1, "binary"), t.rows());
  const auto r = read(file);
  EXPECT_EQ(r.diagnostics.format, "pcd binary");
  expect_mixed_cloud(r, source);
}

TEST(Pcd, BinaryCompressedDecompressesToTheSourceCloud) {
  const PointCloud source = test::sample_sphere(400);
  const Table t = mixed_table(source);
  std::size_t references = 0;
  const auto file =
      compressed_file(header(t.fields, t.points, 1, "binary_compressed"), t.columns(), &references);
  EXPECT_GT(references, 10u);  // the decompressor's copy path is exercised
  const auto path = test::temp_dir("pcd") / "mixed.pcd";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
  const auto r = read_pcd(path);
  EXPECT_EQ(r.diagnostics.format, "pcd binary_compressed");
  expect_mixed_cloud(r, source);
  // The same cloud stored row-wise reads identically.
  const auto binary = read(concat(header(t.fields, t.points, 1, "binary"), t.rows()));
  EXPECT_EQ(binary.cloud.positions, r.cloud.positions);
  EXPECT_EQ(binary.cloud.colors, r.cloud.colors);
}

TEST(Pcd, OrganizedCloudWithNanPixels) {
  // 4 x 3 image; pixels on the diagonal are missing (NaN), as a Kinect writes them.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Table t;
  t.fields = {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}, {"rgb", 'F', 4}};
  t.points = 12;
  t.value = [nan](std::size_t p, std::size_t f, int) -> double {
    const std::size_t row = p / 4, column = p % 4;
    if (f == 3) return float_bits(pack(row * 50, column * 50, 7));
    if (row == column) return nan;
    return f == 0 ? double(column) : f == 1 ? double(row) : 1.5;
  };
  // Packed rgb as a float is stored through its bits; put_value converts via double, which
  // keeps every float exactly (these bit patterns are ordinary small floats).
  for (const std::string data : {"binary", "binary_compressed"}) {
    SCOPED_TRACE(data);
    const std::string head = header(t.fields, 4, 3, data);
    const auto file =
        data == "binary" ? concat(head, t.rows()) : compressed_file(head, t.columns());
    const auto r = read(file);
    ASSERT_EQ(r.cloud.size(), 9u);
    EXPECT_EQ(r.diagnostics.declared_points, 12u);
    EXPECT_EQ(r.diagnostics.dropped_nonfinite, 3u);
    const std::vector<std::int64_t> pixels = {1, 2, 3, 4, 6, 7, 8, 9, 11};
    for (Index i = 0; i < 9; ++i) {
      const std::int64_t pixel = r.cloud.source_index_of(i);
      EXPECT_EQ(pixel, pixels[i]);
      EXPECT_EQ(r.cloud.positions[i], Vec3f(float(pixel % 4), float(pixel / 4), 1.5f));
      EXPECT_EQ(r.cloud.colors[i],
                Vec3f(float(pixel / 4 * 50) / 255.0f, float(pixel % 4 * 50) / 255.0f, 7 / 255.0f));
    }
  }
}

TEST(Pcd, AsciiNanPointsAndOlderHeaderWithoutCountAndPoints) {
  const std::string text =
      "VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nDATA ascii\n"
      "1 2 3\nnan nan nan\n4 5 6\n";
  const auto r = read(bytes_of(text));
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 1u);
  EXPECT_EQ(r.cloud.source_index_of(1), 2);
}

const std::string kXyzHeader =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n";

TEST(Pcd, MalformedHeaders) {
  expect_error(kXyzHeader + "POINTS 3\nDATA ascii\n1 2 3\n", {"POINTS 3 is not WIDTH x HEIGHT"});
  expect_error(kXyzHeader + "POINTS 2\nDATA zip\n", {"unknown DATA type 'zip'"});
  expect_error(kXyzHeader + "POINTS 2\n", {"no DATA line"});
  expect_error(kXyzHeader + "COLOR 2\nDATA ascii\n", {"unknown header keyword 'COLOR'"});
  expect_error(kXyzHeader + "WIDTH 2\nDATA ascii\n", {"repeated header keyword WIDTH"});
  expect_error("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", {"no 'z'"});
  expect_error("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n", {"different numbers"});
  expect_error("FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n", {"SIZE 3"});
  expect_error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n", {"TYPE Q"});
  expect_error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nWIDTH 1\nDATA ascii\n",
               {"COUNT 0"});
  expect_error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 2\nWIDTH 1\nDATA ascii\n",
               {"'z' has COUNT > 1"});
  expect_error(
      "FIELDS x y z h\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 5000\nWIDTH 1\nDATA ascii\n",
      {"values per point"});
  expect_error("FIELDS x y z x\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nDATA ascii\n",
               {"listed twice"});
  expect_error(
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\n"
      "DATA binary\n",
      {"overflows"});
  expect_error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH two\nDATA ascii\n",
               {"line 4", "'two'"});
  expect_error(kXyzHeader + "VIEWPOINT 0 0 0 1 0 0\nDATA ascii\n", {"VIEWPOINT needs 7"});
}

TEST(Pcd, CountsTheDataCannotHoldAreRefusedBeforeAllocating) {
  ReadOptions options;
  options.max_points = std::numeric_limits<std::uint64_t>::max();
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\nDATA ";
  expect_error(head + "binary\n0000", {"1000000000000 point records of 12 bytes"}, options);
  expect_error(head + "ascii\n1 2 3\n", {"bytes remain"}, options);
  Bytes compressed(head.begin(), head.end());
  for (char c : std::string("binary_compressed\n"))
    compressed.push_back(std::uint8_t(c));
  put(compressed, std::uint32_t{4});
  put(compressed, std::uint32_t{0xFFFFFFFF});
  expect_error(compressed, {"uncompressed size 4294967295 differs"}, options);
  ReadOptions small;
  small.max_points = 10;
  expect_error(head + "binary\n", {"max_points = 10"}, small);
}

TEST(Pcd, CorruptCompressedData) {
  const std::string head =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA binary_compressed\n";
  Bytes columns(24, 0x40);
  auto with_sizes = [&](std::uint32_t compressed, std::uint32_t uncompressed, const Bytes& body) {
    Bytes out(head.begin(), head.end());
    put(out, compressed);
    put(out, uncompressed);
    out.insert(out.end(), body.begin(), body.end());
    return out;
  };
  // A back-reference before the start of the output.
  expect_error(with_sizes(4, 24, {0, 0x40, (1 << 5) | 1, 0}),
               {"LZF data corrupt", "before the start"});
  // Compressed size beyond the file.
  expect_error(with_sizes(500, 24, {23}), {"compressed size 500", "bytes remain"});
  // Uncompressed size that disagrees with the header.
  expect_error(with_sizes(1, 25, {0}), {"uncompressed size 25 differs"});
  // Too little data for the declared size.
  expect_error(with_sizes(2, 24, {0, 1}), {"decompresses to 1 bytes, expected 24"});
  // A literal run past the declared size.
  Bytes run = {31};
  run.insert(run.end(), 32, 0x40);
  expect_error(with_sizes(33, 24, run), {"past the declared size"});
  // An expansion no LZF stream can reach.
  expect_error(with_sizes(0, 24, {}), {"impossible for LZF data of 0 bytes"});
  // Truncated sizes.
  Bytes cut(head.begin(), head.end());
  cut.push_back(1);
  expect_error(cut, {"truncated data", "compressed size"});
}

TEST(Pcd, MalformedData) {
  // Too short for 2 points of 3 values even at one character each: refused from the header.
  expect_error(kXyzHeader + "POINTS 2\nDATA ascii\n1 2 3\n", {"2 points of 3 values", "6 bytes"});
  // Blank lines (skipped in ascii data) get past that bound to the line checks.
  const std::string blank(8, '\n');
  expect_error(kXyzHeader + "POINTS 2\nDATA ascii\n1 2 3\n" + blank, {"ends after 1 of 2 points"});
  expect_error(kXyzHeader + "POINTS 2\nDATA ascii\n1 2 3\n4 5\n" + blank, {"line 11", "2 values"});
  expect_error(kXyzHeader + "POINTS 2\nDATA ascii\n1 2 3\n4 5 x\n" + blank, {"line 11", "'x'"});
  expect_error(kXyzHeader + "POINTS 2\nDATA binary\n0123456789abcdefghijklm",
               {"2 point records of 12 bytes", "23 bytes remain"});
  expect_error("FIELDS x y z v\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 1\nDATA ascii\n1 2 3 256\n",
               {"'256' out of range for field v (U1)"});
  expect_error("FIELDS x y z v\nSIZE 4 4 4 2\nTYPE F F F I\nWIDTH 1\nDATA ascii\n1 2 3 1.5\n",
               {"'1.5'"});
}

// Files written by Open3D's PCD writer (an independent implementation with its own LZF
// compressor, from liblzf): the three encodings of one real Kinect fragment must read alike.
TEST(Pcd, Open3dFilesOfARealScanAgree) {
  const auto dir = test::assets_dir() / "formats";
  const auto compressed = read_pcd(dir / "kinect_open3d_compressed.pcd");
  const auto binary = read_pcd(dir / "kinect_open3d_binary.pcd");
  const auto ascii = read_pcd(dir / "kinect_open3d_ascii.pcd");
  EXPECT_EQ(compressed.diagnostics.format, "pcd binary_compressed");
  ASSERT_EQ(compressed.diagnostics.declared_points, 600u);
  for (const ReadResult* r : {&binary, &ascii}) {
    ASSERT_EQ(r->cloud.size(), compressed.cloud.size());
    EXPECT_EQ(r->cloud.positions, compressed.cloud.positions);
    EXPECT_EQ(r->cloud.normals, compressed.cloud.normals);
    EXPECT_EQ(r->cloud.colors, compressed.cloud.colors);  // packed rgb, printed as a float
  }
  // Not all one colour: the packed bits were decoded, not zero-filled.
  float spread = 0;
  for (const Vec3f& c : compressed.cloud.colors)
    spread = std::max(spread, (c - compressed.cloud.colors[0]).cwiseAbs().maxCoeff());
  EXPECT_GT(spread, 0.1f);
}

// The same fragment against the PLY it came from (vertices 100000-100599 of the real scan).
TEST(Pcd, Open3dFileMatchesTheRealScanItCameFrom) {
  SCANMEND_REQUIRE_DATA(ply_path, "kinect_tabletop_rgb.ply");
  const auto pcd = read_pcd(test::assets_dir() / "formats" / "kinect_open3d_compressed.pcd");
  const auto ply = read_point_cloud(ply_path);
  ASSERT_EQ(pcd.cloud.size(), 600u);
  for (Index i = 0; i < 600; ++i) {
    // Locate file vertex 100000 + i in the cleaned PLY cloud (source indices increase).
    Index j = std::min<Index>(100000 + i, Index(ply.cloud.size() - 1));
    while (j > 0 && ply.cloud.source_index_of(j) > 100000 + i)
      --j;
    ASSERT_EQ(ply.cloud.source_index_of(j), 100000 + i);
    ASSERT_EQ(pcd.cloud.positions[i], ply.cloud.positions[j]) << i;
    ASSERT_LE((pcd.cloud.colors[i] - ply.cloud.colors[j]).cwiseAbs().maxCoeff(), 1e-6f) << i;
  }
}

}  // namespace
}  // namespace scanmend
