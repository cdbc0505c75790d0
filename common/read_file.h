#pragma once
/// @file
/// Reading a whole file in one piece: the one place sagat does it, with one error handling
/// (its counterpart for writing is atomic_file.h).

#include <string>

namespace sagat {

/// The bytes of the file at `path` (binary: no newline translation).
/// @param[in] what what the file is, for messages, e.g. "policy file".
/// @throws InputError "PATH: cannot open WHAT" if it cannot be opened, and
///   "PATH: cannot read WHAT" if reading it fails.
std::string ReadWholeFile(const std::string& path, const std::string& what);

}  // namespace sagat
