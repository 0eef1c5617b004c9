// libFuzzer entry for the PCD reader (the property is in check_reader.h).

#include "check_reader.h"
#include "scanmend/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return scanmend::fuzz::check_reader(scanmend::read_pcd_from_memory, {data, size}, "fuzz.pcd");
}
