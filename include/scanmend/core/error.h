#pragma once
// Error policy (after Open3D's): broken preconditions and unreadable input throw; expected
// outcomes of an algorithm (did not converge, no candidate found) are reported in its result
// struct. The CLI maps each exception type to a documented exit code.

#include <stdexcept>
#include <string>

namespace scanmend {

/// A caller broke a documented precondition (a programming error). Exit code 3 in the CLI.
class PreconditionError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// The input cannot be used: missing, malformed, truncated, or over a configured cap.
/// The message is one line and names the file and the problem. Exit code 2 in the CLI.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A processing step failed on valid input (for example an output could not be written).
/// Exit code 3 in the CLI.
class ProcessingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void throw_precondition(const char* file, int line, const char* expr,
                                     const std::string& message);
}  // namespace detail

}  // namespace scanmend

/// Checks a precondition; on failure throws PreconditionError naming the file and line.
#define SCANMEND_CHECK(cond, message)                                                          \
  do {                                                                                         \
    if (!(cond)) ::scanmend::detail::throw_precondition(__FILE__, __LINE__, #cond, (message)); \
  } while (false)
