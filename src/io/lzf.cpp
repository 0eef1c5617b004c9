#include "scanmend/io/lzf.h"

#include <cstring>
#include <string>

namespace scanmend {

// The chunk layout follows liblzf's lzf_d.c (ctrl byte, optional length byte, offset byte), which
// is what PCL writes; unlike lzf_d.c every bound is checked unconditionally, since the input is
// untrusted.
LzfResult lzf_decompress(std::span<const std::uint8_t> compressed, std::span<std::uint8_t> out) {
  LzfResult result;
  const std::uint8_t* ip = compressed.data();
  const std::uint8_t* const in_end = ip + compressed.size();
  std::uint8_t* const out_begin = out.data();
  std::uint8_t* op = out_begin;
  std::uint8_t* const out_end = out_begin + out.size();
  auto fail = [&](const std::string& problem) {
    result.size = static_cast<std::size_t>(op - out_begin);
    result.error = "LZF data corrupt at input byte " +
                   std::to_string(static_cast<std::size_t>(ip - compressed.data())) + ": " +
                   problem;
    return result;
  };

  while (ip < in_end) {
    const std::size_t chunk_start = static_cast<std::size_t>(op - out_begin);
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t length = ctrl + 1;
      if (length > static_cast<std::size_t>(in_end - ip))
        return fail("literal run of " + std::to_string(length) +
                    " bytes past the end of the input");
      if (length > static_cast<std::size_t>(out_end - op))
        return fail("literal run writes past the declared size of " + std::to_string(out.size()) +
                    " bytes");
      std::memcpy(op, ip, length);
      ip += length;
      op += length;
    } else {
      std::size_t length = ctrl >> 5;
      if (length == 7) {
        if (ip == in_end) return fail("back-reference length byte past the end of the input");
        length += *ip++;
      }
      if (ip == in_end) return fail("back-reference offset byte past the end of the input");
      const std::size_t distance = ((static_cast<std::size_t>(ctrl & 0x1f) << 8) | *ip++) + 1;
      length += 2;
      if (distance > chunk_start)
        return fail("back-reference " + std::to_string(distance) +
                    " bytes back points before the start of the output (at output byte " +
                    std::to_string(chunk_start) + ")");
      if (length > static_cast<std::size_t>(out_end - op))
        return fail("back-reference writes past the declared size of " +
                    std::to_string(out.size()) + " bytes");
      // Byte by byte: a reference may overlap the bytes it produces (distance < length repeats
      // a pattern), which memcpy and memmove would not reproduce.
      const std::uint8_t* ref = op - distance;
      for (std::size_t k = 0; k < length; ++k)
        op[k] = ref[k];
      op += length;
    }
  }
  result.size = static_cast<std::size_t>(op - out_begin);
  return result;
}

}  // namespace scanmend
