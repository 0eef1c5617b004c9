#include "scanmend/io/atomic_file.h"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(AtomicFile, WritesANewFileAndLeavesNoTemporary) {
  const auto dir = test::temp_dir("atomic_new");
  write_file_atomically(dir / "a.txt", std::string_view("hello\n"));
  EXPECT_EQ(slurp(dir / "a.txt"), "hello\n");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, ReplacesAnExistingFileOnSuccessKeepingItsPermissions) {
  const auto dir = test::temp_dir("atomic_replace");
  write_file_atomically(dir / "a.bin", std::string_view("old"));
  fs::permissions(dir / "a.bin", fs::perms::owner_read | fs::perms::owner_write);
  const std::vector<std::uint8_t> bytes = {0, 1, 2, 255};
  write_file_atomically(dir / "a.bin", bytes);
  EXPECT_EQ(slurp(dir / "a.bin"), std::string("\0\1\2\xff", 4));
  EXPECT_EQ(fs::status(dir / "a.bin").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  // The file-size limit makes write() fail part-way (EFBIG) even as root, so the failure happens
  // after the temporary file holds partial data.
  const auto dir = test::temp_dir("atomic_fail");
  write_file_atomically(dir / "out.ply", std::string_view("previous content"));
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string big(100'000, 'x');
  bool threw = false;
  std::string message;
  try {
    write_file_atomically(dir / "out.ply", big);
  } catch (const ProcessingError& e) {
    threw = true;
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  EXPECT_NE(message.find((dir / "out.ply").string()), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(slurp(dir / "out.ply"), "previous content");
  EXPECT_EQ(entries(dir), 1u);

  // The same failure with no previous output leaves nothing at all.
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::signal(SIGXFSZ, SIG_IGN);
  EXPECT_THROW(write_file_atomically(dir / "new.ply", big), ProcessingError);
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_FALSE(fs::exists(dir / "new.ply"));
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, RenameOntoADirectoryFailsCleanly) {
  const auto dir = test::temp_dir("atomic_dir");
  fs::create_directory(dir / "taken");
  EXPECT_THROW(write_file_atomically(dir / "taken", std::string_view("x")), ProcessingError);
  EXPECT_TRUE(fs::is_directory(dir / "taken"));
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, MissingFolderIsProcessingError) {
  const auto dir = test::temp_dir("atomic_missing");
  try {
    write_file_atomically(dir / "no" / "such" / "a.txt", std::string_view("x"));
    FAIL() << "expected ProcessingError";
  } catch (const ProcessingError& e) {
    EXPECT_NE(std::string(e.what()).find("a.txt"), std::string::npos);
  }
  EXPECT_EQ(entries(dir), 0u);
}

TEST(AtomicFile, CheckNotSameFile) {
  const auto dir = test::temp_dir("atomic_same");
  write_file_atomically(dir / "in.ply", std::string_view("data"));
  EXPECT_THROW(check_not_same_file(dir / "in.ply", dir / "in.ply"), ProcessingError);
  EXPECT_THROW(check_not_same_file(dir / "." / "in.ply", dir / "in.ply"), ProcessingError);
  fs::create_symlink(dir / "in.ply", dir / "link.ply");
  EXPECT_THROW(check_not_same_file(dir / "link.ply", dir / "in.ply"), ProcessingError);
  fs::create_hard_link(dir / "in.ply", dir / "hard.ply");
  EXPECT_THROW(check_not_same_file(dir / "hard.ply", dir / "in.ply"), ProcessingError);
  write_file_atomically(dir / "other.ply", std::string_view("data"));
  EXPECT_NO_THROW(check_not_same_file(dir / "other.ply", dir / "in.ply"));
  EXPECT_NO_THROW(check_not_same_file(dir / "new.ply", dir / "in.ply"));  // does not exist yet
}

}  // namespace
}  // namespace scanmend
