// PLY reading: every encoding × scalar type, colour and normal variants, faces, skipped elements
// and lists, comments, CRLF. Files are built here byte by byte (independently of the writer), so
// that the reader is checked against the format itself.

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/io/ply.h"

namespace scanmend {
namespace {

// ---- a tiny independent PLY builder ---------------------------------------------------------

struct Prop {
  std::string type;  ///< PLY type name as written in the header
  std::string name;
  std::string count_type;  ///< non-empty for a list property
};

struct Elem {
  std::string name;
  std::vector<Prop> props;
  /// records[r][p]: the values of property p of record r (one for a scalar, any number for a list)
  std::vector<std::vector<std::vector<double>>> records;
};

std::size_t type_size(const std::string& t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "double" || t == "float64") return 8;
  return 4;
}

bool is_float_type(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

void put_binary(std::vector<std::uint8_t>& out, const std::string& t, double v, bool big) {
  std::uint8_t b[8];
  const std::size_t n = type_size(t);
  if (t == "char" || t == "int8") {
    const auto x = std::int8_t(v);
    std::memcpy(b, &x, 1);
  } else if (t == "uchar" || t == "uint8") {
    const auto x = std::uint8_t(v);
    std::memcpy(b, &x, 1);
  } else if (t == "short" || t == "int16") {
    const auto x = std::int16_t(v);
    std::memcpy(b, &x, 2);
  } else if (t == "ushort" || t == "uint16") {
    const auto x = std::uint16_t(v);
    std::memcpy(b, &x, 2);
  } else if (t == "int" || t == "int32") {
    const auto x = std::int32_t(v);
    std::memcpy(b, &x, 4);
  } else if (t == "uint" || t == "uint32") {
    const auto x = std::uint32_t(v);
    std::memcpy(b, &x, 4);
  } else if (t == "float" || t == "float32") {
    const auto x = float(v);
    std::memcpy(b, &x, 4);
  } else {
    std::memcpy(b, &v, 8);
  }
  if (big != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < n / 2; ++i)
      std::swap(b[i], b[n - 1 - i]);
  out.insert(out.end(), b, b + n);
}

std::string ascii_number(const std::string& t, double v) {
  char buf[64];
  std::to_chars_result r;
  if (t == "float" || t == "float32")
    r = std::to_chars(buf, buf + 64, float(v));
  else if (is_float_type(t))
    r = std::to_chars(buf, buf + 64, v);
  else
    r = std::to_chars(buf, buf + 64, static_cast<long long>(v));
  return std::string(buf, r.ptr);
}

std::vector<std::uint8_t> build_ply(const std::string& format, const std::vector<Elem>& elements,
                                    const std::vector<std::string>& extra_header_lines = {},
                                    const std::string& eol = "\n") {
  std::string h = "ply" + eol + "format " + format + " 1.0" + eol;
  for (const auto& l : extra_header_lines)
    h += l + eol;
  for (const auto& e : elements) {
    h += "element " + e.name + " " + std::to_string(e.records.size()) + eol;
    for (const auto& p : e.props)
      h += p.count_type.empty()
               ? "property " + p.type + " " + p.name + eol
               : "property list " + p.count_type + " " + p.type + " " + p.name + eol;
  }
  h += "end_header" + eol;
  std::vector<std::uint8_t> out(h.begin(), h.end());
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  for (const auto& e : elements) {
    for (const auto& rec : e.records) {
      std::string line;
      for (std::size_t p = 0; p < e.props.size(); ++p) {
        const Prop& prop = e.props[p];
        if (!prop.count_type.empty()) {
          if (ascii)
            line += std::to_string(rec[p].size()) + " ";
          else
            put_binary(out, prop.count_type, double(rec[p].size()), big);
        }
        for (double v : rec[p]) {
          if (ascii)
            line += ascii_number(prop.type, v) + " ";
          else
            put_binary(out, prop.type, v, big);
        }
      }
      if (ascii) {
        line.pop_back();
        line += eol;
        out.insert(out.end(), line.begin(), line.end());
      }
    }
  }
  return out;
}

ReadResult read(const std::vector<std::uint8_t>& bytes, const ReadOptions& options = {}) {
  return read_ply_from_memory(bytes, "test.ply", options);
}

Elem xyz_vertices(const std::string& type, std::size_t n) {
  Elem v{"vertex", {{type, "x", ""}, {type, "y", ""}, {type, "z", ""}}, {}};
  for (std::size_t i = 0; i < n; ++i)
    v.records.push_back({{double(i)}, {0.5 * double(i)}, {-0.25 * double(i)}});
  return v;
}

const char* const kFormats[] = {"ascii", "binary_little_endian", "binary_big_endian"};

class PlyFormats : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(AllEncodings, PlyFormats, ::testing::ValuesIn(kFormats));

// ---- positions ------------------------------------------------------------------------------

TEST_P(PlyFormats, PositionsAsFloatOrDoubleUnderBothNames) {
  for (const char* type : {"float", "float32", "double", "float64"}) {
    const ReadResult r = read(build_ply(GetParam(), {xyz_vertices(type, 5)}));
    ASSERT_EQ(r.cloud.size(), 5u) << type;
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(r.cloud.positions[i], Vec3f(float(i), 0.5f * i, -0.25f * i)) << type;
      EXPECT_EQ(r.cloud.source_index[i], i);
    }
    EXPECT_EQ(r.diagnostics.format, std::string("ply ") + GetParam());
    EXPECT_EQ(r.diagnostics.declared_points, 5u);
    EXPECT_FALSE(r.cloud.has_normals());
    EXPECT_FALSE(r.cloud.has_colors());
    EXPECT_TRUE(r.cloud.fields.empty());
  }
}

TEST_P(PlyFormats, MixedPositionTypesAndNonAdjacentAxes) {
  Elem v{"vertex",
         {{"double", "z", ""}, {"uchar", "flag", ""}, {"float", "x", ""}, {"float64", "y", ""}},
         {}};
  v.records = {{{3.25}, {7}, {1.5}, {-2.0}}, {{1e-3}, {9}, {-1e6}, {123.456}}};
  const ReadResult r = read(build_ply(GetParam(), {v}));
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.positions[0], Vec3f(1.5f, -2.0f, 3.25f));
  EXPECT_EQ(r.cloud.positions[1], Vec3f(-1e6f, float(123.456), float(1e-3)));
  ASSERT_EQ(r.cloud.fields.size(), 1u);
  EXPECT_EQ(r.cloud.fields[0].name, "flag");
  EXPECT_EQ(r.cloud.fields[0].values, (std::vector<double>{7, 9}));
}

