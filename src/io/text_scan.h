#pragma once
// Helpers shared by the readers of this half of the io module (XYZ, OFF, OBJ, PCD): loading a
// file with one-line errors, a line scanner that knows its line numbers so that every error says
// "<name>: line N: <problem>", and strict number parsing with std::from_chars.
//
// Internal header (src/io); readers include it next to byte_reader.h.

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "byte_reader.h"
#include "scanmend/core/error.h"
#include "scanmend/core/progress.h"

namespace scanmend::io_detail {

/// The bytes of the file at `path`. Throws InputError "<path>: <problem>" when the file is
/// missing, is a directory (or not a regular file), cannot be read, or is empty.
inline std::vector<std::uint8_t> load_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw InputError(name + ": is a directory");
  if (!std::filesystem::is_regular_file(status)) throw InputError(name + ": not a regular file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(name.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) throw InputError(name + ": cannot open file for reading");
  // The size from the file system is only a hint (the file may change under us); read in chunks
  // until end of file so that a short read can never leave zero-filled bytes.
  std::vector<std::uint8_t> bytes;
  const auto hint = std::filesystem::file_size(path, ec);
  if (!ec) bytes.reserve(static_cast<std::size_t>(hint));
  std::uint8_t chunk[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, file.get());
    bytes.insert(bytes.end(), chunk, chunk + n);
    if (n < sizeof chunk) break;
  }
  if (std::ferror(file.get())) throw InputError(name + ": read error");
  if (bytes.empty()) throw InputError(name + ": empty file");
  return bytes;
}

/// Outcome of parsing one token as a number.
enum class NumberStatus { Ok, NotANumber, OutOfRange };

/// Parses the whole of `token` as a T with std::from_chars. A leading '+' is accepted; for
/// floating point, "nan" and "inf" are accepted (the cleaning drops such points). Hexadecimal
/// floats are not accepted.
template <class T>
NumberStatus parse_token(std::string_view token, T& value) {
  std::string_view t = token;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return NumberStatus::NotANumber;
  const char* end = t.data() + t.size();
  std::from_chars_result r;
  if constexpr (std::is_floating_point_v<T>)
    r = std::from_chars(t.data(), end, value, std::chars_format::general);
  else
    r = std::from_chars(t.data(), end, value);
  if (r.ec == std::errc::result_out_of_range) return NumberStatus::OutOfRange;
  if (r.ec != std::errc() || r.ptr != end) return NumberStatus::NotANumber;
  return NumberStatus::Ok;
}

/// Walks the lines of a text file ('\n' or "\r\n" endings, a UTF-8 byte-order mark skipped) and
/// keeps the 1-based number of the current line for error messages.
class LineScanner {
 public:
  /// `bytes` must outlive the scanner. `name` starts every message; `progress` (may be empty) is
  /// called with `stage` and the fraction of bytes read, at most every 64 Ki lines.
  LineScanner(std::span<const std::uint8_t> bytes, std::string name,
              const ProgressCallback& progress = {}, std::string_view stage = "read")
      : in_(bytes, std::move(name)), progress_(progress), stage_(stage) {
    if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) in_.skip(3);
  }

  const std::string& name() const { return in_.name(); }
  std::uint64_t line_number() const { return line_; }
  ByteReader& reader() { return in_; }

  /// The next raw line (comments kept); false at the end of the data.
  bool next_line(std::string_view& line) {
    if (!in_.next_line(line)) {
      if (progress_ && line_ > 0) progress_(stage_, 1.0);
      return false;
    }
    ++line_;
    if (progress_ && (line_ & 0xFFFF) == 0)
      progress_(stage_, static_cast<double>(in_.position()) / static_cast<double>(in_.size()));
    return true;
  }

  /// The next line with content: a `#` starts a comment that runs to the end of the line; lines
  /// that are blank once the comment is removed are skipped. When `comment` is given, the text
  /// of a whole-line comment seen on the way is appended to it (without the '#').
  bool next_content_line(std::string_view& content, std::vector<std::string>* comments = nullptr) {
    std::string_view line;
    while (next_line(line)) {
      const std::size_t hash = line.find('#');
      std::string_view body = line.substr(0, hash);
      if (!is_blank(body)) {
        content = body;
        return true;
      }
      if (comments && hash != std::string_view::npos && is_blank(line.substr(0, hash)) &&
          comments->size() < kMaxComments)
        comments->push_back(printable(trim(line.substr(hash + 1)), 200));
    }
    return false;
  }

  /// Throws InputError "<name>: line N: <problem>" for the current line.
  [[noreturn]] void fail_line(std::string_view problem) const {
    in_.fail("line " + std::to_string(line_) + ": " + std::string(problem));
  }
  /// Throws InputError "<name>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const { in_.fail(problem); }

  /// `token` as a T, or InputError naming the line and `what` (e.g. "x").
  template <class T>
  T number(std::string_view token, std::string_view what) const {
    T value{};
    switch (parse_token(token, value)) {
      case NumberStatus::Ok:
        return value;
      case NumberStatus::OutOfRange:
        fail_line("number '" + printable(token) + "' out of range for " + std::string(what));
      case NumberStatus::NotANumber:
        break;
    }
    fail_line("cannot parse '" + printable(token) + "' as a number for " + std::string(what));
  }

  static bool is_blank(std::string_view text) {
    for (char c : text)
      if (!(c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v')) return false;
    return true;
  }
  static std::string_view trim(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
      text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
      text.remove_suffix(1);
    return text;
  }

  /// Whole-line comments kept per file (enough for any real header, bounded for hostile input).
  static constexpr std::size_t kMaxComments = 1000;

 private:
  ByteReader in_;
  std::uint64_t line_ = 0;
  ProgressCallback progress_;
  std::string_view stage_;
};

/// Splits `line` into whitespace-separated tokens (spaces, tabs), appending to `tokens`.
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::string_view token;
  while (next_token(line, token))
    tokens.push_back(token);
}

/// Colour values are 0..255 (8-bit) or 0..1 (float) and the scale is decided per file: a file is
/// 8-bit when any of its colour values exceeds 1. Returns what to divide the values by.
inline float colour_divisor(float max_value) {
  return max_value > 1.0f ? 255.0f : 1.0f;
}

}  // namespace scanmend::io_detail
