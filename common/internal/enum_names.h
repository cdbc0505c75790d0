#pragma once
// Enums named by a table of (name, value) pairs, in the order messages list them: the name of
// a value, and the value of a name or an InputError "unknown NOUN 'x' (expected a, b or c)"
// naming the field. Not API.

#include <cstddef>
#include <string>
#include <utility>

#include "sagat/common/error.h"

namespace sagat::internal {

template <typename Enum, std::size_t N>
const char* NameOf(Enum value, const std::pair<const char*, Enum> (&names)[N]) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return "?";
}

template <typename Enum, std::size_t N>
Enum ValueOf(const std::string& name, const std::string& field, const char* noun,
             const std::pair<const char*, Enum> (&names)[N]) {
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i].first) return names[i].second;
    expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].first);
  }
  ThrowInputError("", field,
                  "unknown " + std::string(noun) + " '" + name + "' (expected " + expected + ")");
}

}  // namespace sagat::internal
