// libFuzzer entry for the PLY reader: any input must either parse or throw InputError; every
// other exception, crash, leak or sanitizer report is a bug.

#include <cstddef>
#include <cstdint>

#include "scanmend/core/error.h"
#include "scanmend/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  scanmend::ReadOptions options;
  options.max_points = 1'000'000;  // keeps allocations bounded for the fuzzer's memory limit
  try {
    const scanmend::ReadResult r =
        scanmend::read_ply_from_memory({data, size}, "fuzz.ply", options);
    r.cloud.validate();
  } catch (const scanmend::InputError&) {
  }
  return 0;
}
