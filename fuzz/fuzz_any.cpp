// libFuzzer entry for the format dispatcher read_point_cloud_from_memory (every reader): any input
// must either give a valid cloud of finite points or throw InputError with one line naming the
// file; any other exception, crash, leak or sanitizer report is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "check_reader.h"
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
  return scanmend::fuzz::check_reader(scanmend::read_point_cloud_from_memory, {data, size}, name);
}
