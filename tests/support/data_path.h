#pragma once
// Where tests find real scans: $SCANMEND_DATA, else the build's default (../shared/data next to
// the repository). A test that needs a scan calls SCANMEND_REQUIRE_DATA, which skips the test
// with a message naming the missing file when the data is absent.

#include <filesystem>
#include <optional>
#include <string>

namespace scanmend::test {

/// The data folder in use (may not exist).
std::filesystem::path data_dir();
/// Path of `name` in the data folder, or nullopt when it is not there.
std::optional<std::filesystem::path> data_file(const std::string& name);
/// The folder of small test assets shipped in tests/assets.
std::filesystem::path assets_dir();
/// A fresh empty temporary folder for one test, removed when the test process exits normally.
std::filesystem::path temp_dir(const std::string& tag);

}  // namespace scanmend::test

#define SCANMEND_REQUIRE_DATA(var, name)                                                       \
  const auto var##_opt = ::scanmend::test::data_file(name);                                    \
  if (!var##_opt)                                                                              \
    GTEST_SKIP() << "real-scan data not found: " << (name) << " (looked in "                   \
                 << ::scanmend::test::data_dir() << "; set SCANMEND_DATA to the data folder)"; \
  const std::filesystem::path var = *var##_opt
