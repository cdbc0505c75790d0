#pragma once
/// @file
/// The object catalogue: the object files of a folder (scenarios/objects), looked up by name,
/// and task names resolved to task set-ups.

#include <memory>
#include <string>
#include <vector>

#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// The object files (*.yaml) of `objects_dir`, sorted by file name.
/// @throws InputError naming the folder if it does not exist.
std::vector<std::string> ListObjectFiles(const std::string& objects_dir);

/// An existing file path as it is, else `objects_dir/<name>.yaml`.
/// @throws InputError listing the catalogue's names if neither exists.
std::string ResolveObjectFile(const std::string& name_or_path, const std::string& objects_dir);

/// A task set-up: an existing file is read (LoadTaskSpec); a name reads
/// `tasks_dir/<name>.yaml` when it exists; otherwise "pour" gives DefaultPourTask().
/// @throws InputError for anything else.
TaskSpec ResolveTask(const std::string& name_or_path, const std::string& tasks_dir);

/// Where the shipped scenarios live: $SAGAT_SCENARIOS_DIR when set and not empty; else
/// share/sagat/scenarios beside the running program's prefix (an installed `sagat` in
/// PREFIX/bin finds PREFIX/share/sagat/scenarios, wherever the prefix was moved); else the source
/// tree's scenarios/ folder when it exists (a build tree); else the installed prefix's, both
/// compiled in.
std::string ScenariosDir();

/// An object by catalogue name (ScenariosDir()/objects/<name>.yaml) or file, built.
/// @throws InputError as ResolveObjectFile and LoadObject.
std::shared_ptr<const ObjectModel> LoadCatalogueObject(const std::string& name_or_path);

/// A task by name (ScenariosDir()/tasks/<name>.yaml) or file.
/// @throws InputError as ResolveTask.
TaskSpec LoadCatalogueTask(const std::string& name_or_path);

/// One line of the catalogue. Value type.
struct CatalogueEntry {
  std::string name;
  std::string file;
  std::string shape;         ///< e.g. "cup + handle", "mesh (200 boxes)"
  double mass = 0;           ///< kg
  double cavity_volume = 0;  ///< m³
  std::vector<std::string> parts;
  std::string description;
};

/// Describes a built object for listings.
CatalogueEntry DescribeObject(const ObjectModel& model);

/// Text of an oriented box: "centre (x, y, z) cm, half (a, b, c) cm[, turned θ°]".
std::string FormatBox(const OrientedBox& box);

}  // namespace sagat::scenarios