TEST_P(PlyFormats, IntegerPositionsAreRefused) {
  for (const char* type : {"int", "uchar", "short"}) {
    try {
      read(build_ply(GetParam(), {xyz_vertices(type, 2)}));
      FAIL() << "expected InputError for " << type;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("must be float or double"), std::string::npos)
          << e.what();
    }
  }
}

TEST_P(PlyFormats, MissingAxisIsRefused) {
  Elem v{"vertex", {{"float", "x", ""}, {"float", "y", ""}}, {{{1}, {2}}}};
  EXPECT_THROW(read(build_ply(GetParam(), {v})), InputError);
}

// ---- extra properties -----------------------------------------------------------------------

struct TypeCase {
  const char* name;
  ScalarType type;
  double lo, hi;
};
const TypeCase kTypes[] = {
    {"char", ScalarType::Int8, -128, 127},
    {"int8", ScalarType::Int8, -128, 127},
    {"uchar", ScalarType::UInt8, 0, 255},
    {"uint8", ScalarType::UInt8, 0, 255},
    {"short", ScalarType::Int16, -32768, 32767},
    {"int16", ScalarType::Int16, -32768, 32767},
    {"ushort", ScalarType::UInt16, 0, 65535},
    {"uint16", ScalarType::UInt16, 0, 65535},
    {"int", ScalarType::Int32, -2147483648.0, 2147483647.0},
    {"int32", ScalarType::Int32, -2147483648.0, 2147483647.0},
    {"uint", ScalarType::UInt32, 0, 4294967295.0},
    {"uint32", ScalarType::UInt32, 0, 4294967295.0},
    {"float", ScalarType::Float32, -3.25e38, 1.25e-30},
    {"float32", ScalarType::Float32, -0.1f, 3.0e38},
    {"double", ScalarType::Float64, -1.5e300, 4.9e-300},
    {"float64", ScalarType::Float64, 0.1, -7.25},
};

