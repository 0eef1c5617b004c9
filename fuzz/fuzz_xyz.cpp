// libFuzzer entry for the XYZ reader (the property is in check_reader.h).

#include "check_reader.h"
#include "scanmend/io/xyz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return scanmend::fuzz::check_reader(scanmend::read_xyz_from_memory, {data, size}, "fuzz.xyz");
}
