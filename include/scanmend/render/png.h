#pragma once
// PNG encoding and decoding in memory through libpng's simplified API. Writing to disk is left to
// the caller, so that it can write atomically (scanmend/io/atomic_file.h).

#include <cstdint>
#include <span>
#include <vector>

#include "scanmend/render/image.h"

namespace scanmend {

/// The bytes of an 8-bit RGB PNG of `image` (non-interlaced, no time stamp: the same image
/// always gives the same bytes). Throws PreconditionError for an empty or inconsistent image,
/// ProcessingError when libpng fails.
std::vector<std::uint8_t> encode_png(const Image& image);

/// Decodes any PNG libpng reads (grey, palette, alpha, 16-bit are converted to 8-bit RGB;
/// alpha is composited on black). Throws InputError when the bytes are not a readable PNG.
Image decode_png(std::span<const std::uint8_t> bytes);

}  // namespace scanmend
