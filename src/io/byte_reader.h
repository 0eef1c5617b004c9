#pragma once
// A bounds-checked cursor over the bytes of one input file, shared by every reader of the io
// module (PLY, PCD, OFF, OBJ, XYZ). Every read either succeeds or throws InputError with a
// one-line message "<name>: <problem>", so that a malformed or truncated file can never make a
// reader run past the end of its buffer or allocate from an unchecked count.
//
// Usage:
//   ByteReader in(bytes, name);
//   std::string_view line;
//   while (in.next_line(line)) { ... }          // text: '\n' or "\r\n" line endings
//   float v = in.read<float>(Endian::Little);   // binary: throws "truncated data" at the end
//   in.require_records(count, record_size, "vertex");  // checked 64-bit count × size
//   double d = parse_number<double>(token, in, "x of vertex 3");  // std::from_chars, strict
//
// Header-only so that each reader inlines the hot paths.

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "scanmend/core/error.h"

namespace scanmend::io_detail {

enum class Endian { Little, Big };

/// True when values stored with `endian` must be byte-swapped on this machine.
constexpr bool needs_swap(Endian endian) {
  return (endian == Endian::Big) != (std::endian::native == std::endian::big);
}

/// Reverses the bytes of an arithmetic value (integers and IEEE floats).
template <class T>
T byte_swap(T value) {
  static_assert(std::is_arithmetic_v<T>);
  if constexpr (sizeof(T) == 1) {
    return value;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U bits;
    std::memcpy(&bits, &value, sizeof(T));
    if constexpr (sizeof(T) == 2)
      bits = __builtin_bswap16(bits);
    else if constexpr (sizeof(T) == 4)
      bits = __builtin_bswap32(bits);
    else
      bits = __builtin_bswap64(bits);
    std::memcpy(&value, &bits, sizeof(T));
    return value;
  }
}

/// Loads a T from unaligned memory, swapping bytes when `Swap`.
template <class T, bool Swap>
inline T load_unaligned(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  if constexpr (Swap) value = byte_swap(value);
  return value;
}

/// `text` made safe for a one-line error message: control and non-ASCII bytes become '?', and
/// long text is cut to `max_length` characters with "...".
inline std::string printable(std::string_view text, std::size_t max_length = 40) {
  std::string out;
  for (char c : text.substr(0, max_length)) {
    const auto u = static_cast<unsigned char>(c);
    out.push_back(u >= 0x20 && u < 0x7f ? c : '?');
  }
  if (text.size() > max_length) out += "...";
  return out;
}

/// a × b, or false when the product overflows 64 bits.
inline bool checked_multiply(std::uint64_t a, std::uint64_t b, std::uint64_t& product) {
  return !__builtin_mul_overflow(a, b, &product);
}

/// Splits off the next token of `text` separated by spaces, tabs or '\r'/'\n'; returns false
/// when only whitespace is left. `text` is advanced past the token.
inline bool next_token(std::string_view& text, std::string_view& token) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n' ||
                   text[i] == '\f' || text[i] == '\v'))
    ++i;
  if (i == n) {
    text = {};
    return false;
  }
  std::size_t j = i;
  while (j < n && !(text[j] == ' ' || text[j] == '\t' || text[j] == '\r' || text[j] == '\n' ||
                    text[j] == '\f' || text[j] == '\v'))
    ++j;
  token = text.substr(i, j - i);
  text.remove_prefix(j);
  return true;
}

class ByteReader {
 public:
  /// `bytes` must outlive the reader; `name` (the file name) starts every error message.
  ByteReader(std::span<const std::uint8_t> bytes, std::string name)
      : data_(bytes.data()), size_(bytes.size()), name_(std::move(name)) {}

  const std::string& name() const { return name_; }
  std::size_t size() const { return size_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  bool at_end() const { return pos_ == size_; }
  /// The unread bytes (valid while the underlying buffer lives).
  const std::uint8_t* cursor() const { return data_ + pos_; }
  std::span<const std::uint8_t> rest() const { return {data_ + pos_, size_ - pos_}; }
  std::string_view rest_as_text() const {
    return {reinterpret_cast<const char*>(data_ + pos_), size_ - pos_};
  }

  /// Throws InputError "<name>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const {
    throw InputError(name_ + ": " + std::string(problem));
  }

