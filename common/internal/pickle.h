#pragma once
/// @file
/// A data-only reader of Python pickles (protocols 2 to 5), enough for what NumPy writes when
/// it saves an object array such as a dict of arrays. It builds values and runs no code: a
/// GLOBAL is kept as its name, REDUCE as a call record (callable, arguments) and BUILD as the
/// state given to it; the caller decides what those mean.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sagat::internal {

/// One value of a pickle. Shared: the memo and the containers refer to the same value.
struct PickleValue {
  enum class Kind {
    kNone,
    kBool,
    kInt,
    kFloat,
    kText,
    kBytes,
    kTuple,
    kList,
    kDict,
    kGlobal,
    kCall
  };
  Kind kind = Kind::kNone;
  int64_t integer = 0;  ///< kBool, kInt
  double real = 0;      ///< kFloat
  std::string text;     ///< kText, kBytes; kGlobal: "module name"
  /// kTuple, kList: the items; kDict: key, value, key, value, ... in insertion order;
  /// kCall: the callable and the argument tuple
  std::vector<std::shared_ptr<PickleValue>> items;
  std::shared_ptr<PickleValue> state;  ///< kCall: what BUILD gave it (null if none)
};
using PickleRef = std::shared_ptr<PickleValue>;

/// Reads the pickle in `bytes`. `file` and `field` name it in errors.
/// @throws InputError naming file, field, the opcode and its offset for an opcode outside the
///   supported set (no code objects, no extension registry, no persistent ids) or a truncated
///   or malformed stream.
PickleRef ReadPickle(const std::string& bytes, const std::string& file, const std::string& field);

}  // namespace sagat::internal
