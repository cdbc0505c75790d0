#pragma once
/// @file
/// Output files that are either complete or absent.

#include <string>

namespace sagat {

/// Writes `contents` to `path` through a temporary file in the same folder, flushed and
/// renamed into place: readers never see a half-written file, and an existing file is only
/// replaced once the new one is complete.
/// @throws InputError naming the path if the folder is missing or not writable, or the disk is
///   full.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Creates a folder and its parents if missing. @throws InputError if that fails.
void EnsureDirectory(const std::string& path);

}  // namespace sagat
