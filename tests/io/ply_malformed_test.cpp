// The malformed PLY corpus (tests/assets/malformed/ply_*): every file must be refused with an
// InputError whose message is one line, starts with the file name and names the problem. The
// table below says which problem each file holds; a corpus file missing from it fails the test,
// so the corpus and its expectations stay together.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/io/ply.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

const std::map<std::string, std::string> kExpected = {
    {"ply_empty.ply", "empty file"},
    {"ply_bad_magic.ply", "not a PLY file"},
    {"ply_magic_only.ply", "no end_header"},
    {"ply_no_end_header.ply", "no end_header"},
    {"ply_no_format.ply", "no format line"},
    {"ply_unknown_format.ply", "unknown format 'binary_middle_endian'"},
    {"ply_bad_version.ply", "unsupported PLY version '2.0'"},
    {"ply_unknown_type.ply", "unknown type 'float128'"},
    {"ply_unknown_keyword.ply", "unknown header keyword 'texture'"},
    {"ply_property_before_element.ply", "property before any element"},
    {"ply_bad_element_count.ply", "cannot parse '-5'"},
    {"ply_duplicate_property.ply", "duplicate property 'x'"},
    {"ply_float_list_count.ply", "is not an integer type"},
    {"ply_no_vertex_element.ply", "no vertex element"},
    {"ply_int_positions.ply", "must be float or double"},
    {"ply_missing_z.ply", "no 'z' property"},
    {"ply_zero_vertices.ply", "contains no points"},
    {"ply_all_nan.ply", "no finite point"},
    {"ply_count_overflows_64bit.ply", "cannot hold them"},
    {"ply_count_exceeds_bytes_binary.ply", "cannot hold them"},
    {"ply_count_exceeds_bytes_ascii.ply", "cannot hold them"},
    {"ply_face_count_exceeds_bytes.ply", "cannot hold them"},
    {"ply_over_max_points.ply", "more than the limit of 100000000"},
    {"ply_face_list_too_long.ply", "list length 5000 in 'face' record 0 exceeds the limit of 1024"},
    {"ply_negative_list_count.ply", "negative list length -1"},
    {"ply_negative_list_count_binary.ply", "negative list length -3"},
    {"ply_skipped_list_too_long.ply", "exceeds the limit of 65536"},
    {"ply_face_index_out_of_range.ply", "face 0 refers to vertex 7 but the file has 3 vertices"},
    {"ply_negative_face_index.ply", "face 0 refers to vertex -1"},
    {"ply_float_face_indices.ply", "must be a list of integers"},
    {"ply_truncated_binary_faces.ply", "truncated data"},
    {"ply_truncated_ascii.ply", "truncated data"},
    {"ply_bad_ascii_number.ply", "cannot parse 'abc' as float in 'vertex' record 1"},
    {"ply_ascii_number_with_junk.ply", "cannot parse '2.5x'"},
    {"ply_ascii_out_of_range.ply", "number '300' out of range for uchar"},
    {"ply_ascii_float_overflow.ply", "number '1e39' out of range for float"},
    {"ply_binary_header_garbage.ply", "unknown header keyword"},
};

std::vector<std::filesystem::path> corpus() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(test::assets_dir() / "malformed"))
    if (e.path().filename().string().rfind("ply_", 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void expect_refused(const std::string& what, const std::string& name, const std::string& fragment,
                    const auto& read) {
  try {
    read();
    ADD_FAILURE() << what << ": expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << what << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
    EXPECT_NE(message.find(fragment), std::string::npos)
        << what << ": message '" << message << "' lacks '" << fragment << "'";
  }
}

TEST(PlyMalformed, EveryCorpusFileIsRefusedWithItsOneLineMessage) {
  const auto files = corpus();
  ASSERT_GE(files.size(), kExpected.size());
  for (const auto& path : files) {
    const std::string file = path.filename().string();
    const auto it = kExpected.find(file);
    ASSERT_NE(it, kExpected.end()) << file << " has no expectation in kExpected";
    expect_refused(file, path.string(), it->second, [&] { return read_ply(path); });
  }
}

TEST(PlyMalformed, FromMemoryTheSameFilesGiveTheSameErrors) {
  for (const auto& path : corpus()) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    const std::string file = path.filename().string();
    expect_refused(file, "mem:" + file, kExpected.at(file),
                   [&] { return read_ply_from_memory(bytes, "mem:" + file); });
  }
}

TEST(PlyMalformed, MissingFileAndDirectory) {
  const auto dir = test::temp_dir("ply_malformed");
  expect_refused("missing", (dir / "nope.ply").string(), "no such file",
                 [&] { return read_ply(dir / "nope.ply"); });
  expect_refused("directory", dir.string(), "is a directory", [&] { return read_ply(dir); });
}

TEST(PlyMalformed, EveryTruncationOfAValidBinaryFileIsRefused) {
  // A small valid file with colour and faces, cut at every length: never a crash, never a
  // silently short cloud (an InputError, or the full cloud when only trailing bytes are cut).
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (int v = 0; v < 3; ++v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(xyz + 3 * v);
    bytes.insert(bytes.end(), p, p + 12);
    bytes.insert(bytes.end(), {10, 20, 30});
  }
  const std::int32_t face[3] = {0, 1, 2};
  bytes.push_back(3);
  const auto* f = reinterpret_cast<const std::uint8_t*>(face);
  bytes.insert(bytes.end(), f, f + 12);
  ASSERT_EQ(read_ply_from_memory(bytes, "full.ply").cloud.triangles.size(), 1u);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::span<const std::uint8_t> cut(bytes.data(), n);
    EXPECT_THROW(read_ply_from_memory(cut, "cut.ply"), InputError) << "cut at " << n;
  }
}

TEST(PlyMalformed, EveryTruncationOfAValidAsciiFileIsRefusedOrComplete) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n";
  for (std::size_t n = 0; n < text.size(); ++n) {
    const std::span<const std::uint8_t> cut(reinterpret_cast<const std::uint8_t*>(text.data()), n);
    try {
      const ReadResult r = read_ply_from_memory(cut, "cut.ply");
      // Only a cut inside the last number's trailing line ending can still be a whole file.
      EXPECT_GE(n, text.size() - 2) << "cut at " << n;
      EXPECT_EQ(r.cloud.triangles.size(), 1u);
    } catch (const InputError&) {
    }
  }
}

}  // namespace
}  // namespace scanmend
