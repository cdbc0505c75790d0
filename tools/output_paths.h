#pragma once
// Every command creates the folders its outputs go to before it simulates anything, so that a
// path that cannot be written is refused at once, not after minutes of rollouts.

#include <filesystem>
#include <initializer_list>
#include <string>

#include "sagat/common/atomic_file.h"

namespace sagat::tools {

// Creates the parent folder of each output file ("" entries are skipped).
// @throws InputError naming a folder that cannot be created.
inline void CreateOutputFolders(std::initializer_list<std::string> files) {
  for (const std::string& file : files) {
    if (file.empty()) continue;
    const std::filesystem::path folder = std::filesystem::path(file).parent_path();
    if (!folder.empty()) EnsureDirectory(folder.string());
  }
}

// Creates each output folder ("" entries are skipped). @throws InputError as above.
inline void CreateOutputFolderTrees(std::initializer_list<std::string> folders) {
  for (const std::string& folder : folders) {
    if (!folder.empty()) EnsureDirectory(folder);
  }
}

}  // namespace sagat::tools
