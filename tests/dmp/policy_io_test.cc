#include "sagat/dmp/policy_io.h"

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat::dmp {
namespace {

using nlohmann::json;

std::string ErrorOf(const std::string& text) {
  try {
    PolicyFromJson(text, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

json SavedPolicyJson() {
  static const std::string text = PolicyToJson(FitDiscreteDmp(testing::PourDemo(), FitOptions{}));
  return json::parse(text);
}

TEST(PolicyIo, LoadOfSaveIsIdentical) {
  FitOptions options;
  options.num_basis = 17;
  for (const DmpPolicy& policy : {FitDiscreteDmp(testing::PourDemo(), options),
                                  FitRhythmicDmp(testing::ShakeDemo(), options)}) {
    const std::string path = ::testing::TempDir() + "policy.json";
    SavePolicy(path, policy);
    const DmpPolicy loaded = LoadPolicy(path);
    EXPECT_TRUE(loaded.spec() == policy.spec());
    EXPECT_EQ(PolicyToJson(loaded), PolicyToJson(policy));
  }
}

TEST(PolicyIo, KeepsTheRestAtTheStart) {
  const DmpPolicy policy =
      FitDiscreteDmp(testing::SegmentDemo(testing::SegmentPourWaypoints(0.5), 4.5), FitOptions{});
  ASSERT_GT(policy.spec().start_rest, 0.4);
  const DmpPolicy loaded = PolicyFromJson(PolicyToJson(policy));
  EXPECT_TRUE(loaded.spec() == policy.spec());
  EXPECT_EQ(json::parse(PolicyToJson(policy))["parameters"]["start_rest"],
            policy.spec().start_rest);
  // files written before the rest existed have none
  json j = SavedPolicyJson();
  j["parameters"].erase("start_rest");
  EXPECT_EQ(PolicyFromJson(j.dump()).spec().start_rest, 0.0);
  j["parameters"]["start_rest"] = j["parameters"]["tau"];
  EXPECT_NE(ErrorOf(j.dump()).find("field 'parameters.start_rest'"), std::string::npos)
      << ErrorOf(j.dump());
}

TEST(PolicyIo, RecordsTypeVersionAndProvenance) {
  const std::string path = ::testing::TempDir() + "demo_provenance.csv";
  WriteTrajectoryCsv(path, testing::PourDemo());
  const DmpPolicy policy = FitDmpFromCsv(path, DmpKind::kDiscrete, FitOptions{});
  const json j = json::parse(PolicyToJson(policy));
  EXPECT_EQ(j["format"], "sagat-dmp-policy");
  EXPECT_EQ(j["version"], kPolicyFormatVersion);
  EXPECT_EQ(j["type"], "discrete");
  EXPECT_EQ(j["demo"]["path"], path);
  EXPECT_EQ(j["demo"]["num_samples"], 401);
  EXPECT_EQ(j["demo"]["checksum"].get<std::string>().rfind("fnv1a64:", 0), 0u);
  EXPECT_EQ(j["weights"]["rz"].size(), 30u);
}

TEST(PolicyIo, RejectsMalformedJson) {
  EXPECT_NE(ErrorOf("{\"format\": ").find("p.json: not valid JSON"), std::string::npos)
      << ErrorOf("{\"format\": ");
}

TEST(PolicyIo, RejectsWrongVersion) {
  json j = SavedPolicyJson();
  j["version"] = 2;
  EXPECT_NE(ErrorOf(j.dump()).find("p.json: field 'version': unsupported version 2"),
            std::string::npos)
      << ErrorOf(j.dump());
  j.erase("version");
  EXPECT_NE(ErrorOf(j.dump()).find("field 'version': missing"), std::string::npos);
}

TEST(PolicyIo, RejectsWrongFormatAndType) {
  json j = SavedPolicyJson();
  j["format"] = "something-else";
  EXPECT_NE(ErrorOf(j.dump()).find("field 'format'"), std::string::npos);
  j = SavedPolicyJson();
  j["type"] = "spline";
  EXPECT_NE(ErrorOf(j.dump()).find("field 'type': expected 'discrete' or 'rhythmic'"),
            std::string::npos);
}

TEST(PolicyIo, RejectsMissingOrMistypedFields) {
  json j = SavedPolicyJson();
  j["parameters"].erase("alpha_z");
  EXPECT_NE(ErrorOf(j.dump()).find("p.json: field 'parameters.alpha_z': missing"),
            std::string::npos)
      << ErrorOf(j.dump());
  j = SavedPolicyJson();
  j["parameters"]["tau"] = "four";
  EXPECT_NE(ErrorOf(j.dump()).find("field 'parameters.tau': expected a number"), std::string::npos);
  j = SavedPolicyJson();
  j["demo"]["num_samples"] = 1.5;
  EXPECT_NE(ErrorOf(j.dump()).find("field 'demo.num_samples': expected an integer"),
            std::string::npos);
}

TEST(PolicyIo, RejectsWrongSizesAndValues) {
  json j = SavedPolicyJson();
  j["weights"]["ry"].erase(0);
  EXPECT_NE(ErrorOf(j.dump()).find("field 'weights.ry': expected 30 numbers, got 29"),
            std::string::npos)
      << ErrorOf(j.dump());
  j = SavedPolicyJson();
  j["start"]["orientation"] = {0, 0, 0, 0};
  EXPECT_NE(ErrorOf(j.dump()).find("field 'start.orientation'"), std::string::npos)
      << ErrorOf(j.dump());
  j = SavedPolicyJson();
  j["parameters"]["alpha_z"] = -1;
  EXPECT_NE(ErrorOf(j.dump()).find("alpha_z = -1 must be finite and > 0"), std::string::npos)
      << ErrorOf(j.dump());
  j = SavedPolicyJson();
  j["amplitude"][2] = 0;
  EXPECT_NE(ErrorOf(j.dump()).find("p.json: field 'amplitude'"), std::string::npos)
      << ErrorOf(j.dump());
}

TEST(PolicyIo, MissingFileNamesThePath) {
  try {
    LoadPolicy("/nonexistent/policy.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/policy.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace sagat::dmp
