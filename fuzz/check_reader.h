#pragma once
// The property every reader's fuzzer checks: any input either gives a valid cloud of finite
// points or throws InputError with one line that starts with the file's name; any other
// exception, crash, leak or sanitizer report is a bug (a trap makes libFuzzer keep the input).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "scanmend/core/error.h"
#include "scanmend/io/read_options.h"

namespace scanmend::fuzz {

/// Runs `read(bytes, name, options)` on the input and traps when the property fails.
template <class Reader>
int check_reader(Reader read, std::span<const std::uint8_t> bytes, const std::string& name) {
  ReadOptions options;
  options.max_points = 1'000'000;  // keeps allocations bounded for the fuzzer's memory limit
  try {
    const ReadResult r = read(bytes, name, options);
    r.cloud.validate();
    if (r.cloud.empty()) __builtin_trap();
    for (const auto& p : r.cloud.positions)
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) __builtin_trap();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.rfind(name + ": ", 0) != 0 || message.size() <= name.size() + 2 ||
        message.find('\n') != std::string::npos)
      __builtin_trap();
  }
  return 0;
}

}  // namespace scanmend::fuzz