TEST_P(PlyFormats, EveryScalarTypeIsKeptAsAFieldWithItsType) {
  Elem v = xyz_vertices("float", 3);
  for (const auto& t : kTypes)
    v.props.push_back({t.name, std::string("f_") + t.name, ""});
  for (std::size_t r = 0; r < 3; ++r)
    for (const auto& t : kTypes)
      v.records[r].push_back({r == 0 ? t.lo : r == 1 ? t.hi : 0.0});
  const ReadResult res = read(build_ply(GetParam(), {v}));
  ASSERT_EQ(res.cloud.fields.size(), std::size(kTypes));
  for (std::size_t k = 0; k < std::size(kTypes); ++k) {
    const ScalarField& f = res.cloud.fields[k];
    const TypeCase& t = kTypes[k];
    EXPECT_EQ(f.name, std::string("f_") + t.name);
    EXPECT_EQ(f.type, t.type) << t.name;
    const auto expect = [&](double v) {
      return t.type == ScalarType::Float32 ? double(float(v)) : v;
    };
    ASSERT_EQ(f.values.size(), 3u);
    EXPECT_EQ(f.values[0], expect(t.lo)) << t.name;
    EXPECT_EQ(f.values[1], expect(t.hi)) << t.name;
    EXPECT_EQ(f.values[2], 0.0) << t.name;
  }
}

// ---- normals and colour ---------------------------------------------------------------------

TEST_P(PlyFormats, NormalsAndUcharColourWithAlpha) {
  Elem v = xyz_vertices("float", 2);
  for (const char* n : {"nx", "ny", "nz"})
    v.props.push_back({"float", n, ""});
  for (const char* n : {"red", "green", "blue", "alpha"})
    v.props.push_back({"uchar", n, ""});
  v.records[0].insert(v.records[0].end(), {{0}, {0}, {1}, {255}, {0}, {51}, {128}});
  v.records[1].insert(v.records[1].end(), {{0.6}, {0.8}, {0}, {1}, {2}, {3}, {255}});
  const ReadResult r = read(build_ply(GetParam(), {v}));
  ASSERT_TRUE(r.cloud.has_normals());
  ASSERT_TRUE(r.cloud.has_colors());
  ASSERT_TRUE(r.cloud.has_alpha());
  EXPECT_TRUE(r.cloud.fields.empty());
  EXPECT_EQ(r.cloud.normals[0], Vec3f(0, 0, 1));
  EXPECT_EQ(r.cloud.normals[1], Vec3f(0.6f, 0.8f, 0));
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1.f, 0.f, 51 / 255.f));
  EXPECT_EQ(r.cloud.colors[1], Vec3f(1 / 255.f, 2 / 255.f, 3 / 255.f));
  EXPECT_FLOAT_EQ(r.cloud.alpha[0], 128 / 255.f);
  EXPECT_FLOAT_EQ(r.cloud.alpha[1], 1.f);
}

TEST_P(PlyFormats, UshortColour) {
  Elem v = xyz_vertices("float", 1);
  for (const char* n : {"red", "green", "blue"})
    v.props.push_back({"uint16", n, ""});
  v.records[0].insert(v.records[0].end(), {{65535}, {0}, {32768}});
  const ReadResult r = read(build_ply(GetParam(), {v}));
  ASSERT_TRUE(r.cloud.has_colors());
  EXPECT_FALSE(r.cloud.has_alpha());
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1.f, 0.f, 32768 / 65535.f));
}

