#pragma once
/// @file
/// Error handling in three tiers (see the README's Design section):
///  1. bad caller input, configuration or files: throw sagat::InputError (SAGAT_THROW_UNLESS);
///  2. broken internal invariants: SAGAT_DEMAND aborts, always on; SAGAT_ASSERT in debug only;
///  3. expected per-candidate outcomes: a status value in the result, never an exception.

#include <sstream>
#include <stdexcept>
#include <string>

namespace sagat {

/// Thrown for bad input: a file, a field or a value that cannot be used. The message names
/// the file (when there is one), the field and the offending value.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Builds an InputError message "FILE: field 'FIELD': DETAIL" (file part omitted when empty).
std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& detail);

/// Throws InputError with FormatInputError(file, field, detail).
[[noreturn]] void ThrowInputError(const std::string& file, const std::string& field,
                                  const std::string& detail);

namespace internal {
[[noreturn]] void ThrowUnless(const char* condition, const char* func, const char* file, int line,
                              const std::string& values);
[[noreturn]] void Abort(const char* condition, const char* func, const char* file, int line);
}  // namespace internal

}  // namespace sagat

/// Throws sagat::InputError unless `cond` holds; the message shows the condition and the
/// value of `value`, e.g. SAGAT_THROW_UNLESS(mass > 0, mass).
#define SAGAT_THROW_UNLESS(cond, value)                                                         \
  do {                                                                                          \
    if (!(cond)) {                                                                              \
      std::ostringstream sagat_values_;                                                         \
      sagat_values_ << #value << " = " << (value);                                              \
      ::sagat::internal::ThrowUnless(#cond, __func__, __FILE__, __LINE__, sagat_values_.str()); \
    }                                                                                           \
  } while (0)

/// Aborts with a message unless `cond` holds. Always on: for broken internal invariants.
#define SAGAT_DEMAND(cond)                                                      \
  do {                                                                          \
    if (!(cond)) ::sagat::internal::Abort(#cond, __func__, __FILE__, __LINE__); \
  } while (0)

#ifdef NDEBUG
#define SAGAT_ASSERT(cond) \
  do {                     \
  } while (0)
#else
#define SAGAT_ASSERT(cond) SAGAT_DEMAND(cond)
#endif
