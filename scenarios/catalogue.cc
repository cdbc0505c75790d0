#include "sagat/scenarios/catalogue.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "sagat/common/error.h"

namespace sagat::scenarios {

std::vector<std::string> ListObjectFiles(const std::string& objects_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(objects_dir, ec)) ThrowInputError(objects_dir, "", "no such object folder");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(objects_dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string ResolveObjectFile(const std::string& name_or_path, const std::string& objects_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const fs::path candidate = fs::path(objects_dir) / (name_or_path + ".yaml");
  if (fs::is_regular_file(candidate, ec)) return candidate.string();
  std::string names;
  if (fs::is_directory(objects_dir, ec)) {
    for (const std::string& f : ListObjectFiles(objects_dir)) {
      names += (names.empty() ? "" : ", ") + fs::path(f).stem().string();
    }
  }
  ThrowInputError("", "--object",
                  "'" + name_or_path + "' is neither a file nor an object of the catalogue " +
                      objects_dir + " (" + (names.empty() ? "empty" : names) + ")");
}

TaskSpec ResolveTask(const std::string& name_or_path, const std::string& tasks_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return LoadTaskSpec(name_or_path);
  const fs::path candidate = fs::path(tasks_dir) / (name_or_path + ".yaml");
  if (fs::is_regular_file(candidate, ec)) return LoadTaskSpec(candidate.string());
  if (name_or_path == "pour") return DefaultPourTask();
  std::string list;
  for (const auto& t : KnownTasks()) list += (list.empty() ? "" : ", ") + t;
  ThrowInputError("", "--task",
                  "'" + name_or_path + "' is neither a task file nor a task of " + tasks_dir +
                      " (" + list + ")");
}

std::string ScenariosDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("SAGAT_SCENARIOS_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = program.parent_path().parent_path() / "share/sagat/scenarios";
    if (fs::is_directory(beside / "objects", ec)) return beside.string();
  }
  if (fs::is_directory(fs::path(SAGAT_SCENARIOS_DIR) / "objects", ec)) return SAGAT_SCENARIOS_DIR;
  return SAGAT_INSTALLED_SCENARIOS_DIR;
}

std::shared_ptr<const ObjectModel> LoadCatalogueObject(const std::string& name_or_path) {
  return LoadObject(ResolveObjectFile(name_or_path, ScenariosDir() + "/objects"));
}

TaskSpec LoadCatalogueTask(const std::string& name_or_path) {
  return ResolveTask(name_or_path, ScenariosDir() + "/tasks");
}

CatalogueEntry DescribeObject(const ObjectModel& model) {
  const ObjectSpec& s = model.spec;
  CatalogueEntry e;
  e.name = s.name;
  e.file = s.file;
  e.description = s.description;
  if (s.shape == ObjectSpec::Shape::kCup) {
    e.shape = "cup";
    if (s.cup.has_handle) e.shape += " + handle";
    if (s.cup.has_bar) e.shape += " + bar";
    if (s.cup.has_stem) e.shape += " + stem";
    if (s.cup.has_neck) e.shape += " + neck";
    if (s.cup.has_spout) e.shape += " + spout";
  } else {
    e.shape = "mesh";
  }
  e.shape += " (" + std::to_string(model.geometry.collision.size()) + " boxes)";
  e.mass = model.mass.mass;
  e.cavity_volume = model.geometry.cavity.empty() ? 0.0 : model.geometry.cavity.CalcVolume();
  for (const ObjectPart& p : s.parts) e.parts.push_back(p.name);
  return e;
}

std::string FormatBox(const OrientedBox& box) {
  const Eigen::Vector3d c = 100 * box.X_OB.translation();
  const Eigen::Vector3d h = 100 * box.half_size;
  char text[160];
  std::snprintf(text, sizeof(text), "centre (%.1f, %.1f, %.1f) cm, half (%.1f, %.1f, %.1f) cm",
                c.x(), c.y(), c.z(), h.x(), h.y(), h.z());
  std::string out = text;
  const double angle = Eigen::AngleAxisd(box.X_OB.rotation()).angle();
  if (angle > 1e-6) {
    std::snprintf(text, sizeof(text), ", turned %.0f deg", angle * 180 / M_PI);
    out += text;
  }
  return out;
}

}  // namespace sagat::scenarios
