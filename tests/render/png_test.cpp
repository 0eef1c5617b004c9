#include "scanmend/render/png.h"

#include <gtest/gtest.h>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

Image gradient(int w, int h) {
  Image image = make_image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = std::uint8_t(x * 7 + y), p[1] = std::uint8_t(y * 13), p[2] = std::uint8_t(x ^ y);
    }
  return image;
}

TEST(Png, RoundTripKeepsEveryByte) {
  const Image image = gradient(37, 23);
  const std::vector<std::uint8_t> bytes = encode_png(image);
  ASSERT_GT(bytes.size(), 8u);
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, bytes.begin()));
  const Image back = decode_png(bytes);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(encode_png(image), bytes);  // deterministic
}

TEST(Png, RejectsGarbageAndEmptyImages) {
  const std::vector<std::uint8_t> garbage = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_THROW(decode_png(garbage), InputError);
  std::vector<std::uint8_t> truncated = encode_png(gradient(16, 16));
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(decode_png(truncated), InputError);
  EXPECT_THROW(encode_png(Image{}), PreconditionError);
  Image bad = make_image(4, 4);
  bad.rgb.pop_back();
  EXPECT_THROW(encode_png(bad), PreconditionError);
}

}  // namespace
}  // namespace scanmend
