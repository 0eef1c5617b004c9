#include "scanmend/io/read_point_cloud.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "scanmend/core/error.h"
#include "support/data_path.h"
#include "support/reader_testing.h"

namespace scanmend {
namespace {

using test::bytes_of;

std::string format_of(const std::string& text, const std::string& name) {
  return read_point_cloud_from_memory(bytes_of(text), name).diagnostics.format;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kPly =
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
    "property float z\nend_header\n0 0 0\n1 1 1\n";
const std::string kPcd =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n";
const std::string kOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
const std::string kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const std::string kXyz = "0 0 0\n1 2 3\n";

TEST(ReadPointCloud, ContentWinsOverTheExtension) {
  EXPECT_EQ(format_of(kPly, "cloud.xyz").rfind("ply", 0), 0u);
  EXPECT_EQ(format_of(kPcd, "cloud.txt"), "pcd ascii");
  EXPECT_EQ(
      format_of("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
                "cloud.obj"),
      "pcd ascii");
  EXPECT_EQ(format_of("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "a"),
            "pcd ascii");
  EXPECT_EQ(format_of(kOff, "mesh.xyz"), "off");
  EXPECT_EQ(format_of("# made by hand\n\nCOFF\n1 0 0\n0 0 0 1 1 1\n", "mesh.dat"), "coff");
  EXPECT_EQ(format_of("NOFF\n1 0 0\n0 0 0 0 0 1\n", "mesh"), "noff");
}

TEST(ReadPointCloud, ExtensionChoosesTheTextFormatsWithoutMagic) {
  for (const char* name : {"a.xyz", "a.txt", "a.pts", "a.csv", "A.XYZ", "dir.v2/a.Csv"})
    EXPECT_EQ(format_of(kXyz, name), "xyz") << name;
  EXPECT_EQ(format_of(kObj, "mesh.obj"), "obj");
  EXPECT_EQ(format_of(kObj, "MESH.OBJ"), "obj");
  const auto obj = read_point_cloud_from_memory(bytes_of(kObj), "mesh.obj");
  EXPECT_EQ(obj.cloud.triangles.size(), 1u);
}

TEST(ReadPointCloud, UnknownFormatIsAnInputError) {
  const std::string message =
      error_of([] { read_point_cloud_from_memory(bytes_of(kXyz), "scan.dat"); });
  EXPECT_EQ(message.rfind("scan.dat: unknown format", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_cloud_from_memory(bytes_of(kXyz), "noextension");
            }).find("unknown format"),
            std::string::npos);
}

TEST(ReadPointCloud, MissingDirectoryAndEmptyFilesNameTheFile) {
  const auto dir = test::temp_dir("dispatch");
  const auto missing = dir / "absent.ply";
  EXPECT_EQ(error_of([&] { read_point_cloud(missing); }), missing.string() + ": no such file");
  EXPECT_EQ(error_of([&] { read_point_cloud(dir); }), dir.string() + ": is a directory");
  const auto empty = dir / "empty.pcd";
  std::ofstream(empty).close();
  EXPECT_EQ(error_of([&] { read_point_cloud(empty); }), empty.string() + ": empty file");
  EXPECT_EQ(error_of([] { read_point_cloud_from_memory({}, "nothing.xyz"); }),
            "nothing.xyz: empty file");
}

TEST(ReadPointCloud, FilesOnDiskReadLikeMemory) {
  const auto dir = test::temp_dir("dispatch-files");
  struct Case {
    const char* name;
    const std::string* text;
    std::size_t points;
  };
  for (const Case& c : {Case{"a.ply", &kPly, 2}, Case{"b.pcd", &kPcd, 1}, Case{"c.off", &kOff, 3},
                        Case{"d.obj", &kObj, 3}, Case{"e.xyz", &kXyz, 2}}) {
    SCOPED_TRACE(c.name);
    const auto path = dir / c.name;
    std::ofstream(path, std::ios::binary) << *c.text;
    const auto from_file = read_point_cloud(path);
    const auto from_memory = read_point_cloud_from_memory(bytes_of(*c.text), c.name);
    EXPECT_EQ(from_file.cloud.size(), c.points);
    EXPECT_EQ(from_file.cloud.positions, from_memory.cloud.positions);
    EXPECT_EQ(from_file.diagnostics.format, from_memory.diagnostics.format);
    // Errors from a file name its path.
    std::ofstream(path, std::ios::binary) << c.text->substr(0, c.text->size() / 2) << "\nv 1 x 2\n";
    const std::string message = error_of([&] { read_point_cloud(path); });
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  }
}

TEST(ReadPointCloud, OptionsReachTheReaders) {
  ReadOptions options;
  options.max_points = 1;
  for (const auto& [text, name] :
       {std::pair{kPcd + "", "a.pcd"}, {kOff, "a.off"}, {kObj, "a.obj"}, {kXyz, "a.xyz"}}) {
    if (std::string(name) == "a.pcd") continue;  // one point: within the cap
    EXPECT_NE(error_of([&] {
                read_point_cloud_from_memory(bytes_of(text), name, options);
              }).find("max_points"),
              std::string::npos)
        << name;
  }
  options.read_faces = false;
  options.max_points = 10;
  EXPECT_TRUE(
      read_point_cloud_from_memory(bytes_of(kOff), "a.off", options).cloud.triangles.empty());
}

TEST(ReadPointCloud, EveryShippedSampleFileReads) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::assets_dir() / "formats")) {
    if (entry.path().extension() == ".md") continue;
    SCOPED_TRACE(entry.path().string());
    const auto r = read_point_cloud(entry.path());
    EXPECT_GT(r.cloud.size(), 0u);
    r.cloud.validate();
    ++files;
  }
  EXPECT_GE(files, 10u);
}

TEST(ReadPointCloud, ShippedCompressedAndOrganizedPcd) {
  // compressed.pcd: six points (x = 0.5 i, y = 0.25 (i mod 3), z = 1) stored column-wise with
  // literal runs and two back-references.
  const auto compressed = read_point_cloud(test::assets_dir() / "formats" / "compressed.pcd");
  EXPECT_EQ(compressed.diagnostics.format, "pcd binary_compressed");
  ASSERT_EQ(compressed.cloud.size(), 6u);
  for (Index i = 0; i < 6; ++i)
    EXPECT_EQ(compressed.cloud.positions[i], Vec3f(0.5f * float(i), 0.25f * float(i % 3), 1.0f));
  // organized_nan.pcd: 3 x 2 pixels, pixel 2 missing.
  const auto organized = read_point_cloud(test::assets_dir() / "formats" / "organized_nan.pcd");
  ASSERT_EQ(organized.cloud.size(), 5u);
  EXPECT_EQ(organized.diagnostics.dropped_nonfinite, 1u);
  EXPECT_EQ(organized.cloud.source_index_of(2), 3);
  EXPECT_EQ(organized.cloud.positions[4], Vec3f(2, 1, 1));
}

}  // namespace
}  // namespace scanmend
