#include "sagat/common/error.h"

#include <cstdio>
#include <cstdlib>

namespace sagat {

std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& detail) {
  std::string message;
  if (!file.empty()) message += file + ": ";
  if (!field.empty()) message += "field '" + field + "': ";
  return message + detail;
}

void ThrowInputError(const std::string& file, const std::string& field, const std::string& detail) {
  throw InputError(FormatInputError(file, field, detail));
}

namespace internal {

void ThrowUnless(const char* condition, const char* func, const char* file, int line,
                 const std::string& values) {
  std::ostringstream message;
  message << func << ": requirement '" << condition << "' failed (" << values << ") at " << file
          << ":" << line;
  throw InputError(message.str());
}

void Abort(const char* condition, const char* func, const char* file, int line) {
  std::fprintf(stderr, "sagat: internal invariant '%s' failed in %s at %s:%d\n", condition, func,
               file, line);
  std::abort();
}

}  // namespace internal
}  // namespace sagat
