#pragma once
// LZF decompression (the format of Marc Lehmann's liblzf, used by PCL's binary_compressed PCD).

#include <cstdint>
#include <span>
#include <string>

namespace scanmend {

struct LzfResult {
  std::size_t size = 0;  ///< bytes written to the output
  std::string error;     ///< empty on success, else the first problem found (one line)
  bool ok() const { return error.empty(); }
};

/// Decompresses `compressed` into `out`, never reading or writing outside either span.
///
/// The stream is a sequence of chunks, each starting with a control byte c:
///   c < 32:   a literal run of c + 1 bytes that follow;
///   c >= 32:  a back-reference of length (c >> 5) + 2 (when c >> 5 == 7, one more byte adds to
///             the length) to offset ((c & 31) << 8) + next byte + 1 before the output position.
/// Every literal run must fit in the input, every back-reference must point inside the bytes
/// already written, and no chunk may write past the end of `out` (the size the caller declared);
/// the first violation stops decompression and is reported in `error`.
///
/// @param[in] compressed  the LZF stream.
/// @param[out] out        the destination, sized to the declared uncompressed size.
/// @return bytes written (all of `out` when the stream is consistent with the declared size;
///   callers must check `size == out.size()`), or the error.
LzfResult lzf_decompress(std::span<const std::uint8_t> compressed, std::span<std::uint8_t> out);

}  // namespace scanmend
