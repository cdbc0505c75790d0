#include "sagat/common/internal/yaml_fields.h"

#include <cmath>
#include <set>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/common/read_file.h"

namespace sagat::internal {
namespace {

// The field `key` of `parent` as a T, or `fallback` if it is not set.
template <typename T>
T ReadAs(const YamlFields& parent, const std::string& key, T fallback,
         const std::string& expected) {
  if (!parent.Has(key)) return fallback;
  const YamlFields n = parent.Child(key);
  try {
    return n.node().as<T>();
  } catch (const YAML::Exception&) {
    n.Fail("", expected + ", got " + n.Text());
  }
}

}  // namespace

namespace {

// A key given twice in one mapping: yaml-cpp keeps the first and drops the other unread.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& pair : node) {
      const std::string key = pair.first.IsScalar() ? pair.first.Scalar() : YAML::Dump(pair.first);
      const std::string field = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) {
        ThrowInputError(
            file, field,
            "the key is given twice (line " + std::to_string(pair.first.Mark().line + 1) + ")");
      }
      RejectDuplicateKeys(pair.second, file, field);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], file, path + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

YamlFields YamlFields::Load(const std::string& file, const std::string& what) {
  const std::string text = ReadTextFile(file, what);
  try {
    YAML::Node node = YAML::Load(text);
    if (!node.IsMap()) ThrowInputError(file, "", "expected a YAML mapping at the top level");
    RejectDuplicateKeys(node, file, "");
    return YamlFields(node, file);
  } catch (const YAML::Exception& e) {
    ThrowInputError(file, "", std::string("not valid YAML: ") + e.what());
  }
}

YamlFields YamlFields::Parse(const std::string& text, const std::string& file,
                             const std::string& path) {
  try {
    YAML::Node node = YAML::Load(text);
    RejectDuplicateKeys(node, file, path);
    return YamlFields(node, file, path);
  } catch (const YAML::Exception& e) {
    ThrowInputError(file, path, std::string("not valid YAML: ") + e.what());
  }
}

std::string YamlFields::FieldPath(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlFields::Text() const {
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  std::ostringstream out;
  out << "'" << YAML::Dump(node_) << "'";
  return out.str();
}

void YamlFields::Fail(const std::string& key, const std::string& detail) const {
  ThrowInputError(file_, FieldPath(key), detail);
}

bool YamlFields::Has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YamlFields YamlFields::Child(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing");
  return YamlFields(node_[key], file_, FieldPath(key));
}

std::vector<YamlFields> YamlFields::Items(const std::string& key) const {
  if (!Has(key)) return {};
  return Child(key).Elements();
}

std::vector<YamlFields> YamlFields::Elements() const {
  if (!node_.IsSequence()) Fail("", "expected a list");
  std::vector<YamlFields> items;
  for (size_t i = 0; i < node_.size(); ++i) {
    items.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return items;
}

double YamlFields::AsDouble() const {
  double value = 0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail("", "expected a number, got " + Text());
  }
  if (!std::isfinite(value)) Fail("", "expected a finite number, got " + Text());
  return value;
}

double YamlFields::Double(const std::string& key) const { return Child(key).AsDouble(); }

double YamlFields::Double(const std::string& key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}

double YamlFields::Positive(const std::string& key) const {
  const double value = Double(key);
  if (!(value > 0)) {
    std::ostringstream s;
    s << "must be positive, got " << value;
    Fail(key, s.str());
  }
  return value;
}

double YamlFields::Positive(const std::string& key, double fallback) const {
  return Has(key) ? Positive(key) : fallback;
}

int YamlFields::Int(const std::string& key, int fallback) const {
  return ReadAs<int>(*this, key, fallback, "expected an integer");
}

bool YamlFields::Bool(const std::string& key, bool fallback) const {
  return ReadAs<bool>(*this, key, fallback, "expected true or false");
}

std::string YamlFields::AsString() const {
  if (!node_.IsScalar()) Fail("", "expected a string");
  return node_.Scalar();
}

std::string YamlFields::String(const std::string& key) const { return Child(key).AsString(); }

std::string YamlFields::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

Eigen::VectorXd YamlFields::AsNumbers(int size) const {
  if (!node_.IsSequence() || (size >= 0 && static_cast<int>(node_.size()) != size)) {
    Fail("", (size >= 0 ? "expected a list of " + std::to_string(size) + " numbers"
                        : std::string("expected a list of numbers")) +
                 ", got " + Text());
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(node_.size()));
  for (size_t i = 0; i < node_.size(); ++i) {
    const std::string element = "element " + std::to_string(i);
    try {
      v[static_cast<Eigen::Index>(i)] = node_[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail("", element + " is not a number: " + YamlFields(node_[i], file_).Text());
    }
    if (!std::isfinite(v[static_cast<Eigen::Index>(i)])) Fail("", element + " is not finite");
  }
  return v;
}

Eigen::VectorXd YamlFields::Numbers(const std::string& key, int size) const {
  return Child(key).AsNumbers(size);
}

Eigen::Vector3d YamlFields::Vector3(const std::string& key) const { return Numbers(key, 3); }

Eigen::Vector3d YamlFields::Vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return Has(key) ? Vector3(key) : fallback;
}

Pose YamlFields::ReadPose(const std::string& key) const { return Child(key).AsPose(); }

Pose YamlFields::ReadPose(const std::string& key, const Pose& fallback) const {
  return Has(key) ? ReadPose(key) : fallback;
}

Pose YamlFields::AsPose() const {
  const Eigen::Vector3d p = Vector3("position");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (Has("orientation")) {
    const YAML::Node n = node_["orientation"];
    if (!n.IsSequence() || n.size() != 4) Fail("orientation", "expected [qx, qy, qz, qw]");
    double c[4];
    for (int i = 0; i < 4; ++i) {
      try {
        c[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        Fail("orientation", "element " + std::to_string(i) + " is not a number");
      }
    }
    try {
      q = CheckedUnitQuaternion(QuaternionFromXyzw(c[0], c[1], c[2], c[3]), "");
    } catch (const InputError& e) {
      Fail("orientation", e.what());
    }
  }
  return MakePose(p, q);
}

void YamlFields::RejectUnknown(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) Fail("", "expected a mapping, got " + Text());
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

}  // namespace sagat::internal
