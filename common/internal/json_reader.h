#pragma once
// Reading typed fields from parsed JSON with errors that name the file, the field path and the
// value (e.g. "lib.json: field 'tasks.pour.threshold.delta': expected a number, got \"x\"").
// Shared by the policy (dmp) and library (assessment) readers; not API.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sagat/common/error.h"

namespace sagat::internal {

using json = nlohmann::json;

// "parent.key", or "key" at the top.
inline std::string JoinField(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// Parses JSON text read from `file` (`field` says where in it, e.g. "line 3", or ""). A syntax
// error, invalid UTF-8, a number beyond double's range (1e400) and a key given twice in one
// object are InputErrors naming the file (and the key): nlohmann keeps the last of two equal
// keys, which would drop data without a word.
inline json ParseJson(const std::string& text, const std::string& file,
                      const std::string& field = "") {
  std::vector<std::set<std::string>> keys;  // of each open object
  std::string duplicate;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
    } else if (event == json::parse_event_t::object_end && !keys.empty()) {
      keys.pop_back();
    } else if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string key = parsed.get<std::string>();
      if (!keys.back().insert(key).second && duplicate.empty()) duplicate = key;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text, check);
  } catch (const json::parse_error& e) {
    ThrowInputError(file, field,
                    std::string("not valid JSON (truncated or damaged?): ") + e.what());
  } catch (const json::exception& e) {
    ThrowInputError(file, field, std::string("not valid JSON: ") + e.what());
  }
  if (!duplicate.empty()) {
    ThrowInputError(file, field.empty() ? duplicate : field + ": " + duplicate,
                    "the key is given twice in one object");
  }
  return j;
}

class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& detail) const {
    ThrowInputError(file_, field, detail);
  }

  // Refuses a key of `object` (the field `name`) that is not in `known`, listing the known ones:
  // a misspelt key would otherwise be ignored without a word.
  void RejectUnknown(const json& object, const std::string& name,
                     const std::vector<std::string>& known) const {
    if (!object.is_object()) return;
    for (const auto& item : object.items()) {
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      Fail(JoinField(name, item.key()), "unknown field (known: " + list + ")");
    }
  }

  const json& Field(const json& parent, const std::string& parent_name,
                    const std::string& key) const {
    if (!parent.is_object()) Fail(parent_name, "expected an object");
    const auto it = parent.find(key);
    if (it == parent.end()) Fail(JoinField(parent_name, key), "missing");
    return *it;
  }

  const json& Object(const json& parent, const std::string& parent_name,
                     const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    if (!v.is_object()) Fail(JoinField(parent_name, key), "expected an object, got " + Short(v));
    return v;
  }

  const json& Array(const json& parent, const std::string& parent_name,
                    const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    if (!v.is_array()) Fail(JoinField(parent_name, key), "expected an array, got " + Short(v));
    return v;
  }

  double Number(const json& parent, const std::string& parent_name, const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    return NumberValue(v, JoinField(parent_name, key));
  }

  double NumberValue(const json& v, const std::string& name) const {
    if (!v.is_number()) Fail(name, "expected a number, got " + Short(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(name, "not finite");
    return d;
  }

  int Integer(const json& parent, const std::string& parent_name, const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    if (!v.is_number_integer())
      Fail(JoinField(parent_name, key), "expected an integer, got " + Short(v));
    // an unsigned value past int64's range would wrap to a negative one
    const int64_t i = v.is_number_unsigned() && v.get<uint64_t>() > 1000000000u
                          ? std::numeric_limits<int64_t>::max()
                          : v.get<int64_t>();
    if (i < -1000000000 || i > 1000000000)
      Fail(JoinField(parent_name, key), "out of range: " + Short(v));
    return static_cast<int>(i);
  }

  uint64_t Unsigned(const json& parent, const std::string& parent_name,
                    const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    return UnsignedValue(v, JoinField(parent_name, key));
  }

  uint64_t UnsignedValue(const json& v, const std::string& name) const {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
      Fail(name, "expected an unsigned integer, got " + Short(v));
    return v.get<uint64_t>();
  }

  bool Bool(const json& parent, const std::string& parent_name, const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    if (!v.is_boolean())
      Fail(JoinField(parent_name, key), "expected true or false, got " + Short(v));
    return v.get<bool>();
  }

  std::string String(const json& parent, const std::string& parent_name,
                     const std::string& key) const {
    const json& v = Field(parent, parent_name, key);
    if (!v.is_string()) Fail(JoinField(parent_name, key), "expected a string, got " + Short(v));
    return v.get<std::string>();
  }

  Eigen::VectorXd Vector(const json& parent, const std::string& parent_name, const std::string& key,
                         int size) const {
    const json& v = Array(parent, parent_name, key);
    const std::string name = JoinField(parent_name, key);
    if (size >= 0 && static_cast<int>(v.size()) != size) {
      Fail(name, "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = NumberValue(v[i], name + "[" + std::to_string(i) + "]");
    return out;
  }

  const std::string& file() const { return file_; }

  // A value as written, cut to 40 characters, for messages.
  static std::string Short(const json& v) {
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
  }

 protected:
  std::string file_;
};

}  // namespace sagat::internal
