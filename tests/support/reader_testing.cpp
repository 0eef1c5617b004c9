#include "support/reader_testing.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "scanmend/core/error.h"

namespace scanmend::test {

std::span<const std::uint8_t> bytes_of(const std::string& text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

std::vector<std::uint8_t> lzf_compress(std::span<const std::uint8_t> in, std::size_t* references) {
  std::vector<std::uint8_t> out;
  std::vector<std::int64_t> table(1 << 14, -1);
  std::size_t literal_start = 0, i = 0;
  auto flush = [&](std::size_t end) {
    while (literal_start < end) {
      const std::size_t run = std::min<std::size_t>(32, end - literal_start);
      out.push_back(static_cast<std::uint8_t>(run - 1));
      out.insert(out.end(), in.begin() + literal_start, in.begin() + literal_start + run);
      literal_start += run;
    }
  };
  if (references) *references = 0;
  while (i < in.size()) {
    std::size_t length = 0, distance = 0;
    if (i + 2 < in.size()) {
      const std::uint32_t h = ((in[i] << 16) | (in[i + 1] << 8) | in[i + 2]) * 2654435761u >> 18;
      const std::int64_t candidate = table[h];
      table[h] = static_cast<std::int64_t>(i);
      if (candidate >= 0 && i - candidate <= 8192) {
        const auto c = static_cast<std::size_t>(candidate);
        while (i + length < in.size() && length < 264 && in[c + length] == in[i + length])
          ++length;
        distance = i - c;
      }
    }
    if (length < 3) {
      ++i;
      continue;
    }
    flush(i);
    const std::size_t offset = distance - 1, code = length - 2;
    out.push_back(static_cast<std::uint8_t>((std::min<std::size_t>(code, 7) << 5) | (offset >> 8)));
    if (code >= 7) out.push_back(static_cast<std::uint8_t>(code - 7));
    out.push_back(static_cast<std::uint8_t>(offset & 0xff));
    if (references) ++*references;
    i += length;
    literal_start = i;
  }
  flush(in.size());
  return out;
}

void expect_input_error(const std::function<void()>& read, const std::string& file,
                        std::initializer_list<const char*> parts, const std::string& what) {
  std::string message;
  try {
    read();
  } catch (const InputError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "no InputError for: " << what;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
  for (const char* part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << message;
}

}  // namespace scanmend::test