TEST_P(PlyFormats, FloatColourIsKeptAndClampedToUnitRange) {
  Elem v = xyz_vertices("float", 2);
  for (const char* n : {"red", "green", "blue", "alpha"})
    v.props.push_back({"float", n, ""});
  v.records[0].insert(v.records[0].end(), {{0.25}, {0.5}, {1.0}, {0.75}});
  v.records[1].insert(v.records[1].end(), {{1.5}, {-0.5}, {0.125}, {2.0}});
  const ReadResult r = read(build_ply(GetParam(), {v}));
  ASSERT_TRUE(r.cloud.has_colors());
  EXPECT_EQ(r.cloud.colors[0], Vec3f(0.25f, 0.5f, 1.0f));
  EXPECT_EQ(r.cloud.colors[1], Vec3f(1.f, 0.f, 0.125f));
  EXPECT_FLOAT_EQ(r.cloud.alpha[0], 0.75f);
  EXPECT_FLOAT_EQ(r.cloud.alpha[1], 1.f);
  ASSERT_EQ(r.diagnostics.warnings.size(), 1u);
  EXPECT_NE(r.diagnostics.warnings[0].find("clamped 3"), std::string::npos);
}

TEST_P(PlyFormats, DiffuseColourNames) {
  Elem v = xyz_vertices("float", 1);
  for (const char* n : {"diffuse_red", "diffuse_green", "diffuse_blue"})
    v.props.push_back({"uchar", n, ""});
  v.records[0].insert(v.records[0].end(), {{255}, {0}, {255}});
  const ReadResult r = read(build_ply(GetParam(), {v}));
  ASSERT_TRUE(r.cloud.has_colors());
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1, 0, 1));
}

TEST_P(PlyFormats, PartialNormalsOrColoursBecomeFields) {
  Elem v = xyz_vertices("float", 1);
  v.props.push_back({"float", "nx", ""});
  v.props.push_back({"uchar", "red", ""});
  v.props.push_back({"uchar", "green", ""});
  v.records[0].insert(v.records[0].end(), {{0.5}, {7}, {8}});
  const ReadResult r = read(build_ply(GetParam(), {v}));
  EXPECT_FALSE(r.cloud.has_normals());
  EXPECT_FALSE(r.cloud.has_colors());
  ASSERT_EQ(r.cloud.fields.size(), 3u);
  EXPECT_EQ(r.cloud.find_field("red")->values[0], 7.0);
  EXPECT_EQ(r.cloud.find_field("red")->type, ScalarType::UInt8);
}

// ---- faces, lists, other elements -----------------------------------------------------------

Elem square_vertices() {
  Elem v{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}}, {}};
  v.records = {{{0}, {0}, {0}}, {{1}, {0}, {0}}, {{1}, {1}, {0}}, {{0}, {1}, {0}}, {{2}, {2}, {0}}};
  return v;
}

TEST_P(PlyFormats, FacesAreFanTriangulatedForEveryIntegerListType) {
  const std::pair<const char*, const char*> list_types[] = {
      {"uchar", "int"},   {"uint8", "uint"}, {"char", "int32"}, {"ushort", "ushort"},
      {"short", "short"}, {"int", "uint32"}, {"uint", "uchar"}, {"int16", "int8"}};
  for (const auto& [count_type, index_type] : list_types) {
    Elem f{"face", {{index_type, "vertex_indices", count_type}}, {}};
    f.records = {{{0, 1, 2, 3}}, {{1, 4, 2}}};
    const ReadResult r = read(build_ply(GetParam(), {square_vertices(), f}));
    ASSERT_EQ(r.cloud.triangles.size(), 3u) << count_type << " " << index_type;
    EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 1, 2}));
    EXPECT_EQ(r.cloud.triangles[1], (std::array<Index, 3>{0, 2, 3}));
    EXPECT_EQ(r.cloud.triangles[2], (std::array<Index, 3>{1, 4, 2}));
  }
}

TEST_P(PlyFormats, FaceVertexIndexNameAndExtraFaceProperties) {
  Elem f{"face",
         {{"uchar", "flags", ""},
          {"float", "texcoord", "uchar"},
          {"int", "vertex_index", "int"},
          {"uchar", "red", ""}},
         {}};
  f.records = {{{1}, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {3, 2, 1}, {255}},
               {{2}, {}, {0, 1, 2, 3, 4}, {0}},
               {{3}, {0.5}, {4, 4}, {1}}};  // a 2-corner face is dropped and counted
  const ReadResult r = read(build_ply(GetParam(), {square_vertices(), f}));
  ASSERT_EQ(r.cloud.triangles.size(), 4u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{3, 2, 1}));
  EXPECT_EQ(r.cloud.triangles[3], (std::array<Index, 3>{0, 3, 4}));
  EXPECT_EQ(r.diagnostics.dropped_faces, 1u);
}

