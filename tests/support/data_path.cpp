#include "support/data_path.h"

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <vector>

#include <unistd.h>

namespace scanmend::test {
namespace {

// The folders temp_dir made, removed when the test process exits normally: a suite run must
// not leave its scratch files in /tmp (a crashed test keeps its folder, for inspection).
class TempDirRegistry {
 public:
  void add(const std::filesystem::path& dir) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }
  ~TempDirRegistry() {
    for (const auto& dir : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

TempDirRegistry& temp_dirs() {
  static TempDirRegistry registry;
  return registry;
}

}  // namespace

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
  temp_dirs().add(dir);
  return dir;
}

}  // namespace scanmend::test
