// libFuzzer entry for the OBJ reader: any input must either give a valid cloud of finite points or
// throw InputError with one line naming the file; any other exception, crash, leak or sanitizer
// report is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "scanmend/core/error.h"
#include "scanmend/io/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string name = "fuzz.obj";
  scanmend::ReadOptions options;
  options.max_points = 1'000'000;  // keeps allocations bounded for the fuzzer's memory limit
  try {
    const scanmend::ReadResult r = scanmend::read_obj_from_memory({data, size}, name, options);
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
