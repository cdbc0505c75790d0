// The field lists (common/fields.h): every listed field of every listed struct is compared,
// fingerprinted, written and read, so a field added to a list cannot be missed by one of them.

#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/assessment/divergence.h"
#include "sagat/assessment/outcome.h"
#include "sagat/assessment/threshold.h"
#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/common/internal/json_fields.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/physics/settings.h"
#include "sagat/physics/shapes.h"
#include "sagat/physics/world.h"
#include "sagat/rendering/camera.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/task.h"

namespace sagat {
namespace {

// Changes a value so that it differs from before.
template <typename V>
void Perturb(V* v);

// Changes field `index` of `value` (the first field of a nested struct).
template <typename T>
void PerturbField(T* value, size_t index) {
  size_t i = 0;
  T::VisitFields(*value, [&](const char*, auto& v) {
    if (i++ == index) Perturb(&v);
  });
}

template <typename V>
void Perturb(V* v) {
  if constexpr (HasFieldList<V>::value) {
    PerturbField(v, 0);
  } else if constexpr (std::is_same_v<V, bool>) {
    *v = !*v;
  } else if constexpr (std::is_same_v<V, std::string>) {
    *v += "x";
  } else if constexpr (std::is_same_v<V, std::vector<double>>) {
    v->push_back(1.0);
  } else if constexpr (std::is_enum_v<V>) {
    *v = static_cast<V>(static_cast<int>(*v) ^ 1);
  } else if constexpr (std::is_same_v<V, Pose>) {
    v->translation().x() += 1;
  } else if constexpr (std::is_same_v<V, Eigen::Quaterniond>) {
    v->x() += 1;
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<V>, V>) {
    if (v->size() == 0) {
      v->setOnes(1, 1);
    } else {
      v->array() += 1;
    }
  } else {
    *v = *v + 1;
  }
}

// Equality and the fingerprint text see every field: a change to any one of them shows.
template <typename T>
void ExpectEveryFieldSeen(const T& value) {
  EXPECT_TRUE(FieldsEqual(value, value));
  std::ostringstream base;
  AppendFieldsText(value, base);
  const std::vector<std::string> names = FieldNames<T>();
  ASSERT_FALSE(names.empty());
  for (size_t i = 0; i < names.size(); ++i) {
    T changed = value;
    PerturbField(&changed, i);
    EXPECT_FALSE(FieldsEqual(value, changed)) << names[i];
    std::ostringstream text;
    AppendFieldsText(changed, text);
    EXPECT_NE(base.str(), text.str()) << names[i];
  }
}

TEST(FieldList, EqualityAndFingerprintSeeEveryField) {
  ExpectEveryFieldSeen(physics::PhysicsSettings{});
  ExpectEveryFieldSeen(physics::GripperParams{});
  ExpectEveryFieldSeen(physics::LiquidParams{});
  ExpectEveryFieldSeen(physics::CupParams{});
  ExpectEveryFieldSeen(scenarios::TableSpec{});
  ExpectEveryFieldSeen(rendering::Camera{});
  ExpectEveryFieldSeen(assessment::OutcomeParams{});
  ExpectEveryFieldSeen(assessment::ConfidenceOptions{});
  ExpectEveryFieldSeen(assessment::ConfidenceThreshold{});
  ExpectEveryFieldSeen(dmp::DmpPolicySpec{});
}

// Every field of `value` changed, written and read back: the same struct, bit for bit.
template <typename T>
void ExpectJsonRoundTrip(T changed) {
  for (size_t i = 0; i < FieldNames<T>().size(); ++i) PerturbField(&changed, i);
  const nlohmann::json j = internal::FieldsToJson(changed, "x");
  EXPECT_EQ(j.size(), FieldNames<T>().size());
  T read;
  internal::ReadFieldsJson(internal::JsonReader("test.json"), j, "x", &read);
  EXPECT_TRUE(FieldsEqual(changed, read)) << j.dump();
}

TEST(FieldList, JsonRoundTripsEveryField) {
  ExpectJsonRoundTrip(physics::PhysicsSettings{});
  ExpectJsonRoundTrip(physics::GripperParams{});
  ExpectJsonRoundTrip(physics::LiquidParams{});
  ExpectJsonRoundTrip(physics::CupParams{});
  ExpectJsonRoundTrip(scenarios::TableSpec{});
  ExpectJsonRoundTrip(assessment::OutcomeParams{});
  ExpectJsonRoundTrip(assessment::ConfidenceOptions{});
  ExpectJsonRoundTrip(assessment::ConfidenceThreshold{});
}

TEST(FieldList, JsonReaderNamesTheFileTheFieldAndTheValue) {
  const internal::JsonReader in("lib.json");
  nlohmann::json j = internal::FieldsToJson(assessment::OutcomeParams{});
  auto error_of = [&](const nlohmann::json& bad) {
    assessment::OutcomeParams p;
    try {
      internal::ReadFieldsJson(in, bad, "tasks.pour.outcome", &p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  nlohmann::json wrong_type = j;
  wrong_type["time_bins"] = "eight";
  const std::string type_error = error_of(wrong_type);
  EXPECT_NE(type_error.find("lib.json"), std::string::npos) << type_error;
  EXPECT_NE(type_error.find("tasks.pour.outcome.time_bins"), std::string::npos) << type_error;
  EXPECT_NE(type_error.find("eight"), std::string::npos) << type_error;
  nlohmann::json unknown_kind = j;
  unknown_kind["kind"] = "histogramme";
  const std::string kind_error = error_of(unknown_kind);
  EXPECT_NE(kind_error.find("tasks.pour.outcome.kind"), std::string::npos) << kind_error;
  EXPECT_NE(kind_error.find("histogramme"), std::string::npos) << kind_error;
  nlohmann::json missing = j;
  missing.erase("epsilon");
  EXPECT_NE(error_of(missing).find("tasks.pour.outcome.epsilon"), std::string::npos);
  // a non-finite number is not written (JSON would hold null)
  assessment::ConfidenceThreshold t;
  t.delta = std::numeric_limits<double>::infinity();
  EXPECT_THROW(internal::FieldsToJson(t, "threshold"), InputError);
}

// The record stores every setting the rollout ran with: the palm, the sleep thresholds and
// the floor among them.
TEST(FieldList, RecordListsEverySettingItRanWith) {
  scenarios::RolloutRecord record;
  record.task = scenarios::DefaultPourTask();
  const nlohmann::json settings =
      nlohmann::json::parse(scenarios::RecordToJson(record)).at("settings");
  for (const std::string& name : FieldNames<physics::GripperParams>())
    EXPECT_TRUE(settings.at("gripper").contains(name)) << name;
  for (const std::string& name : FieldNames<physics::LiquidParams>())
    EXPECT_TRUE(settings.at("liquid").contains(name)) << name;
  for (const std::string& name : FieldNames<physics::PhysicsSettings>())
    EXPECT_TRUE(settings.at("physics").contains(name)) << name;
  for (const std::string& name : FieldNames<scenarios::TableSpec>())
    EXPECT_TRUE(settings.at("table").contains(name)) << name;
  EXPECT_EQ(settings.at("gripper").at("palm_friction").get<double>(), 0.5);
  EXPECT_EQ(settings.at("target").at("friction").get<double>(), 0.5);
}

}  // namespace
}  // namespace sagat
