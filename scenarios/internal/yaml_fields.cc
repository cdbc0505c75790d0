#include "scenarios/internal/yaml_fields.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace sagat::scenarios::internal {

Fields Fields::Load(const std::string& file) {
  try {
    YAML::Node node = YAML::LoadFile(file);
    if (!node.IsMap()) ThrowInputError(file, "", "expected a YAML mapping at the top level");
    return Fields(node, file);
  } catch (const YAML::BadFile&) {
    ThrowInputError(file, "", "cannot open file");
  } catch (const YAML::Exception& e) {
    ThrowInputError(file, "", std::string("YAML syntax error: ") + e.what());
  }
}

std::string Fields::FieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Fields::Fail(const std::string& key, const std::string& detail) const {
  ThrowInputError(file_, FieldPath(key), detail);
}

bool Fields::Has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

Fields Fields::Child(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing");
  return Fields(node_[key], file_, FieldPath(key));
}

std::vector<Fields> Fields::Items(const std::string& key) const {
  std::vector<Fields> items;
  if (!Has(key)) return items;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) Fail(key, "expected a list");
  for (size_t i = 0; i < list.size(); ++i) {
    items.emplace_back(list[i], file_, FieldPath(key) + "[" + std::to_string(i) + "]");
  }
  return items;
}

double Fields::Double(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing");
  const YAML::Node n = node_[key];
  double value = 0;
  try {
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a non-scalar")) + "'");
  }
  if (!std::isfinite(value)) Fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return value;
}

double Fields::Double(const std::string& key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}

double Fields::Positive(const std::string& key) const {
  const double value = Double(key);
  if (!(value > 0)) {
    std::ostringstream s;
    s << "must be positive, got " << value;
    Fail(key, s.str());
  }
  return value;
}

double Fields::Positive(const std::string& key, double fallback) const {
  return Has(key) ? Positive(key) : fallback;
}

int Fields::Int(const std::string& key, int fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got '" + node_[key].Scalar() + "'");
  }
}

bool Fields::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + node_[key].Scalar() + "'");
  }
}

std::string Fields::String(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing");
  if (!node_[key].IsScalar()) Fail(key, "expected a string");
  return node_[key].Scalar();
}

std::string Fields::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

Eigen::Vector3d Fields::Vector3(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) Fail(key, "expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "element " + std::to_string(i) + " is not a number: '" + n[i].Scalar() + "'");
    }
    if (!std::isfinite(v[i])) Fail(key, "element " + std::to_string(i) + " is not finite");
  }
  return v;
}

Eigen::Vector3d Fields::Vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return Has(key) ? Vector3(key) : fallback;
}

Pose Fields::ReadPose(const std::string& key) const { return Child(key).AsPose(); }

Pose Fields::AsPose() const {
  const Fields& pose = *this;
  const Eigen::Vector3d p = pose.Vector3("position");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (pose.Has("orientation")) {
    const YAML::Node n = pose.node()["orientation"];
    if (!n.IsSequence() || n.size() != 4) {
      pose.Fail("orientation", "expected [qx, qy, qz, qw]");
    }
    double c[4];
    for (int i = 0; i < 4; ++i) {
      try {
        c[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        pose.Fail("orientation", "element " + std::to_string(i) + " is not a number");
      }
    }
    try {
      q = CheckedUnitQuaternion(QuaternionFromXyzw(c[0], c[1], c[2], c[3]), "");
    } catch (const InputError& e) {
      pose.Fail("orientation", e.what());
    }
  }
  return MakePose(p, q);
}

Pose Fields::ReadPose(const std::string& key, const Pose& fallback) const {
  return Has(key) ? ReadPose(key) : fallback;
}

void Fields::RejectUnknown(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    bool found = false;
    for (const auto& k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      Fail(key, "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace sagat::scenarios::internal
