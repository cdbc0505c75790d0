#pragma once
// Validators for numeric command-line options. CLI11's PositiveNumber and NonNegativeNumber let
// NaN and infinity through; these refuse them, so that a value given is either used or refused
// (exit 2, naming the option), never replaced by a default.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace sagat::tools {
namespace internal {

// "" if `text` is a finite number ≥ 0 (> 0 unless `allow_zero`), else why not.
inline std::string CheckFiniteNumber(const std::string& text, bool allow_zero) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return "'" + text + "' is not a number";
  if (!std::isfinite(value) || errno == ERANGE) return "'" + text + "' is not a finite number";
  if (value < 0 || (!allow_zero && value == 0))
    return "'" + text + "' must be " + (allow_zero ? "0 or more" : "more than 0");
  return "";
}

}  // namespace internal

/// A finite number > 0.
inline const CLI::Validator kPositive(
    [](std::string& text) { return internal::CheckFiniteNumber(text, false); }, "> 0",
    "FinitePositive");

/// A finite number ≥ 0.
inline const CLI::Validator kNonNegative(
    [](std::string& text) { return internal::CheckFiniteNumber(text, true); }, ">= 0",
    "FiniteNonNegative");

}  // namespace sagat::tools
