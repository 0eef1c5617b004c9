#pragma once
// Shared by the reader tests: text as bytes, the tests' own LZF encoder (for the LZF decoder and
// PCD binary_compressed), and the rule every bad-input message must follow (one line, starting
// with the file's name, naming the problem).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace scanmend::test {

/// The bytes of `text` (a view: `text` must outlive it).
std::span<const std::uint8_t> bytes_of(const std::string& text);

/// A small greedy LZF compressor (one hash slot per 3-byte prefix) producing liblzf's chunk
/// layout: literal runs of up to 32 bytes and back-references of 3..264 bytes at distances
/// 1..8192. `references`, when given, receives the number of back-references emitted.
std::vector<std::uint8_t> lzf_compress(std::span<const std::uint8_t> in,
                                       std::size_t* references = nullptr);

/// Runs `read` and expects an InputError whose message is one line, starts with "<file>: " and
/// contains each of `parts`. `what` describes the input in the failure message.
void expect_input_error(const std::function<void()>& read, const std::string& file,
                        std::initializer_list<const char*> parts, const std::string& what = {});

}  // namespace scanmend::test
