#include "scanmend/render/png.h"

#include <cstring>
#include <string>

#include <png.h>

#include "scanmend/core/error.h"

namespace scanmend {

// libpng's simplified API (png_image_*) reports errors in the struct instead of longjmp-ing
// through C++ frames, and converts every PNG flavour to the requested format on reading.

std::vector<std::uint8_t> encode_png(const Image& image) {
  SCANMEND_CHECK(image.width > 0 && image.height > 0, "cannot encode an empty image as PNG");
  SCANMEND_CHECK(image.rgb.size() == std::size_t(image.width) * std::size_t(image.height) * 3,
                 "image.rgb must hold width * height * 3 bytes");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width);
  png.height = png_uint_32(image.height);
  png.format = PNG_FORMAT_RGB;
  // The bound on the compressed size lets one call do the work (instead of a sizing pass).
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::vector<std::uint8_t> bytes(size);
  const int ok = png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(),
                                           png_int_32(image.width * 3), nullptr);
  if (!ok) {
    const std::string message = png.message;
    png_image_free(&png);
    throw ProcessingError("PNG encoding failed: " + message);
  }
  bytes.resize(size);
  return bytes;
}

Image decode_png(std::span<const std::uint8_t> bytes) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError("not a readable PNG: " + message);
  }
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = int(png.width);
  image.height = int(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), png_int_32(image.width * 3),
                             nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError("PNG decoding failed: " + message);
  }
  return image;
}

}  // namespace scanmend
