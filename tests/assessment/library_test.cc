#include "sagat/assessment/library.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/assessment/internal/sha256.h"
#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using nlohmann::json;
using testing::MakeEntry;

Library TwoTaskLibrary() {
  Library library;
  library.tasks.emplace("pour", MakeEntry("pour"));
  TaskAffordance shake = MakeEntry("shake");
  shake.outcome_params.kind = OutcomeKind::kOccupancy;
  shake.confidence_options.divergence = DivergenceKind::kKnn;
  shake.confidence_options.knn.k = 3;
  for (int i = 0; i < 3; ++i) {
    shake.successes[i].outcome =
        CalcOutcome(testing::PourTrack(10.0 * i, 0.3), shake.outcome_params);
  }
  // awkward doubles must survive bit for bit
  shake.threshold.delta = 1.0 / 3.0;
  shake.threshold.intercept = std::nextafter(0.1, 1.0);
  shake.threshold.log_c_mean = -1e-300;
  shake.threshold.log_c_scale = 5e-324;  // the smallest denormal
  shake.ranked_grasps[1].confidence = 0.30000000000000004;
  library.tasks.emplace("shake", shake);
  return library;
}

std::string ErrorOf(const std::string& text) {
  try {
    LibraryFromJson(text, "lib.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Re-serialises edited JSON with a fresh, valid checksum (a careful forger).
std::string Resigned(json root) {
  root["checksum"] = internal::Sha256Text(root["content"].dump());
  return root.dump(1);
}

TEST(Library, SurvivesARoundTripExactly) {
  const Library library = TwoTaskLibrary();
  const std::string text = LibraryToJson(library);
  const Library loaded = LibraryFromJson(text, "lib.json");
  ASSERT_EQ(loaded.tasks.size(), 2u);
  EXPECT_TRUE(loaded.tasks.at("pour") == library.tasks.at("pour"));
  EXPECT_TRUE(loaded.tasks.at("shake") == library.tasks.at("shake"));
  EXPECT_EQ(loaded.tasks.at("shake").threshold.log_c_scale, 5e-324);
  EXPECT_EQ(loaded.tasks.at("shake").provenance.seeds.back(), 18446744073709551615ull);
  EXPECT_TRUE(LibraryToJson(loaded) == text);  // (EXPECT_EQ would diff megabytes)
  EXPECT_EQ(loaded.file, "lib.json");
}

TEST(Library, SaveAndLoadGoThroughTheFile) {
  const std::string path = ::testing::TempDir() + "library.json";
  const Library library = TwoTaskLibrary();
  SaveLibrary(path, library);
  const Library loaded = LoadLibrary(path);
  EXPECT_TRUE(loaded.tasks.at("pour") == library.tasks.at("pour"));
  EXPECT_EQ(loaded.file, path);
  EXPECT_TRUE(LibraryToJson(loaded) == LibraryToJson(library));
}

TEST(Library, HasTheFormatTagAndASha256Checksum) {
  const json root = json::parse(LibraryToJson(TwoTaskLibrary()));
  EXPECT_EQ(root["format"], "sagat.library/1");
  const std::string checksum = root["checksum"];
  EXPECT_EQ(checksum.rfind("sha256:", 0), 0u);
  EXPECT_EQ(checksum.size(), 7u + 64u);
  EXPECT_TRUE(root["content"]["tasks"]["pour"]["policy"].is_object());
}

TEST(Library, AnEditedNumberIsRefusedByTheChecksum) {
  std::string text = LibraryToJson(TwoTaskLibrary());
  json root = json::parse(text);
  root["content"]["tasks"]["pour"]["threshold"]["delta"] = 0.5;
  const std::string error = ErrorOf(root.dump(1));
  EXPECT_NE(error.find("lib.json: field 'checksum': does not match"), std::string::npos) << error;
  // an edit in the text itself, one digit of one bin of A
  const size_t at = text.find("\"distribution\"");
  ASSERT_NE(at, std::string::npos);
  const size_t digit = text.find_first_of("123456789", text.find('.', at) + 3);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  EXPECT_NE(ErrorOf(text).find("checksum"), std::string::npos);
}

TEST(Library, ATruncatedFileIsRefused) {
  const std::string path = ::testing::TempDir() + "truncated.json";
  const std::string text = LibraryToJson(TwoTaskLibrary());
  {
    std::ofstream out(path, std::ios::binary);
    out << text.substr(0, text.size() / 2);
  }
  try {
    LoadLibrary(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  }
}

TEST(Library, AWrongVersionIsRefused) {
  json root = json::parse(LibraryToJson(TwoTaskLibrary()));
  root["format"] = "sagat.library/2";
  const std::string error = ErrorOf(root.dump());
  EXPECT_NE(error.find("field 'format': expected 'sagat.library/1', got 'sagat.library/2'"),
            std::string::npos)
      << error;
  EXPECT_NE(ErrorOf(R"({"format": "sagat-dmp-policy", "version": 1})").find("format"),
            std::string::npos);
}

TEST(Library, AMissingFieldIsNamedEvenWithAValidChecksum) {
  json root = json::parse(LibraryToJson(TwoTaskLibrary()));
  root["content"]["tasks"]["pour"]["threshold"].erase("delta");
  const std::string error = ErrorOf(Resigned(root));
  EXPECT_NE(error.find("lib.json: field 'content.tasks.pour.threshold.delta': missing"),
            std::string::npos)
      << error;
  root = json::parse(LibraryToJson(TwoTaskLibrary()));
  root["content"]["tasks"]["pour"]["successes"][1]["distribution"].erase(0);
  const std::string size_error = ErrorOf(Resigned(root));
  EXPECT_NE(size_error.find("content.tasks.pour.successes[1].distribution"), std::string::npos)
      << size_error;
  root = json::parse(LibraryToJson(TwoTaskLibrary()));
  root["content"]["tasks"]["pour"]["policy"].erase("weights");
  const std::string policy_error = ErrorOf(Resigned(root));
  EXPECT_NE(policy_error.find("content.tasks.pour.policy"), std::string::npos) << policy_error;
  EXPECT_NE(policy_error.find("weights"), std::string::npos) << policy_error;
}

TEST(Library, AnEntryWithoutTheFeatureReferenceReadsAsTaskStart) {
  // libraries written before the reference existed: their features were task-start relative
  Library library = TwoTaskLibrary();
  library.tasks.at("pour").outcome_params.reference = FeatureReference::kRest;
  json root = json::parse(LibraryToJson(library));
  EXPECT_EQ(root["content"]["tasks"]["pour"]["outcome"]["reference"], "rest");
  EXPECT_EQ(LibraryFromJson(root.dump(), "lib.json").tasks.at("pour").outcome_params.reference,
            FeatureReference::kRest);
  root["content"]["tasks"]["pour"]["outcome"].erase("reference");
  EXPECT_EQ(LibraryFromJson(Resigned(root), "lib.json").tasks.at("pour").outcome_params.reference,
            FeatureReference::kTaskStart);
  root["content"]["tasks"]["pour"]["outcome"]["reference"] = "closing";
  EXPECT_NE(ErrorOf(Resigned(root)).find("content.tasks.pour.outcome.reference"),
            std::string::npos);
}

// An outcome field added after the first libraries: written, read back, absent reads as its
// default, and a misspelt value is refused naming the field.
template <typename Enum>
void ExpectAnOptionalOutcomeEnum(const char* field, Enum OutcomeParams::*member, Enum set,
                                 const char* written, Enum absent, const char* misspelt) {
  Library library = TwoTaskLibrary();
  library.tasks.at("pour").outcome_params.*member = set;
  json root = json::parse(LibraryToJson(library));
  auto& outcome = root["content"]["tasks"]["pour"]["outcome"];
  EXPECT_EQ(outcome[field], written);
  EXPECT_EQ(LibraryFromJson(root.dump(), "lib.json").tasks.at("pour").outcome_params,
            library.tasks.at("pour").outcome_params);
  outcome.erase(field);
  EXPECT_EQ(LibraryFromJson(Resigned(root), "lib.json").tasks.at("pour").outcome_params.*member,
            absent);
  outcome[field] = misspelt;
  EXPECT_NE(ErrorOf(Resigned(root)).find(std::string("content.tasks.pour.outcome.") + field),
            std::string::npos);
}

TEST(Library, AnEntryWithoutTheOrientationMeasureReadsAsTheAngle) {
  ExpectAnOptionalOutcomeEnum("orientation_measure", &OutcomeParams::orientation_measure,
                              OrientationMeasure::kElongationWeighted, "elongation_weighted",
                              OrientationMeasure::kAngle, "round");
}

TEST(Library, AnEntryWithoutTheClearanceMeasureReadsAsTheImageGap) {
  ExpectAnOptionalOutcomeEnum("clearance_measure", &OutcomeParams::clearance_measure,
                              ClearanceMeasure::kDepth, "depth", ClearanceMeasure::kImage, "rgbd");
}

// A library signed again after an edit is still checked: unknown fields, numbers out of their
// range and a success distribution that does not sum to 1 are refused, naming the field.
TEST(Library, AResignedLibraryIsCheckedFieldByField) {
  const auto error_after = [](const std::function<void(json&)>& edit) {
    json root = json::parse(LibraryToJson(TwoTaskLibrary()));
    edit(root["content"]["tasks"]["pour"]);
    return ErrorOf(Resigned(root));
  };
  EXPECT_NE(error_after([](json& t) {
              t["thershold"] = 1;
            }).find("field 'content.tasks.pour.thershold': unknown field"),
            std::string::npos);
  EXPECT_NE(error_after([](json& t) {
              t["threshold"]["sigma"] = 1;
            }).find("field 'content.tasks.pour.threshold.sigma': unknown field"),
            std::string::npos);
  EXPECT_NE(error_after([](json& t) {
              t["successes"][0]["weight"] = 2;
            }).find("field 'content.tasks.pour.successes[0].weight': unknown field"),
            std::string::npos);
  EXPECT_NE(error_after([](json& t) {
              t["threshold"]["auc"] = 7;
            }).find("field 'content.tasks.pour.threshold.auc': must lie in [0, 1], got 7"),
            std::string::npos);
  EXPECT_NE(error_after([](json& t) {
              t["threshold"]["num_success"] = -3;
            }).find("field 'content.tasks.pour.threshold.num_success': must be ≥ 0"),
            std::string::npos);
  // an unsigned count past int64's range is refused as such, not wrapped to a negative one
  EXPECT_NE(error_after([](json& t) {
              t["threshold"]["num_success"] = 18446744073709551615u;
            }).find("field 'content.tasks.pour.threshold.num_success': out of range"),
            std::string::npos);
  EXPECT_NE(error_after([](json& t) {
              t["ranked_grasps"][0]["confidence"] = -1;
            }).find("field 'content.tasks.pour.ranked_grasps[0].confidence': must be ≥ 0"),
            std::string::npos);
  const std::string sum = error_after([](json& t) {
    for (json& bin : t["successes"][0]["distribution"]) bin = 5 * bin.get<double>();
  });
  EXPECT_NE(sum.find("field 'content.tasks.pour.successes[0].distribution': sums to 5"),
            std::string::npos)
      << sum;
  EXPECT_NE(ErrorOf([] {
              json root = json::parse(LibraryToJson(TwoTaskLibrary()));
              root["comment"] = "edited";
              return root.dump();
            }())
                .find("field 'comment': unknown field"),
            std::string::npos);
}

TEST(Library, AReplayStatusIsARolloutStatus) {
  json root = json::parse(LibraryToJson(TwoTaskLibrary()));
  EXPECT_EQ(root["content"]["tasks"]["pour"]["replays"][1]["status"], "object_dropped");
  root["content"]["tasks"]["pour"]["replays"][1]["status"] = "crashed";
  const std::string error = ErrorOf(Resigned(root));
  EXPECT_NE(
      error.find("field 'content.tasks.pour.replays[1].status': 'crashed' is not a rollout status"),
      std::string::npos)
      << error;
}

TEST(Library, AMissingTaskIsAnInputErrorNamingTheTasksThere) {
  Library library = LibraryFromJson(LibraryToJson(TwoTaskLibrary()), "lib.json");
  EXPECT_EQ(library.task("pour").task, "pour");
  try {
    library.task("handover");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "lib.json: field 'tasks.handover': the library has no task 'handover' (it has: "
              "pour, shake)");
  }
}

TEST(Library, AnEntryWithoutPolicyOrWithMismatchedOutcomesCannotBeSaved) {
  Library library;
  TaskAffordance entry = MakeEntry();
  entry.policy.reset();
  library.tasks.emplace("pour", entry);
  EXPECT_THROW(LibraryToJson(library), InputError);
  library.tasks.at("pour") = MakeEntry();
  library.tasks.at("pour").outcome_params.time_bins = 4;
  try {
    LibraryToJson(library);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tasks.pour.successes[0].distribution"), std::string::npos)
        << e.what();
  }
}

TEST(Library, AMissingFileIsAnInputError) {
  EXPECT_THROW(LoadLibrary(::testing::TempDir() + "no/such/library.json"), InputError);
}

}  // namespace
}  // namespace sagat::assessment
