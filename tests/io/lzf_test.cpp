#include "scanmend/io/lzf.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "support/reader_testing.h"

namespace scanmend {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes bytes_of(const std::string& text) {
  return Bytes(text.begin(), text.end());
}

Bytes compress(const Bytes& in, std::size_t* references = nullptr) {
  return test::lzf_compress(in, references);
}

LzfResult decompress(const Bytes& in, Bytes& out) {
  return lzf_decompress(in, out);
}

TEST(Lzf, LiteralRun) {
  Bytes out(5);
  const auto r = decompress({4, 'h', 'e', 'l', 'l', 'o'}, out);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.size, 5u);
  EXPECT_EQ(out, bytes_of("hello"));
}

TEST(Lzf, HandMadeBackReferences) {
  // "abc", then 6 bytes from 3 back (overlapping its own output), then 1 byte back x 10 (a run).
  const Bytes stream = {2, 'a', 'b', 'c', (4 << 5) | 0, 2, (7 << 5) | 0, 1, 0};
  Bytes out(3 + 6 + 10);
  const auto r = decompress(stream, out);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.size, out.size());
  EXPECT_EQ(out, bytes_of("abcabcabccccccccccc"));
}

TEST(Lzf, LongBackReferenceWithLengthByteAndFarOffset) {
  // 300 literal bytes, then 264 bytes (7 + 255 + 2) copied from 300 back (offset 299 = 0x12b).
  Bytes plain(300);
  for (std::size_t i = 0; i < plain.size(); ++i)
    plain[i] = static_cast<std::uint8_t>(i * 7 + 1);
  Bytes stream;
  for (std::size_t at = 0; at < plain.size(); at += 30) {
    stream.push_back(29);
    stream.insert(stream.end(), plain.begin() + at, plain.begin() + at + 30);
  }
  stream.insert(stream.end(), {(7 << 5) | 0x01, 255, 0x2b});
  Bytes out(300 + 264);
  const auto r = decompress(stream, out);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.size, out.size());
  for (std::size_t i = 0; i < 264; ++i)
    ASSERT_EQ(out[300 + i], plain[i]) << i;
}

TEST(Lzf, RoundTripWithTheTestCompressor) {
  std::mt19937 rng(7);
  Bytes plain;
  for (int block = 0; block < 200; ++block) {
    // Alternating noise and repeats of earlier bytes, as float columns of a scan look.
    for (int k = 0; k < 40; ++k)
      plain.push_back(static_cast<std::uint8_t>(rng()));
    const std::size_t from = plain.size() - 1 - rng() % std::min<std::size_t>(plain.size(), 4000);
    const std::size_t length = 3 + rng() % 400;
    for (std::size_t k = 0; k < length; ++k)
      plain.push_back(plain[from + k]);
  }
  std::size_t references = 0;
  const Bytes packed = compress(plain, &references);
  EXPECT_GT(references, 100u);
  EXPECT_LT(packed.size(), plain.size());
  Bytes out(plain.size());
  const auto r = decompress(packed, out);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.size, plain.size());
  EXPECT_EQ(out, plain);
}

TEST(Lzf, EmptyStream) {
  Bytes out;
  const auto r = decompress({}, out);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.size, 0u);
}

TEST(Lzf, ShortStreamReportsFewerBytes) {
  Bytes out(10);
  const auto r = decompress({1, 'a', 'b'}, out);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.size, 2u);  // the caller compares with the declared size
}

void expect_corrupt(const Bytes& stream, std::size_t out_size, const char* problem) {
  Bytes out(out_size, 0xAA);
  const auto r = decompress(stream, out);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find(problem), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find('\n'), std::string::npos);
  EXPECT_LE(r.size, out_size);
}

TEST(Lzf, CorruptStreamsAreRefused) {
  expect_corrupt({4, 'a', 'b'}, 10, "past the end of the input");
  expect_corrupt({4, 'a', 'b', 'c', 'd', 'e'}, 3, "past the declared size");
  expect_corrupt({0, 'a', (1 << 5) | 0, 1}, 10, "before the start of the output");
  expect_corrupt({(1 << 5) | 0, 0}, 10, "before the start of the output");
  expect_corrupt({2, 'a', 'b', 'c', (1 << 5) | 0x1f, 0xff}, 10, "before the start");
  expect_corrupt({2, 'a', 'b', 'c', (5 << 5) | 0, 2}, 8, "past the declared size");
  expect_corrupt({2, 'a', 'b', 'c', (7 << 5) | 0}, 300, "length byte past the end");
  expect_corrupt({2, 'a', 'b', 'c', (7 << 5) | 0, 3}, 300, "offset byte past the end");
  expect_corrupt({2, 'a', 'b', 'c', (2 << 5) | 0}, 300, "offset byte past the end");
}

}  // namespace
}  // namespace scanmend
