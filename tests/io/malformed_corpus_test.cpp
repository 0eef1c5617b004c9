// Replays every file of tests/assets/malformed (one GoogleTest case per file) through
// read_point_cloud, from its path and from memory: each must be refused with an InputError whose
// message is one non-empty line naming the file. The corpus is shared by all readers; files are
// named <format>_<what is wrong>.<ext>.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "scanmend/core/error.h"
#include "scanmend/io/read_point_cloud.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

std::filesystem::path corpus_dir() {
  return test::assets_dir() / "malformed";
}

std::vector<std::string> corpus_files() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(corpus_dir(), ec))
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `read` and returns the InputError message; any other outcome fails the test.
template <class Read>
std::string input_error_of(Read read) {
  try {
    const auto result = read();
    ADD_FAILURE() << "read " << result.cloud.size() << " points without an error";
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
  return "";
}

void expect_good_message(const std::string& message, const std::string& name) {
  SCOPED_TRACE(message);
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(message.find('\r'), std::string::npos);
  EXPECT_NE(message.find(name), std::string::npos) << "the message does not name " << name;
  EXPECT_GT(message.size(), name.size() + 2) << "the message names no problem";
}

class MalformedCorpus : public testing::TestWithParam<std::string> {};

TEST_P(MalformedCorpus, IsRefusedWithAOneLineMessageNamingTheFile) {
  const std::string name = GetParam();
  const auto path = corpus_dir() / name;
  expect_good_message(input_error_of([&] { return read_point_cloud(path); }), name);
  const auto bytes = file_bytes(path);
  expect_good_message(input_error_of([&] { return read_point_cloud_from_memory(bytes, name); }),
                      name);
}

INSTANTIATE_TEST_SUITE_P(Files, MalformedCorpus, testing::ValuesIn(corpus_files()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string id = info.param;
                           for (char& c : id)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return id;
                         });

TEST(MalformedCorpusFiles, CoverEveryReader) {
  const auto names = corpus_files();
  for (const char* prefix : {"xyz_", "off_", "obj_", "pcd_"}) {
    const auto count = std::count_if(names.begin(), names.end(),
                                     [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
    EXPECT_GE(count, 5) << "too few malformed " << prefix << " files in " << corpus_dir();
  }
}

}  // namespace
}  // namespace scanmend
