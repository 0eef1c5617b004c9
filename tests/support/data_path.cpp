#include "support/data_path.h"

#include <atomic>
#include <cstdlib>

#include <unistd.h>

namespace scanmend::test {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("SCANMEND_DATA"); env && *env) return env;
  return SCANMEND_DEFAULT_DATA_DIR;
}

std::optional<std::filesystem::path> data_file(const std::string& name) {
  auto path = data_dir() / name;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return path;
  return std::nullopt;
}

std::filesystem::path assets_dir() {
  return SCANMEND_TEST_ASSETS_DIR;
}

std::filesystem::path temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  auto dir =
      std::filesystem::temp_directory_path() /
      ("scanmend-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace scanmend::test