TEST_P(PlyFormats, FacesCanBeIgnored) {
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2}}}};
  ReadOptions options;
  options.read_faces = false;
  const ReadResult r = read(build_ply(GetParam(), {square_vertices(), f}), options);
  EXPECT_EQ(r.cloud.size(), 5u);
  EXPECT_TRUE(r.cloud.triangles.empty());
}

TEST_P(PlyFormats, OtherElementsWithListsAreSkippedWherever) {
  Elem material{"material",
                {{"uchar", "ambient_red", ""}, {"float", "coeffs", "int"}, {"double", "shine", ""}},
                {{{10}, {1, 2, 3}, {0.5}}, {{20}, {}, {0.25}}}};
  Elem camera{"camera", {{"float", "view_px", ""}, {"int", "k", ""}}, {{{1}, {2}}}};
  Elem edge{"edge", {{"int", "vertex1", ""}, {"int", "vertex2", ""}}, {{{0}, {1}}, {{1}, {2}}}};
  Elem range{"range_grid", {{"int", "vertex_indices", "uchar"}}, {{{0}}, {{}}, {{1}}}};
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2}}}};
  Elem v = square_vertices();
  v.props.push_back({"float", "confidence", ""});
  v.props.push_back({"int", "neighbours", "uchar"});  // a vertex list: skipped with a warning
  for (std::size_t i = 0; i < v.records.size(); ++i) {
    v.records[i].push_back({0.5 * double(i)});
    v.records[i].push_back(std::vector<double>(i, 7.0));
  }
  const ReadResult r = read(build_ply(GetParam(), {material, v, camera, edge, range, f}));
  ASSERT_EQ(r.cloud.size(), 5u);
  EXPECT_EQ(r.cloud.positions[4], Vec3f(2, 2, 0));
  ASSERT_EQ(r.cloud.fields.size(), 1u);
  EXPECT_EQ(r.cloud.fields[0].values[4], 2.0);
  ASSERT_EQ(r.cloud.triangles.size(), 1u);
  bool warned = false;
  for (const auto& w : r.diagnostics.warnings)
    warned = warned || w.find("'neighbours' skipped") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(r.diagnostics.warnings.size() >= 1u);
}

TEST_P(PlyFormats, FacesBeforeVertices) {
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{4, 1, 2}}}};
  const ReadResult r = read(build_ply(GetParam(), {f, square_vertices()}));
  ASSERT_EQ(r.cloud.triangles.size(), 1u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{4, 1, 2}));
}

// ---- header text ----------------------------------------------------------------------------

TEST_P(PlyFormats, CommentsAndObjInfoGoToDiagnostics) {
  const ReadResult r = read(build_ply(
      GetParam(), {xyz_vertices("float", 2)},
      {"comment made by a scanner", "obj_info num_cols 640", "comment   TextureFile  tex.png"}));
  ASSERT_EQ(r.diagnostics.comments.size(), 3u);
  EXPECT_EQ(r.diagnostics.comments[0], "made by a scanner");
  EXPECT_EQ(r.diagnostics.comments[1], "obj_info num_cols 640");
  EXPECT_EQ(r.diagnostics.comments[2], "TextureFile  tex.png");
}

TEST_P(PlyFormats, CrLfLineEndings) {
  Elem v = xyz_vertices("float", 3);
  v.props.push_back({"uchar", "red", ""});
  v.props.push_back({"uchar", "green", ""});
  v.props.push_back({"uchar", "blue", ""});
  for (auto& rec : v.records)
    rec.insert(rec.end(), {{10}, {20}, {30}});
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2}}}};
  const ReadResult r = read(build_ply(GetParam(), {v, f}, {"comment crlf"}, "\r\n"));
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.positions[2], Vec3f(2, 1, -0.5f));
  EXPECT_EQ(r.cloud.colors[2], Vec3f(10 / 255.f, 20 / 255.f, 30 / 255.f));
  EXPECT_EQ(r.cloud.triangles.size(), 1u);
  EXPECT_EQ(r.diagnostics.comments[0], "crlf");
  EXPECT_TRUE(r.diagnostics.warnings.empty());
}