  /// Moves the cursor to absolute offset `position` (<= size()).
  void seek(std::size_t position) {
    if (position > size_) fail("truncated data (offset past the end of the file)");
    pos_ = position;
  }
  /// Skips `n` bytes; throws "truncated data" when fewer remain. `what` names the data.
  void skip(std::uint64_t n, std::string_view what = "data") {
    if (n > remaining()) fail_truncated(what);
    pos_ += static_cast<std::size_t>(n);
  }
  /// The next `n` bytes, consumed.
  std::span<const std::uint8_t> take(std::uint64_t n, std::string_view what = "data") {
    if (n > remaining()) fail_truncated(what);
    const std::uint8_t* p = data_ + pos_;
    pos_ += static_cast<std::size_t>(n);
    return {p, static_cast<std::size_t>(n)};
  }

  /// Reads one binary value stored with `endian`.
  template <class T>
  T read(Endian endian, std::string_view what = "data") {
    if (sizeof(T) > remaining()) fail_truncated(what);
    T value;
    std::memcpy(&value, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return needs_swap(endian) ? byte_swap(value) : value;
  }

  /// Checks, before anything is allocated, that `count` records of `record_size` bytes fit in
  /// the unread bytes (64-bit checked arithmetic). `what` names the element in the message.
  void require_records(std::uint64_t count, std::uint64_t record_size,
                       std::string_view what) const {
    std::uint64_t total = 0;
    if (!checked_multiply(count, record_size, total) || total > remaining())
      fail("header declares " + std::to_string(count) + " " + std::string(what) + " records of " +
           std::to_string(record_size) + " bytes but only " + std::to_string(remaining()) +
           " bytes remain");
  }

  /// Reads the next line (without its '\n' or "\r\n"); returns false at the end of the data.
  /// A last line without a terminating '\n' is returned too.
  bool next_line(std::string_view& line) {
    if (pos_ >= size_) return false;
    const char* begin = reinterpret_cast<const char*>(data_ + pos_);
    const void* nl = std::memchr(begin, '\n', size_ - pos_);
    std::size_t length =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : size_ - pos_;
    pos_ += length + (nl ? 1 : 0);
    if (length > 0 && begin[length - 1] == '\r') --length;
    line = {begin, length};
    return true;
  }

 private:
  [[noreturn]] void fail_truncated(std::string_view what) const {
    fail("truncated data: file ends inside " + std::string(what) + " at byte " +
         std::to_string(pos_) + " of " + std::to_string(size_));
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string name_;
};

/// Parses the whole of `token` as a T with std::from_chars (a leading '+' is accepted; for
/// floating point, "nan" and "inf" are accepted and left for the cleaning to drop, and values
/// that underflow are accepted as the nearest representable one). Returns std::errc() on
/// success, std::errc::result_out_of_range when the number does not fit in T, and
/// std::errc::invalid_argument when `token` is not (entirely) a number. Never throws.
template <class T>
std::errc try_parse_number(std::string_view token, T& value) {
  std::string_view t = token;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  if (t.empty()) return std::errc::invalid_argument;
  const char* end = t.data() + t.size();
  std::from_chars_result r;
  if constexpr (std::is_floating_point_v<T>) {
    r = std::from_chars(t.data(), end, value, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range && r.ptr == end) {
      // libstdc++ reports underflow as out of range; a tiny value is a valid coordinate.
      long double wide = 0;
      if (std::from_chars(t.data(), end, wide).ec == std::errc() &&
          std::fabs(wide) < static_cast<long double>(std::numeric_limits<T>::max())) {
        value = static_cast<T>(wide);
        return std::errc();
      }
      return std::errc::result_out_of_range;
    }
  } else {
    r = std::from_chars(t.data(), end, value);
  }
  if (r.ec == std::errc::result_out_of_range) return r.ec;
  if (r.ec != std::errc() || r.ptr != end) return std::errc::invalid_argument;
  return std::errc();
}

/// try_parse_number that throws InputError through `in` naming `what` on failure.
template <class T>
T parse_number(std::string_view token, const ByteReader& in, std::string_view what) {
  T value{};
  const std::errc ec = try_parse_number(token, value);
  if (ec == std::errc::result_out_of_range)
    in.fail("number '" + printable(token) + "' out of range for " + std::string(what));
  if (ec != std::errc())
    in.fail("cannot parse '" + printable(token) + "' as a number for " + std::string(what));
  return value;
}

}  // namespace scanmend::io_detail
