#include "scanmend/core/error.h"

#include <sstream>

namespace scanmend::detail {

void throw_precondition(const char* file, int line, const char* expr, const std::string& message) {
  std::ostringstream out;
  out << message << " (" << file << ":" << line << ": " << expr << ")";
  throw PreconditionError(out.str());
}

}  // namespace scanmend::detail
