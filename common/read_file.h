#pragma once
/// @file
/// Reading a whole file in one piece: the one place sagat does it, with one error handling
/// (its counterpart for writing is atomic_file.h).

#include <cstddef>
#include <string>

namespace sagat {

/// The largest input file sagat reads (bytes): 1 GiB.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

/// The bytes of the file at `path` (binary: no newline translation).
/// @param[in] what what the file is, for messages, e.g. "policy file".
/// @throws InputError naming the file if it does not exist, is not a regular file (a folder, a
///   device such as /dev/zero, a pipe: refused before reading), is larger than
///   kMaxInputFileBytes, or cannot be opened or read.
std::string ReadWholeFile(const std::string& path, const std::string& what);

/// ReadWholeFile of a text file people write (YAML, CSV): also refuses bytes that are not UTF-8.
/// @throws InputError naming the file and the line of the first bad byte.
std::string ReadTextFile(const std::string& path, const std::string& what);

/// The offset of the first byte of `text` that is not part of well-formed UTF-8 (overlong forms,
/// surrogates and code points past U+10FFFF included), or std::string::npos.
std::size_t FindInvalidUtf8(const std::string& text);

}  // namespace sagat
