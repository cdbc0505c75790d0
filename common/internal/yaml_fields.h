#pragma once
// Reading typed fields from YAML with errors that name the file, the field path and the value
// (e.g. "arm.yaml: field 'joints[2].d': expected a number, got 'far'"). The one YAML field
// reader of sagat: object, task, grasp, camera and render scene files (scenarios), arm files
// (kinematics) and experiment configurations (experiments) read through it; its JSON
// counterpart is json_reader.h. Not API: it carries yaml-cpp types, and its users link
// yaml-cpp.

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/common/pose.h"

namespace sagat::internal {

// A YAML node together with where it came from (file and field path), for error messages.
// A value type; cheap to copy (yaml-cpp nodes share their data).
class YamlFields {
 public:
  YamlFields(YAML::Node node, std::string file, std::string path = "")
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // Loads a YAML file whose top level is a mapping; `what` names it in messages ("file",
  // "render scene file"). @throws InputError if it cannot be opened, parsed or is no mapping.
  static YamlFields Load(const std::string& file, const std::string& what = "file");
  // Parses YAML text that came from `file`, as the field `path` of it (any top level).
  // @throws InputError if it is not valid YAML.
  static YamlFields Parse(const std::string& text, const std::string& file,
                          const std::string& path = "");

  // navigation
  bool Has(const std::string& key) const;                       // a mapping with `key` set
  YamlFields Child(const std::string& key) const;               // @throws InputError if missing
  std::vector<YamlFields> Items(const std::string& key) const;  // a list, possibly empty
  std::vector<YamlFields> Elements() const;  // this node as a list; @throws if it is none

  // typed fields of this mapping: required (@throws InputError if missing) or with a fallback
  double Double(const std::string& key) const;  // finite
  double Double(const std::string& key, double fallback) const;
  double Positive(const std::string& key) const;
  double Positive(const std::string& key, double fallback) const;
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  Eigen::Vector3d Vector3(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  // A list of `size` finite numbers (any length if size < 0).
  Eigen::VectorXd Numbers(const std::string& key, int size) const;
  // A pose written as {position: [x, y, z], orientation: [qx, qy, qz, qw]} (orientation
  // optional: identity).
  Pose ReadPose(const std::string& key) const;
  Pose ReadPose(const std::string& key, const Pose& fallback) const;

  // this node's own value
  double AsDouble() const;
  Eigen::VectorXd AsNumbers(int size) const;
  std::string AsString() const;
  Pose AsPose() const;  // this mapping's position and optional orientation

  // Throws InputError for the field `key` of this node ("" for this node itself).
  [[noreturn]] void Fail(const std::string& key, const std::string& detail) const;
  // Refuses a node that is not a mapping, and keys not in `known` (typos must not pass
  // silently).
  void RejectUnknown(const std::vector<std::string>& known) const;

  // "path.key" ("key" at the top, the path itself for "").
  std::string FieldPath(const std::string& key) const;
  // This node's value as written, quoted, for messages: 'far', '[0, 0]'.
  std::string Text() const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_, path_;
};

// Reads the listed fields of `out` (common/fields.h) that this mapping sets; the others keep
// their values. Keys that are neither listed fields nor in `also_known` are refused. A field
// is a number, bool, string, enum (with ParseEnum, as in json_fields.h) or 3-vector.
template <typename T>
void ReadFieldsYaml(const YamlFields& f, T* out, const std::vector<std::string>& also_known = {}) {
  std::vector<std::string> known = FieldNames<T>();
  known.insert(known.end(), also_known.begin(), also_known.end());
  f.RejectUnknown(known);
  T::VisitFields(*out, [&](const char* name, auto& v) {
    using V = std::decay_t<decltype(v)>;
    if (!f.Has(name)) return;
    if constexpr (std::is_same_v<V, bool>) {
      v = f.Bool(name, v);
    } else if constexpr (std::is_same_v<V, std::string>) {
      v = f.String(name);
    } else if constexpr (std::is_enum_v<V>) {
      try {
        ParseEnum(f.String(name), &v);
      } catch (const InputError& e) {
        f.Fail(name, e.what());
      }
    } else if constexpr (std::is_same_v<V, Eigen::Vector3d>) {
      v = f.Vector3(name);
    } else if constexpr (std::is_integral_v<V>) {
      v = f.Int(name, v);
    } else {
      static_assert(std::is_floating_point_v<V>, "no YAML spelling for this field type");
      v = f.Double(name);
    }
  });
}

}  // namespace sagat::internal
