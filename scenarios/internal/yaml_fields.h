#pragma once
// Reading typed fields from YAML with errors that name the file, the field path and the value.

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/pose.h"

namespace sagat::scenarios::internal {

// A YAML node together with where it came from, for error messages.
class Fields {
 public:
  Fields(YAML::Node node, std::string file, std::string path = "")
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // Loads a YAML file. @throws InputError if it cannot be read or parsed.
  static Fields Load(const std::string& file);

  bool Has(const std::string& key) const;
  Fields Child(const std::string& key) const;               // @throws InputError if missing
  std::vector<Fields> Items(const std::string& key) const;  // a sequence, possibly empty

  double Double(const std::string& key) const;  // required, finite
  double Double(const std::string& key, double fallback) const;
  double Positive(const std::string& key) const;
  double Positive(const std::string& key, double fallback) const;
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  Eigen::Vector3d Vector3(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  // A pose written as {position: [x, y, z], orientation: [qx, qy, qz, qw]} (orientation
  // optional: identity).
  Pose ReadPose(const std::string& key) const;
  Pose ReadPose(const std::string& key, const Pose& fallback) const;
  // This node as a pose (position and optional orientation).
  Pose AsPose() const;

  // Throws InputError for the field `key` of this node.
  [[noreturn]] void Fail(const std::string& key, const std::string& detail) const;
  // Refuses keys not in `known` (typos must not pass silently).
  void RejectUnknown(const std::vector<std::string>& known) const;

  const std::string& file() const { return file_; }
  std::string FieldPath(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_, path_;
};

}  // namespace sagat::scenarios::internal
