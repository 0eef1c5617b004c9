// libFuzzer entry for the format dispatcher read_point_cloud_from_memory (every reader): any input
// must either give a valid cloud of finite points or throw InputError with one line naming the
// file; any other exception, crash, leak or sanitizer report is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "scanmend/core/error.h"
#include "scanmend/io/read_point_cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the name, and so the extension the dispatcher falls back on, so that
  // one corpus explores every format; the rest is the file.
  static const char* const kNames[] = {"fuzz.ply", "fuzz.pcd", "fuzz.off", "fuzz.obj",
                                       "fuzz.xyz", "fuzz.csv", "fuzz.pts", "fuzz.bin"};
  if (size == 0) return 0;
  const std::string name = kNames[data[0] % (sizeof kNames / sizeof kNames[0])];
  ++data;
  --size;
  scanmend::ReadOptions options;
  options.max_points = 1'000'000;  // keeps allocations bounded for the fuzzer's memory limit
  try {
    const scanmend::ReadResult r =
        scanmend::read_point_cloud_from_memory({data, size}, name, options);
    r.cloud.validate();
    if (r.cloud.empty()) __builtin_trap();
    for (const auto& p : r.cloud.positions)
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) __builtin_trap();
  } catch (const scanmend::InputError& e) {
    const std::string message = e.what();
    if (message.rfind(name + ": ", 0) != 0 || message.size() <= name.size() + 2 ||
        message.find('\n') != std::string::npos)
      __builtin_trap();
  }
  return 0;
}
