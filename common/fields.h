#pragma once
/// @file
/// One field list per struct, walked by every archive that needs the struct's fields (as
/// Drake's name-value archives are): equality and fingerprints here, the JSON writer and reader
/// in common/internal/json_fields.h, the YAML reader in common/internal/yaml_fields.h. A struct
/// lists its fields once, in order, with no condition:
///
///   template <typename Self, typename Visitor>
///   static void VisitFields(Self& self, Visitor&& visit) {  // Self: T or const T
///     visit("time_step", self.time_step);
///     visit("knn_k", self.knn.k);  // a member of a member may be listed under a flat name
///   }
///
/// so a field added to the list is compared, fingerprinted, written and read everywhere, and a
/// field left out is left out everywhere. A listed value is a number, bool, string, enum, Eigen
/// matrix, quaternion, Pose, a struct with its own list, or a std::vector of those.

#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/pose.h"

namespace sagat {

namespace internal {
struct FieldProbe {
  template <typename V>
  void operator()(const char*, V&) const {}
};
}  // namespace internal

/// Whether T lists its fields (has a static VisitFields(self, visitor)).
template <typename T, typename = void>
struct HasFieldList : std::false_type {};
template <typename T>
struct HasFieldList<
    T, std::void_t<decltype(T::VisitFields(std::declval<const T&>(), internal::FieldProbe{}))>>
    : std::true_type {};

/// The names of T's fields, in order.
template <typename T>
std::vector<std::string> FieldNames() {
  static_assert(HasFieldList<T>::value, "T has no field list");
  std::vector<std::string> names;
  const T value{};
  T::VisitFields(value, [&](const char* name, const auto&) { names.emplace_back(name); });
  return names;
}

namespace internal {

// every overload declared before the bodies that call them (no ADL into std for vectors)
template <typename T>
bool FieldValuesEqual(const T& a, const T& b);
template <typename T>
bool FieldValuesEqual(const std::vector<T>& a, const std::vector<T>& b);
template <typename T>
void AppendFieldText(const T& value, std::ostream& out);
template <typename T>
void AppendFieldText(const std::vector<T>& values, std::ostream& out);

template <typename T>
bool FieldValuesEqualImpl(const T& a, const T& b) {
  if constexpr (HasFieldList<T>::value) {
    // b's fields by address, then a's visited in the same order: the same types in the same
    // order, since one list visits both
    std::vector<const void*> fields_of_b;
    T::VisitFields(b, [&](const char*, const auto& v) { fields_of_b.push_back(&v); });
    size_t i = 0;
    bool equal = true;
    T::VisitFields(a, [&](const char*, const auto& v) {
      using V = std::decay_t<decltype(v)>;
      equal = equal && FieldValuesEqual(v, *static_cast<const V*>(fields_of_b[i]));
      ++i;
    });
    return equal;
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
  } else if constexpr (std::is_same_v<T, Pose>) {
    return (a.matrix().array() == b.matrix().array()).all();
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    return (a.coeffs().array() == b.coeffs().array()).all();
  } else {
    return a == b;
  }
}

template <typename T>
bool FieldValuesEqual(const T& a, const T& b) {
  return FieldValuesEqualImpl(a, b);
}
template <typename T>
bool FieldValuesEqual(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!FieldValuesEqual(a[i], b[i])) return false;
  }
  return true;
}

template <typename T>
void AppendFieldTextImpl(const T& value, std::ostream& out) {
  if constexpr (HasFieldList<T>::value) {
    out << '{';
    T::VisitFields(value, [&](const char* name, const auto& v) {
      out << name << '=';
      AppendFieldText(v, out);
      out << ';';
    });
    out << '}';
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    out << '[';
    for (Eigen::Index i = 0; i < value.size(); ++i) out << value.data()[i] << ' ';
    out << value.rows() << 'x' << value.cols() << ']';
  } else if constexpr (std::is_same_v<T, Pose>) {
    AppendFieldTextImpl(value.matrix(), out);
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    AppendFieldTextImpl(value.coeffs(), out);
  } else if constexpr (std::is_enum_v<T>) {
    out << static_cast<int64_t>(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out << value.size() << ':' << value;
  } else {
    out << value;
  }
}

template <typename T>
void AppendFieldText(const T& value, std::ostream& out) {
  AppendFieldTextImpl(value, out);
}
template <typename T>
void AppendFieldText(const std::vector<T>& values, std::ostream& out) {
  out << '(' << values.size() << ':';
  for (const T& v : values) AppendFieldText(v, out);
  out << ')';
}

}  // namespace internal

/// Exact (bitwise, NaN aside) equality of every listed field.
template <typename T>
bool FieldsEqual(const T& a, const T& b) {
  static_assert(HasFieldList<T>::value, "T has no field list");
  return internal::FieldValuesEqual(a, b);
}

/// Appends every listed field as `name=value;` (numbers with 17 significant digits, so two
/// texts are equal exactly when the fields are) to `out`: a fingerprint's input.
template <typename T>
void AppendFieldsText(const T& value, std::ostream& out) {
  static_assert(HasFieldList<T>::value, "T has no field list");
  const auto precision = out.precision(17);
  internal::AppendFieldText(value, out);
  out.precision(precision);
}

}  // namespace sagat
