// Every bad demonstration gives an InputError naming the file, the line and the field.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "sagat/dmp/policy_io.h"

namespace sagat::dmp {
namespace {

// A valid 40-row demo with row `bad_row` (1-based data row) replaced by `bad`.
std::string WriteDemo(const std::string& name, int bad_row = -1, const std::string& bad = "") {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path);
  out << "t,x,y,z,qx,qy,qz,qw\n";
  for (int i = 1; i <= 40; ++i) {
    if (i == bad_row) {
      out << bad << "\n";
    } else {
      out << 0.05 * i << "," << 0.01 * i << ",0,0.2,0,0," << std::sin(0.01 * i) << ","
          << std::cos(0.01 * i) << "\n";
    }
  }
  return path;
}

std::string FitError(const std::string& path, int num_basis = 30) {
  FitOptions options;
  options.num_basis = num_basis;
  try {
    FitDmpFromCsv(path, DmpKind::kDiscrete, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

TEST(DmpBadInput, ValidDemoFits) { EXPECT_EQ(FitError(WriteDemo("valid.csv")), ""); }

TEST(DmpBadInput, RaggedRow) {
  const std::string path = WriteDemo("ragged.csv", 7, "0.35,0.07,0,0.2,0,0,0");
  ExpectContains(FitError(path), path + ":8: field 'row': expected 8 fields");
}

TEST(DmpBadInput, NonNumericField) {
  const std::string path = WriteDemo("text.csv", 3, "0.15,0.03,abc,0.2,0,0,0,1");
  ExpectContains(FitError(path), path + ":4: field 'y': 'abc' is not a number");
}

TEST(DmpBadInput, NonIncreasingTime) {
  const std::string path = WriteDemo("backwards.csv", 5, "0.1,0.05,0,0.2,0,0,0,1");
  ExpectContains(FitError(path),
                 path + ":6: field 't': time 0.10000000000000001 does not increase");
}

TEST(DmpBadInput, DuplicateTimestamp) {
  const std::string path = WriteDemo("duplicate.csv", 5, "0.2,0.05,0,0.2,0,0,0,1");
  ExpectContains(FitError(path), path + ":6: field 't'");
  ExpectContains(FitError(path), "does not increase");
}

TEST(DmpBadInput, NotANumber) {
  const std::string path = WriteDemo("nan.csv", 9, "0.45,nan,0,0.2,0,0,0,1");
  ExpectContains(FitError(path), path + ":10: field 'x': value is not finite");
}

TEST(DmpBadInput, ZeroQuaternion) {
  const std::string path = WriteDemo("zero_q.csv", 12, "0.6,0.12,0,0.2,0,0,0,0");
  ExpectContains(FitError(path), path + ":13: field 'qx,qy,qz,qw'");
  ExpectContains(FitError(path), "has norm 0");
}

TEST(DmpBadInput, FewerSamplesThanBasisFunctions) {
  const std::string path = WriteDemo("short.csv");
  ExpectContains(FitError(path, 50),
                 path +
                     ": field 'basis': the demonstration has 40 samples, fewer than the 50 basis "
                     "functions");
}

TEST(DmpBadInput, MissingFile) {
  ExpectContains(FitError("/nonexistent/demo.csv"), "/nonexistent/demo.csv: cannot open");
}

TEST(DmpBadInput, InvalidFitOptions) {
  FitOptions options;
  options.smoothing_degree = 1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  ExpectContains(error, "smoothing_degree = 1");
}

}  // namespace
}  // namespace sagat::dmp

namespace sagat::dmp {
namespace {

// The policy fitted to the valid demonstration, written as `name`.
DmpPolicy FitValidDemo(const std::string& name) {
  FitOptions options;
  options.num_basis = 30;
  return FitDmpFromCsv(WriteDemo(name), DmpKind::kDiscrete, options);
}

// A policy whose τ is 2e9 s, or a rate of 1e8 Hz, would allocate billions of samples: refused.
TEST(DmpBadInput, DurationTimesRateIsBounded) {
  const DmpPolicy fitted = FitValidDemo("bounded.csv");
  nlohmann::json j = nlohmann::json::parse(PolicyToJson(fitted));
  j["parameters"]["tau"] = 2e9;
  const DmpPolicy slow = PolicyFromJson(j.dump(), "slow.json");
  const Pose start = MakePose(fitted.spec().p_start, fitted.spec().q_start);
  const Pose goal = MakePose(fitted.spec().p_goal, fitted.spec().q_goal);
  try {
    GenerateRollout(slow, start, goal, GenerateOptions{});
    FAIL() << "a 2e9 s rollout was generated";
  } catch (const InputError& e) {
    ExpectContains(e.what(), "field 'tau'");
    ExpectContains(e.what(), "over the limit of");
  }
  GenerateOptions fast;
  fast.rate = 1e8;
  try {
    GenerateRollout(fitted, start, goal, fast);
    FAIL() << "a 1e8 Hz rollout was generated";
  } catch (const InputError& e) {
    ExpectContains(e.what(), "samples");
  }
}

}  // namespace
}  // namespace sagat::dmp

namespace sagat::dmp {
namespace {

// A policy file with a misspelt or foreign key is refused, naming it, not read without it.
TEST(DmpBadInput, UnknownPolicyFieldsAreRefused) {
  const DmpPolicy fitted = FitValidDemo("unknown.csv");
  const nlohmann::json good = nlohmann::json::parse(PolicyToJson(fitted));
  EXPECT_NO_THROW(PolicyFromJson(good.dump(), "good.json"));
  for (const auto& [where, key] : std::vector<std::pair<std::string, std::string>>{
           {"", "taus"}, {"parameters", "alpha"}, {"demo", "pth"}, {"weights", "w"}}) {
    nlohmann::json bad = good;
    (where.empty() ? bad : bad[where])[key] = 1;
    try {
      PolicyFromJson(bad.dump(), "bad.json");
      FAIL() << "accepted " << where << "." << key;
    } catch (const InputError& e) {
      ExpectContains(e.what(), "bad.json: field '" + (where.empty() ? key : where + "." + key));
      ExpectContains(e.what(), "unknown field");
    }
  }
}

}  // namespace
}  // namespace sagat::dmp