// ---- cleaning, caps, progress ---------------------------------------------------------------

TEST_P(PlyFormats, NonFinitePointsAreDroppedAndSourceIndicesKept) {
  Elem v = xyz_vertices("float", 4);
  v.records[1][0] = {std::numeric_limits<double>::quiet_NaN()};
  v.records[3][2] = {std::numeric_limits<double>::infinity()};
  std::vector<std::uint8_t> bytes = build_ply(GetParam(), {v});
  const ReadResult r = read(bytes);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.source_index, (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(r.diagnostics.dropped_nonfinite, 2u);
  ReadOptions strict;
  strict.nonfinite_is_error = true;
  EXPECT_THROW(read(bytes, strict), InputError);
}

TEST_P(PlyFormats, DuplicatesAreMergedAndFacesRemapped) {
  Elem v = square_vertices();
  v.records.push_back({{1}, {1}, {0}});  // vertex 5 duplicates vertex 2
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 5}}, {{2, 5, 3}}}};
  const ReadResult r = read(build_ply(GetParam(), {v, f}));
  EXPECT_EQ(r.cloud.size(), 5u);
  EXPECT_EQ(r.diagnostics.merged_duplicates, 1u);
  ASSERT_EQ(r.cloud.triangles.size(), 1u);
  EXPECT_EQ(r.cloud.triangles[0], (std::array<Index, 3>{0, 1, 2}));
  EXPECT_EQ(r.diagnostics.dropped_faces, 1u);
}

TEST_P(PlyFormats, MaxPointsIsEnforced) {
  ReadOptions options;
  options.max_points = 3;
  EXPECT_NO_THROW(read(build_ply(GetParam(), {xyz_vertices("float", 3)}), options));
  try {
    read(build_ply(GetParam(), {xyz_vertices("float", 4)}), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit of 3"), std::string::npos);
  }
}

TEST(PlyReader, ProgressIsReportedUpToOne) {
  std::vector<double> fractions;
  ReadOptions options;
  options.progress = [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "reading PLY");
    fractions.push_back(f);
  };
  read(build_ply("binary_little_endian", {xyz_vertices("float", 10000)}), options);
  ASSERT_GE(fractions.size(), 2u);
  EXPECT_EQ(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
  for (std::size_t i = 1; i < fractions.size(); ++i)
    EXPECT_GE(fractions[i], fractions[i - 1]);
}

TEST(PlyReader, AsciiAcceptsSignsExponentsAndLooseWhitespace) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "end_header\n  +1.5e2\t-2.0E-1   3 255 +0 7\n4 5\n6 1 2 3\n";
  const ReadResult r = read_ply_from_memory(
      {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "loose.ply");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.positions[0], Vec3f(150.f, -0.2f, 3.f));
  EXPECT_EQ(r.cloud.positions[1], Vec3f(4, 5, 6));
  EXPECT_EQ(r.cloud.colors[0], Vec3f(1, 0, 7 / 255.f));
}

TEST(PlyReader, TrailingBytesAreAWarningNotAnError) {
  std::vector<std::uint8_t> bytes = build_ply("binary_little_endian", {xyz_vertices("float", 2)});
  bytes.insert(bytes.end(), {'\n', 'x'});
  const ReadResult r = read(bytes);
  EXPECT_EQ(r.cloud.size(), 2u);
  ASSERT_EQ(r.diagnostics.warnings.size(), 1u);
  EXPECT_NE(r.diagnostics.warnings[0].find("ignored 2 bytes"), std::string::npos);
}

TEST_P(PlyFormats, ElementWithoutPropertiesAndHugeCountIsSkippedInstantly) {
  std::vector<std::uint8_t> bytes =
      build_ply(GetParam(), {xyz_vertices("float", 2)}, {"element nothing 18446744073709551615"});
  const ReadResult r = read(bytes);
  EXPECT_EQ(r.cloud.size(), 2u);
}

}  // namespace
}  // namespace scanmend
