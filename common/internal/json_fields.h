#pragma once
// The JSON archive of field lists (common/fields.h): a struct's listed fields written as one
// JSON object, and read back with errors that name the file, the field path and the value.
// An enum field needs, in its own namespace, `const char* EnumName(E)` and
// `void ParseEnum(const std::string&, E*)`, which throws InputError for an unknown name (both
// found by argument-dependent lookup). Poses have two
// JSON spellings in sagat's formats, so a listed Pose is not archived here. Not API.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sagat/common/fields.h"
#include "sagat/common/internal/json_reader.h"

namespace sagat::internal {

// every overload declared before the bodies that call them
template <typename T>
json FieldValueToJson(const T& value, const std::string& field);
template <typename T>
json FieldValueToJson(const std::vector<T>& values, const std::string& field);
template <typename T>
void ReadFieldValue(const JsonReader& in, const json& v, const std::string& field, T* out);
template <typename T>
void ReadFieldValue(const JsonReader& in, const json& v, const std::string& field,
                    std::vector<T>* out);

template <typename T>
json FieldValueToJsonImpl(const T& value, const std::string& field) {
  if constexpr (HasFieldList<T>::value) {
    json j = json::object();
    T::VisitFields(value, [&](const char* name, const auto& v) {
      j[name] = FieldValueToJson(v, JoinField(field, name));
    });
    return j;
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    static_assert(T::ColsAtCompileTime == 1, "only vectors are archived");
    json j = json::array();
    for (Eigen::Index i = 0; i < value.size(); ++i) j.push_back(FieldValueToJson(value[i], field));
    return j;
  } else if constexpr (std::is_enum_v<T>) {
    return EnumName(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      ThrowInputError("", field, "cannot save a number that is not finite");
    return value;
  } else {
    static_assert(std::is_arithmetic_v<T> || std::is_same_v<T, std::string>,
                  "no JSON spelling for this field type");
    return value;
  }
}

template <typename T>
json FieldValueToJson(const T& value, const std::string& field) {
  return FieldValueToJsonImpl(value, field);
}
template <typename T>
json FieldValueToJson(const std::vector<T>& values, const std::string& field) {
  json j = json::array();
  for (size_t i = 0; i < values.size(); ++i)
    j.push_back(FieldValueToJson(values[i], field + "[" + std::to_string(i) + "]"));
  return j;
}

// Reads the listed fields of `out` from the object `j` (the field path `field`). Every field
// must be present, except those named in `optional`, which keep their value when absent. An
// unknown key is refused, naming it (a misspelt or foreign field would be lost silently).
template <typename T>
void ReadFieldsJson(const JsonReader& in, const json& j, const std::string& field, T* out,
                    const std::vector<std::string>& optional = {}) {
  static_assert(HasFieldList<T>::value, "T has no field list");
  if (!j.is_object()) in.Fail(field, "expected an object");
  std::vector<std::string> known;
  T::VisitFields(*out, [&](const char* name, auto&) { known.emplace_back(name); });
  in.RejectUnknown(j, field, known);
  T::VisitFields(*out, [&](const char* name, auto& v) {
    const auto it = j.find(name);
    if (it == j.end()) {
      for (const std::string& o : optional) {
        if (o == name) return;
      }
      in.Fail(JoinField(field, name), "missing");
    }
    ReadFieldValue(in, *it, JoinField(field, name), &v);
  });
}

template <typename T>
void ReadFieldValueImpl(const JsonReader& in, const json& v, const std::string& field, T* out) {
  const auto text = [&] { return JsonReader::Short(v); };
  if constexpr (HasFieldList<T>::value) {
    ReadFieldsJson(in, v, field, out);
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    static_assert(T::ColsAtCompileTime == 1, "only vectors are archived");
    if (!v.is_array()) in.Fail(field, "expected an array, got " + text());
    if (T::RowsAtCompileTime != Eigen::Dynamic &&
        static_cast<Eigen::Index>(v.size()) != T::RowsAtCompileTime) {
      in.Fail(field, "expected " + std::to_string(T::RowsAtCompileTime) + " numbers, got " +
                         std::to_string(v.size()));
    }
    out->resize(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      (*out)[static_cast<Eigen::Index>(i)] = in.NumberValue(v[i], field);
  } else if constexpr (std::is_enum_v<T>) {
    if (!v.is_string()) in.Fail(field, "expected a name, got " + text());
    try {
      ParseEnum(v.get<std::string>(), out);
    } catch (const InputError& e) {
      in.Fail(field, e.what());
    }
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) in.Fail(field, "expected true or false, got " + text());
    *out = v.get<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) in.Fail(field, "expected a string, got " + text());
    *out = v.get<std::string>();
  } else if constexpr (std::is_floating_point_v<T>) {
    *out = static_cast<T>(in.NumberValue(v, field));
  } else if constexpr (std::is_unsigned_v<T>) {
    *out = static_cast<T>(in.UnsignedValue(v, field));
  } else {
    static_assert(std::is_integral_v<T>, "no JSON spelling for this field type");
    if (!v.is_number_integer()) in.Fail(field, "expected an integer, got " + text());
    // an unsigned value past int64's range would wrap to a negative one
    const int64_t i = v.is_number_unsigned() && v.get<uint64_t>() > 1000000000u
                          ? std::numeric_limits<int64_t>::max()
                          : v.get<int64_t>();
    if (i < -1000000000 || i > 1000000000) in.Fail(field, "out of range: " + text());
    *out = static_cast<T>(i);
  }
}

template <typename T>
void ReadFieldValue(const JsonReader& in, const json& v, const std::string& field, T* out) {
  ReadFieldValueImpl(in, v, field, out);
}
template <typename T>
void ReadFieldValue(const JsonReader& in, const json& v, const std::string& field,
                    std::vector<T>* out) {
  if (!v.is_array()) in.Fail(field, "expected an array");
  out->assign(v.size(), T{});
  for (size_t i = 0; i < v.size(); ++i)
    ReadFieldValue(in, v[i], field + "[" + std::to_string(i) + "]", &(*out)[i]);
}

// The listed fields of `value` as one JSON object; non-finite numbers are refused, naming
// `field` and the path below it.
template <typename T>
json FieldsToJson(const T& value, const std::string& field = "") {
  static_assert(HasFieldList<T>::value, "T has no field list");
  return FieldValueToJsonImpl(value, field);
}

}  // namespace sagat::internal
