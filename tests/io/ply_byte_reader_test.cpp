// The bounds-checked cursor shared by every reader (src/io/byte_reader.h).

#include "io/byte_reader.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/reader_testing.h"

namespace scanmend::io_detail {
namespace {

using ::scanmend::test::bytes_of;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ByteReader, LinesWithLfCrLfAndNoFinalNewline) {
  const std::string text = "ply\r\nformat ascii 1.0\n\nlast";
  ByteReader in(bytes_of(text), "a.ply");
  std::string_view line;
  std::vector<std::string> lines;
  while (in.next_line(line))
    lines.emplace_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"ply", "format ascii 1.0", "", "last"}));
  EXPECT_TRUE(in.at_end());
}

TEST(ByteReader, BinaryValuesInBothByteOrders) {
  const std::vector<std::uint8_t> data = {0x01, 0x02, 0x03, 0x04, 0x3f, 0x80, 0x00, 0x00};
  ByteReader in(data, "b.ply");
  EXPECT_EQ(in.read<std::uint16_t>(Endian::Little), 0x0201);
  EXPECT_EQ(in.read<std::uint16_t>(Endian::Big), 0x0304);
  EXPECT_EQ(in.read<float>(Endian::Big), 1.0f);
  EXPECT_TRUE(in.at_end());
  EXPECT_EQ(error_of([&] { in.read<std::uint8_t>(Endian::Little, "vertex 3"); }),
            "b.ply: truncated data: file ends inside vertex 3 at byte 8 of 8");
}

TEST(ByteReader, SkipTakeAndSeekAreBounded) {
  const std::vector<std::uint8_t> data(10, 7);
  ByteReader in(data, "c.bin");
  in.skip(4);
  EXPECT_EQ(in.take(3).size(), 3u);
  EXPECT_EQ(in.remaining(), 3u);
  EXPECT_THROW(in.skip(4), InputError);
  EXPECT_THROW(in.take(~std::uint64_t{0}), InputError);
  EXPECT_THROW(in.seek(11), InputError);
  in.seek(10);
  EXPECT_TRUE(in.at_end());
}

TEST(ByteReader, RequireRecordsUsesChecked64BitArithmetic) {
  const std::vector<std::uint8_t> data(120);
  ByteReader in(data, "d.ply");
  EXPECT_NO_THROW(in.require_records(10, 12, "vertex"));
  EXPECT_THROW(in.require_records(11, 12, "vertex"), InputError);
  // 2^62 × 8 wraps to 0 in 64 bits: must still be refused.
  EXPECT_THROW(in.require_records(std::uint64_t(1) << 62, 8, "vertex"), InputError);
  std::uint64_t p = 0;
  EXPECT_FALSE(checked_multiply(std::uint64_t(1) << 32, std::uint64_t(1) << 32, p));
  EXPECT_TRUE(checked_multiply(3, 4, p));
  EXPECT_EQ(p, 12u);
}

TEST(ByteReader, ParseNumberIsStrict) {
  const std::vector<std::uint8_t> none;
  ByteReader in(none, "e.xyz");
  EXPECT_EQ(parse_number<int>("-42", in, "x"), -42);
  EXPECT_EQ(parse_number<int>("+42", in, "x"), 42);
  EXPECT_EQ(parse_number<double>("1.5e3", in, "x"), 1500.0);
  EXPECT_EQ(parse_number<float>("1e-50", in, "x"),
            0.0f);  // underflow is a tiny value, not an error
  EXPECT_TRUE(std::isnan(parse_number<float>("nan", in, "x")));
  EXPECT_TRUE(std::isinf(parse_number<double>("-inf", in, "x")));
  EXPECT_EQ(error_of([&] { parse_number<std::uint8_t>("256", in, "red"); }),
            "e.xyz: number '256' out of range for red");
  EXPECT_EQ(error_of([&] { parse_number<float>("1e39", in, "x"); }),
            "e.xyz: number '1e39' out of range for x");
  EXPECT_EQ(error_of([&] { parse_number<int>("1.5", in, "count"); }),
            "e.xyz: cannot parse '1.5' as a number for count");
  EXPECT_EQ(error_of([&] { parse_number<double>("1,5", in, "x"); }),
            "e.xyz: cannot parse '1,5' as a number for x");
  EXPECT_THROW(parse_number<double>("", in, "x"), InputError);
  EXPECT_THROW(parse_number<double>("+", in, "x"), InputError);
  EXPECT_THROW(parse_number<unsigned>("-1", in, "x"), InputError);
  EXPECT_THROW(parse_number<double>("+-1", in, "x"), InputError);
}

TEST(ByteReader, TokensAndPrintable) {
  std::string_view text = "  a\tbb\r\n ccc ";
  std::string_view token;
  std::vector<std::string> tokens;
  while (next_token(text, token))
    tokens.emplace_back(token);
  EXPECT_EQ(tokens, (std::vector<std::string>{"a", "bb", "ccc"}));
  EXPECT_EQ(printable(std::string("a\nb\x01\xff", 5)), "a?b??");
  EXPECT_EQ(printable(std::string(50, 'x'), 10), "xxxxxxxxxx...");
}

}  // namespace
}  // namespace scanmend::io_detail
