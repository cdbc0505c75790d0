#include "sagat/scenarios/candidates.h"

#include <cmath>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/read_file.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";
const std::string kData = std::string(SAGAT_TEST_DATA_DIR) + "/scenarios/";

using test::ErrorOf;
using test::Write;

struct Fixture {
  std::shared_ptr<const ObjectModel> mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = DefaultPourTask();
};
const Fixture& Shared() {
  static const Fixture* f = new Fixture;
  return *f;
}

bool InsideAnyBox(const ObjectModel& object, const Eigen::Vector3d& p_O) {
  for (const physics::BoxPiece& b : object.geometry.collision) {
    if (b.Contains(p_O)) return true;
  }
  return false;
}

// The outward normal of the face a march crossed from `outside` to `inside` (a point of some box).
Eigen::Vector3d CrossedFaceNormal(const ObjectModel& object, const Eigen::Vector3d& outside,
                                  const Eigen::Vector3d& inside) {
  for (const physics::BoxPiece& b : object.geometry.collision) {
    if (!b.Contains(inside)) continue;
    const Eigen::Vector3d q = b.X_OB.inverse() * outside;
    int axis = 0;
    double worst = -1;
    for (int k = 0; k < 3; ++k) {
      const double excess = std::abs(q[k]) - b.half_extents[k];
      if (excess > worst) {
        worst = excess;
        axis = k;
      }
    }
    return b.X_OB.linear().col(axis) * (q[axis] > 0 ? 1.0 : -1.0);
  }
  return Eigen::Vector3d::Zero();
}

// Points of a box on a grid (its corners included), in the box's parent frame.
std::vector<Eigen::Vector3d> GridPoints(const Pose& X, const Eigen::Vector3d& half, int n) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d u(2.0 * i / (n - 1) - 1, 2.0 * j / (n - 1) - 1,
                                2.0 * k / (n - 1) - 1);
        points.push_back(X * Eigen::Vector3d(u.cwiseProduct(half)));
      }
    }
  }
  return points;
}

TEST(Candidates, SampledCandidatesAreAntipodalWithinTheConeAndCollisionFree) {
  const Fixture& s = Shared();
  CandidateOptions options;
  options.num_candidates = 60;
  SamplingReport report;
  const auto candidates = SampleAntipodalCandidates(*s.mug, s.task, options, 11, &report);
  ASSERT_EQ(candidates.size(), 60u);
  EXPECT_EQ(report.accepted, 60);
  const physics::GripperParams& g = s.task.gripper;
  const double cone = std::atan(g.friction) + 2.0 * M_PI / 180;  // 2° for the marching step
  const Eigen::Vector3d pad_half = 0.5 * g.pad_size;
  const Eigen::Vector3d palm_half(pad_half.x() + 0.005,
                                  0.5 * g.max_opening + g.pad_size.y() + 0.004, 0.01);
  for (const GraspCandidate& c : candidates) {
    SCOPED_TRACE(c.id);
    EXPECT_GT(c.width, 0);
    EXPECT_LE(c.width, g.max_opening + 1e-12);
    EXPECT_GE(c.score, 0);
    EXPECT_LE(c.score, 1);
    const Eigen::Vector3d y = c.X_OG.linear().col(1);
    // antipodal: march from each pad face along the closing line to the surface
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector3d start = c.X_OG.translation() + side * 0.5 * c.width * y;
      ASSERT_FALSE(InsideAnyBox(*s.mug, start));
      Eigen::Vector3d hit = start, before = start;
      bool found = false;
      for (double t = 0; t <= 0.5 * c.width + 1e-9; t += 2e-5) {
        before = hit;
        hit = start - side * t * y;
        if (InsideAnyBox(*s.mug, hit)) {
          found = true;
          break;
        }
      }
      ASSERT_TRUE(found) << "no surface on the closing line";
      const Eigen::Vector3d n = CrossedFaceNormal(*s.mug, before, hit);
      EXPECT_LE(std::acos(std::clamp(n.dot(side * y), -1.0, 1.0)), cone)
          << "normal outside the friction cone";
    }
    // collision-free: no point of the open pads or the palm inside the object or the table
    for (const double side : {1.0, -1.0}) {
      Pose X_OPad = c.X_OG;
      X_OPad.translation() += side * (0.5 * c.width + pad_half.y()) * y;
      for (const Eigen::Vector3d& p : GridPoints(X_OPad, pad_half, 6)) {
        EXPECT_FALSE(InsideAnyBox(*s.mug, p)) << "pad in the object";
        EXPECT_GT((s.task.X_WO * p).z(), 0) << "pad in the table";
      }
    }
    Pose X_OPalm = c.X_OG;
    X_OPalm.translation() += c.X_OG.linear() * Eigen::Vector3d(0, 0, -(pad_half.z() + 0.025));
    for (const Eigen::Vector3d& p : GridPoints(X_OPalm, palm_half, 9)) {
      EXPECT_FALSE(InsideAnyBox(*s.mug, p)) << "palm in the object";
      EXPECT_GT((s.task.X_WO * p).z(), 0) << "palm in the table";
    }
  }
}

TEST(Candidates, SamplerIsDeterministicAndALargerCountOnlyAppends) {
  const Fixture& s = Shared();
  CandidateOptions options;
  options.num_candidates = 20;
  const auto a = SampleAntipodalCandidates(*s.mug, s.task, options, 5);
  const auto b = SampleAntipodalCandidates(*s.mug, s.task, options, 5);
  options.num_candidates = 40;
  const auto more = SampleAntipodalCandidates(*s.mug, s.task, options, 5);
  const auto other = SampleAntipodalCandidates(*s.mug, s.task, options, 6);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(more.size(), 40u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].X_OG.matrix(), b[i].X_OG.matrix());
    EXPECT_EQ(a[i].width, b[i].width);
    EXPECT_EQ(a[i].score, b[i].score);
    EXPECT_EQ(a[i].id, more[i].id);
    EXPECT_EQ(a[i].X_OG.matrix(), more[i].X_OG.matrix());
  }
  EXPECT_NE(a[0].X_OG.matrix(), other[0].X_OG.matrix());
}

TEST(Candidates, TheDemonstrationsHandlePinchPassesAndBadPosesAreRefused) {
  const Fixture& s = Shared();
  const GraspCandidate handle = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  const GraspEvaluation ok = EvaluateGrasp(*s.mug, s.task, handle.X_OG, handle.width);
  EXPECT_EQ(ok.check, CandidateCheck::kOk) << CandidateCheckName(ok.check);
  EXPECT_GT(ok.quality, 0);
  EXPECT_LT(ok.cone_angle, 1e-6);  // flat pads on the handle's flat sides
  // pads opened inside the wall
  Pose in_wall = handle.X_OG;
  in_wall.translation() = Eigen::Vector3d(0.038, 0, 0.05);
  EXPECT_EQ(EvaluateGrasp(*s.mug, s.task, in_wall, 0.03).check, CandidateCheck::kPadsCollide);
  // the same pinch lowered into the table
  Pose low = handle.X_OG;
  low.translation().z() = 0.005;
  EXPECT_EQ(EvaluateGrasp(*s.mug, s.task, low, handle.width).check,
            CandidateCheck::kTableCollision);
  // far from everything: nothing to close on
  Pose away = handle.X_OG;
  away.translation() = Eigen::Vector3d(0.3, 0.3, 0.2);
  EXPECT_EQ(EvaluateGrasp(*s.mug, s.task, away, 0.04).check, CandidateCheck::kNoOppositeContact);
  EXPECT_EQ(EvaluateGrasp(*s.mug, s.task, handle.X_OG, 0.2).check, CandidateCheck::kTooWide);
}

TEST(Candidates, SweepFindsTheExactFirstContact) {
  // a unit box moving along +x towards another 3 m away: touches after 2 m, leaves after 4 m
  Pose X_B = Pose::Identity();
  X_B.translation().x() = 3;
  Eigen::Vector3d normal;
  const auto [lo, hi] = internal::SweepBoxes(Pose::Identity(), Eigen::Vector3d::Constant(0.5),
                                             Eigen::Vector3d::UnitX(), X_B,
                                             Eigen::Vector3d::Constant(0.5), 0.0, &normal);
  EXPECT_NEAR(lo, 2.0, 1e-12);
  EXPECT_NEAR(hi, 4.0, 1e-12);
  EXPECT_NEAR((normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-12);
  // moving away never touches
  const auto [lo2, hi2] = internal::SweepBoxes(Pose::Identity(), Eigen::Vector3d::Constant(0.5),
                                               -Eigen::Vector3d::UnitY(), X_B,
                                               Eigen::Vector3d::Constant(0.5), 0.0, nullptr);
  EXPECT_FALSE(lo2 < hi2);
}

GraspCandidate At(const std::string& id, const Eigen::Vector3d& p, double score) {
  GraspCandidate c;
  c.id = id;
  c.X_OG.translation() = p;
  c.score = score;
  return c;
}

TEST(Candidates, PruningKeepsCentresInGStarAndTheBaselineIsTheBestInside) {
  OrientedBox region;
  region.X_OB = MakePose(Eigen::Vector3d(0.05, 0, 0.05),
                         Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ())));
  region.half_size = Eigen::Vector3d(0.02, 0.01, 0.03);
  const std::vector<GraspCandidate> set = {
      At("outside_best", Eigen::Vector3d(0, 0, 0.05), 0.99),
      At("inside_low", Eigen::Vector3d(0.05, 0, 0.05), 0.2),
      At("inside_high", Eigen::Vector3d(0.06, 0.01, 0.07), 0.7),  // along the box's turned x
      At("inside_tie", Eigen::Vector3d(0.04, -0.01, 0.03), 0.7),
      At("outside_corner", Eigen::Vector3d(0.065, -0.0, 0.05),
         0.9),  // inside unturned, outside turned
  };
  const auto kept = PruneToRegion(set, region);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].id, "inside_low");
  EXPECT_EQ(kept[1].id, "inside_high");
  EXPECT_EQ(kept[2].id, "inside_tie");
  const auto baseline = FindBaseline(set, region);
  ASSERT_TRUE(baseline.has_value());
  EXPECT_EQ(set[*baseline].id, "inside_high");  // the first of the tie
  EXPECT_FALSE(FindBaseline({set[0]}, region).has_value());
}

TEST(Candidates, OurJsonRoundTripsBitForBit) {
  const Fixture& s = Shared();
  CandidateOptions options;
  options.num_candidates = 8;
  CandidateSet set;
  set.object = "blue_mug";
  set.task = "pour";
  set.source = "sampler seed 3";
  set.candidates = SampleAntipodalCandidates(*s.mug, s.task, options, 3);
  const std::string path = ::testing::TempDir() + "round_trip.json";
  WriteCandidates(path, set, &s.mug->spec.GraspRegion("pour"));
  const CandidateSet back = ReadCandidates(path, CandidateFormat::kSagat);
  EXPECT_EQ(back.object, "blue_mug");
  EXPECT_EQ(back.task, "pour");
  ASSERT_EQ(back.candidates.size(), set.candidates.size());
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    EXPECT_EQ(back.candidates[i].id, set.candidates[i].id);
    EXPECT_TRUE(back.candidates[i].X_OG.isApprox(set.candidates[i].X_OG, 1e-12));
    EXPECT_EQ(back.candidates[i].width, set.candidates[i].width);
    EXPECT_EQ(back.candidates[i].score, set.candidates[i].score);
  }
}

TEST(Candidates, ContactGraspNetPosesMapToOurFrameWithTheToolOffset) {
  const CandidateSet set =
      ReadCandidates(kData + "contact_graspnet_two.txt", CandidateFormat::kContactGraspNet);
  ASSERT_EQ(set.candidates.size(), 2u);
  const GraspCandidate& a = set.candidates[0];
  EXPECT_EQ(a.id, "det3");  // named by line
  EXPECT_DOUBLE_EQ(a.score, 0.9);
  EXPECT_DOUBLE_EQ(a.width, 0.04);
  // closing x_H → y_E, approach z_H → z_E, origin 0.1034 m ahead along the approach
  EXPECT_TRUE(a.X_OG.linear().col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(a.X_OG.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(a.X_OG.linear().col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(a.X_OG.translation().isApprox(Eigen::Vector3d(0, 0, 0.1034), 1e-12));
  const GraspCandidate& b = set.candidates[1];
  EXPECT_TRUE(
      b.X_OG.linear().col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-12));  // x_H turned to +y
  // a detector frame and an explicit offset
  DetectorImport import;
  import.tool_offset = 0.02;
  import.X_OD.translation() = Eigen::Vector3d(1, 0, 0);
  import.id_prefix = "cgn";
  const CandidateSet moved =
      ReadCandidates(kData + "contact_graspnet_two.txt", CandidateFormat::kContactGraspNet, import);
  EXPECT_TRUE(moved.candidates[0].X_OG.translation().isApprox(Eigen::Vector3d(1, 0, 0.02), 1e-12));
  EXPECT_EQ(moved.candidates[1].id, "cgn5");
  // closing along y_H keeps the axes
  import.closing_axis = 'y';
  const CandidateSet y =
      ReadCandidates(kData + "contact_graspnet_two.txt", CandidateFormat::kContactGraspNet, import);
  EXPECT_TRUE(y.candidates[0].X_OG.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(Candidates, GpdHandsMapToOurFrame) {
  const CandidateSet set = ReadCandidates(kData + "gpd_two.txt", CandidateFormat::kGpd);
  ASSERT_EQ(set.candidates.size(), 2u);
  const GraspCandidate& a = set.candidates[0];
  EXPECT_TRUE(a.X_OG.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));  // approach
  EXPECT_TRUE(a.X_OG.linear().col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-12));  // binormal closes
  EXPECT_TRUE(a.X_OG.translation().isApprox(Eigen::Vector3d::Zero(), 1e-12));
  EXPECT_DOUBLE_EQ(a.width, 0.05);
  EXPECT_DOUBLE_EQ(a.score, 12.5);
  const GraspCandidate& b = set.candidates[1];
  EXPECT_TRUE(b.X_OG.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(b.X_OG.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 0.03), 1e-12));
}

TEST(Candidates, ReadersRejectMalformedFilesNamingFileFieldAndValue) {
  struct Case {
    std::string name, text;
    CandidateFormat format;
    std::vector<std::string> expected;
  };
  const std::string ok_item =
      R"({"id": "a", "pose": [0, 0, 0, 0, 0, 0, 1], "width": 0.04, "score": 0.5})";
  const std::vector<Case> cases = {
      {"syntax.json", "{\"format\": ", CandidateFormat::kSagat, {"syntax.json", "not valid JSON"}},
      // an empty detector output: nothing to judge, not a result of 0 candidates
      {"empty.json",
       R"({"format": "sagat.candidates/1", "candidates": []})",
       CandidateFormat::kSagat,
       {"empty.json", "'candidates'", "holds no grasp candidate"}},
      {"empty_gpd.txt", "", CandidateFormat::kGpd, {"empty_gpd.txt", "holds no grasp candidate"}},
      {"comments_cgn.txt",
       "# no grasps this time\n",
       CandidateFormat::kContactGraspNet,
       {"comments_cgn.txt", "holds no grasp candidate (contact_graspnet format)"}},
      {"tag.json",
       R"({"format": "other/2", "candidates": []})",
       CandidateFormat::kSagat,
       {"tag.json", "'format'", "other/2"}},
      {"short_pose.json",
       R"({"format": "sagat.candidates/1", "candidates": [)" + ok_item +
           R"(, {"id": "b", "pose": [0, 0, 0, 0, 0, 1]}]})",
       CandidateFormat::kSagat,
       {"short_pose.json", "candidates[1].pose", "[0,0,0,0,0,1]"}},
      {"quat.json",
       R"({"format": "sagat.candidates/1", "candidates": [{"id": "b", "pose": [0, 0, 0, 0, 0, 0, 3]}]})",
       CandidateFormat::kSagat,
       {"quat.json", "candidates[0].pose", "norm 3"}},
      {"negative.json",
       R"({"format": "sagat.candidates/1", "candidates": [{"id": "b", "pose": [0, 0, 0, 0, 0, 0, 1], "width": -0.01}]})",
       CandidateFormat::kSagat,
       {"negative.json", "candidates[0].width", "-0.01"}},
      {"unknown.json",
       R"({"format": "sagat.candidates/1", "candidates": [{"id": "b", "pose": [0, 0, 0, 0, 0, 0, 1], "widht": 0.01}]})",
       CandidateFormat::kSagat,
       {"unknown.json", "candidates[0].widht", "unknown field"}},
      {"missing_id.json",
       R"({"format": "sagat.candidates/1", "candidates": [{"pose": [0, 0, 0, 0, 0, 0, 1]}]})",
       CandidateFormat::kSagat,
       {"missing_id.json", "candidates[0].id"}},
      {"count.txt",
       "# ok\n1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 0.9 0.04\n1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 0.9\n",
       CandidateFormat::kContactGraspNet,
       {"count.txt", "line 3", "expected 18 numbers, got 17"}},
      {"word.txt",
       "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 high 0.04\n",
       CandidateFormat::kContactGraspNet,
       {"word.txt", "line 1", "'high'"}},
      {"skew.txt",
       "1 0.2 0 0 0 1 0 0 0 0 1 0 0 0 0 1 0.9 0.04\n",
       CandidateFormat::kContactGraspNet,
       {"skew.txt", "line 1", "not orthonormal"}},
      {"row.txt",
       "1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1 0.9 0.04\n",
       CandidateFormat::kContactGraspNet,
       {"row.txt", "line 1", "last row"}},
      {"left.txt",
       "0 0 0 1 0 0 0 1 0 0 0 -1 0.05 1\n",
       CandidateFormat::kGpd,
       {"left.txt", "line 1", "right-handed"}},
      {"width.txt",
       "0 0 0 1 0 0 0 1 0 0 0 1 -0.05 1\n",
       CandidateFormat::kGpd,
       {"width.txt", "line 1", "width", "-0.05"}},
  };
  for (const Case& c : cases) {
    const std::string path = Write(c.name, c.text);
    const std::string e = ErrorOf([&] { ReadCandidates(path, c.format); });
    for (const std::string& part : c.expected)
      EXPECT_NE(e.find(part), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(ErrorOf([] {
              ReadCandidates("/nonexistent/c.json", CandidateFormat::kSagat);
            }).find("no such file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseCandidateFormat("dexnet"); }).find("dexnet"), std::string::npos);
}

// Runs a NumPy script with `tmp` the temporary folder; fails the test if it fails.
void Numpy(const std::string& name, const std::string& body) {
  const test::CommandResult r =
      test::RunPython(name, "import numpy as np\ntmp = '" + ::testing::TempDir() + "'\n" + body);
  ASSERT_EQ(r.code, 0) << r.output;
}

// The two Contact-GraspNet grasps of contact_graspnet_two.txt as NumPy arrays.
constexpr const char* kTwoGrasps =
    "poses = np.array([np.eye(4), [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]])\n"
    "scores = np.array([0.9, 0.5])\n"
    "openings = np.array([0.04, 0.06])\n"
    "contacts = np.zeros((2, 3))\n";

void ExpectSameCandidates(const CandidateSet& a, const CandidateSet& b, double tolerance) {
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_TRUE(a.candidates[i].X_OG.isApprox(b.candidates[i].X_OG, tolerance)) << i;
    EXPECT_NEAR(a.candidates[i].score, b.candidates[i].score, tolerance) << i;
    EXPECT_NEAR(a.candidates[i].width, b.candidates[i].width, tolerance) << i;
  }
}

TEST(CandidatesNumpy, ContactGraspNetNpzReadsAsTheTextFormatDoes) {
  Numpy("cgn_npz", std::string(kTwoGrasps) +
                       "np.savez(tmp + 'cgn.npz', pred_grasps_cam=poses, scores=scores, "
                       "gripper_openings=openings, contact_pts=contacts)\n"
                       "np.savez_compressed(tmp + 'cgn_compressed.npz', pred_grasps_cam="
                       "poses.astype('<f4'), scores=scores, widths=openings)\n");
  const CandidateSet text =
      ReadCandidates(kData + "contact_graspnet_two.txt", CandidateFormat::kContactGraspNet);
  const std::string tmp = ::testing::TempDir();
  const CandidateSet plain = ReadCandidates(tmp + "cgn.npz", CandidateFormat::kContactGraspNetNpz);
  ExpectSameCandidates(plain, text, 1e-15);
  EXPECT_EQ(plain.candidates[0].id, "det0");  // named by row
  EXPECT_EQ(plain.candidates[1].id, "det1");
  const CandidateSet compressed =
      ReadCandidates(tmp + "cgn_compressed.npz", CandidateFormat::kContactGraspNetNpz);
  ExpectSameCandidates(compressed, text, 1e-7);  // float32 poses
  // the conventions apply as to the text format
  DetectorImport import;
  import.closing_axis = 'y';
  import.tool_offset = 0.02;
  const CandidateSet y =
      ReadCandidates(tmp + "cgn.npz", CandidateFormat::kContactGraspNetNpz, import);
  EXPECT_TRUE(y.candidates[0].X_OG.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(y.candidates[0].X_OG.translation().isApprox(Eigen::Vector3d(0, 0, 0.02), 1e-12));
}

TEST(CandidatesNumpy, ContactGraspNetDictsBySegmentReadAsTheirConcatenation) {
  // as Contact-GraspNet saves them: dicts keyed by NumPy float segment ids, float32 poses
  Numpy("cgn_segments",
        std::string(kTwoGrasps) +
            "third = poses[1:].copy(); third[0, 2, 3] = 0.2\n"
            "k1, k3 = np.float64(1.0), np.float64(3.0)\n"
            "np.savez(tmp + 'segments.npz', pred_grasps_cam={k1: poses.astype('<f4'), k3: "
            "third.astype('<f4')}, scores={k1: scores, k3: np.array([0.3])}, contact_pts={k1: "
            "contacts, k3: np.zeros((1, 3))}, gripper_openings={k1: openings, k3: "
            "np.array([0.05])})\n"
            "np.savez(tmp + 'concatenated.npz', pred_grasps_cam=np.concatenate([poses, third]), "
            "scores=np.array([0.9, 0.5, 0.3]), gripper_openings=np.array([0.04, 0.06, 0.05]))\n"
            "np.savez(tmp + 'missing.npz', pred_grasps_cam={k1: poses, k3: third}, scores={k1: "
            "scores, 2: np.array([0.3])})\n"
            "np.savez(tmp + 'mixed.npz', pred_grasps_cam={k1: poses}, scores=scores)\n"
            "np.savez(tmp + 'rows.npz', pred_grasps_cam={k1: poses, k3: third}, scores={k1: "
            "scores, k3: np.array([0.3, 0.1])})\n");
  const std::string tmp = ::testing::TempDir();
  const CandidateSet segments =
      ReadCandidates(tmp + "segments.npz", CandidateFormat::kContactGraspNetNpz);
  ExpectSameCandidates(
      segments, ReadCandidates(tmp + "concatenated.npz", CandidateFormat::kContactGraspNetNpz),
      1e-7);
  ASSERT_EQ(segments.candidates.size(), 3u);
  EXPECT_EQ(segments.candidates[0].id, "det1-0");  // named by segment and row in it
  EXPECT_EQ(segments.candidates[1].id, "det1-1");
  EXPECT_EQ(segments.candidates[2].id, "det3-0");
  EXPECT_NE(segments.source.find("2 segments"), std::string::npos) << segments.source;
  auto error = [&](const std::string& name) {
    return ErrorOf([&] { ReadCandidates(tmp + name, CandidateFormat::kContactGraspNetNpz); });
  };
  EXPECT_NE(error("missing.npz").find("missing.npz: field 'scores': no segment '3'"),
            std::string::npos)
      << error("missing.npz");
  EXPECT_NE(error("mixed.npz").find("field 'scores': an array while pred_grasps_cam is a dict"),
            std::string::npos)
      << error("mixed.npz");
  EXPECT_NE(error("rows.npz").find("field 'scores[3].shape': expected 1 rows"), std::string::npos)
      << error("rows.npz");
}

TEST(CandidatesNumpy, ContactGraspNetBadArraysAreRefusedNamingFileAndKey) {
  Numpy("cgn_bad", std::string(kTwoGrasps) +
                       "np.savez(tmp + 'shape.npz', pred_grasps_cam=poses[:, :3, :])\n"
                       "np.savez(tmp + 'scores.npz', pred_grasps_cam=poses, scores=scores[:1])\n"
                       "np.savez(tmp + 'dtype.npz', pred_grasps_cam=poses.astype('>f8'))\n"
                       "np.savez(tmp + 'none.npz', grasps=poses)\n"
                       "bad = poses.copy(); bad[1, 3, 0] = 1\n"
                       "np.savez(tmp + 'row.npz', pred_grasps_cam=bad)\n");
  const std::string tmp = ::testing::TempDir();
  auto error = [&](const std::string& name) {
    return ErrorOf([&] { ReadCandidates(tmp + name, CandidateFormat::kContactGraspNetNpz); });
  };
  EXPECT_NE(
      error("shape.npz").find("field 'pred_grasps_cam.shape': expected (N, 4, 4), got (2, 3, 4)"),
      std::string::npos)
      << error("shape.npz");
  EXPECT_NE(error("scores.npz").find("field 'scores.shape': expected (2,)"), std::string::npos)
      << error("scores.npz");
  EXPECT_NE(error("dtype.npz").find("field 'pred_grasps_cam.descr': dtype '>f8'"),
            std::string::npos)
      << error("dtype.npz");
  EXPECT_NE(error("none.npz").find("field 'pred_grasps_cam': no such array"), std::string::npos)
      << error("none.npz");
  EXPECT_NE(error("row.npz").find("pred_grasps_cam row 1"), std::string::npos) << error("row.npz");
  // leniently, the bad row alone is rejected
  std::vector<RejectedCandidate> rejected;
  const CandidateSet set =
      ReadCandidates(tmp + "row.npz", CandidateFormat::kContactGraspNetNpz, {}, &rejected);
  EXPECT_EQ(set.candidates.size(), 1u);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].id, "det1");
}

TEST(CandidatesNumpy, GraspNetRowsMapToOurFrame) {
  // row 0: approach x_H = +z of D, closing y_H = +y; row 1: approach −z, closing +x
  Numpy("graspnet",
        "R0 = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0]])\n"
        "R1 = np.array([[0, 1, 0], [0, 0, -1], [-1, 0, 0]])\n"
        "rows = [np.concatenate([[0.8, 0.05, 0.02, 0.03], R0.ravel(), [0.1, 0.2, 0.3], [7]]),\n"
        "        np.concatenate([[0.4, 0.07, 0.02, 0.01], R1.ravel(), [0, 0, 0.5], [7]])]\n"
        "g = np.array(rows)\n"
        "np.save(tmp + 'graspnet.npy', g)\n"
        "np.save(tmp + 'graspnet_f4.npy', g.astype('<f4'))\n"
        "np.save(tmp + 'graspnet_16.npy', g[:, :16])\n"
        "np.save(tmp + 'graspnet_i8.npy', g.astype('<i8'))\n"
        "bad = g.copy(); bad[1, 4] = 2\n"
        "np.save(tmp + 'graspnet_rot.npy', bad)\n");
  const std::string tmp = ::testing::TempDir();
  const CandidateSet set = ReadCandidates(tmp + "graspnet.npy", CandidateFormat::kGraspNetNpy);
  ASSERT_EQ(set.candidates.size(), 2u);
  const GraspCandidate& a = set.candidates[0];
  EXPECT_EQ(a.id, "det0");
  EXPECT_DOUBLE_EQ(a.score, 0.8);
  EXPECT_DOUBLE_EQ(a.width, 0.05);
  EXPECT_TRUE(a.X_OG.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));  // approach
  EXPECT_TRUE(a.X_OG.linear().col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-12));  // closing
  EXPECT_TRUE(a.X_OG.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-12));
  const GraspCandidate& b = set.candidates[1];
  EXPECT_TRUE(b.X_OG.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(b.X_OG.linear().col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  // a tool offset moves the centre along the approach
  DetectorImport import;
  import.tool_offset = 0.01;
  EXPECT_TRUE(ReadCandidates(tmp + "graspnet.npy", CandidateFormat::kGraspNetNpy, import)
                  .candidates[1]
                  .X_OG.translation()
                  .isApprox(Eigen::Vector3d(0, 0, 0.49), 1e-12));
  ExpectSameCandidates(ReadCandidates(tmp + "graspnet_f4.npy", CandidateFormat::kGraspNetNpy), set,
                       1e-7);
  auto error = [&](const std::string& name) {
    return ErrorOf([&] { ReadCandidates(tmp + name, CandidateFormat::kGraspNetNpy); });
  };
  EXPECT_NE(error("graspnet_16.npy").find("graspnet_16.npy: field 'shape'"), std::string::npos)
      << error("graspnet_16.npy");
  EXPECT_NE(error("graspnet_16.npy").find("(2, 16)"), std::string::npos);
  EXPECT_NE(error("graspnet_i8.npy").find("field 'descr': dtype '<i8'"), std::string::npos)
      << error("graspnet_i8.npy");
  EXPECT_NE(error("graspnet_rot.npy").find("field 'row 1 (rotation)'"), std::string::npos)
      << error("graspnet_rot.npy");
  // a truncated file
  const std::string bytes = ReadWholeFile(tmp + "graspnet.npy", "array");
  const std::string cut = test::Write("graspnet_cut.npy", bytes.substr(0, bytes.size() - 8));
  EXPECT_NE(error("graspnet_cut.npy").find("field 'data': truncated"), std::string::npos)
      << error("graspnet_cut.npy");
}

}  // namespace
}  // namespace sagat::scenarios

namespace sagat::scenarios {
namespace {

TEST(CandidatesLenient, MalformedEntriesAreRejectedOneByOne) {
  const std::string json =
      test::Write("lenient.json", R"({"format": "sagat.candidates/1", "object": "mug",
    "candidates": [
      {"id": "good", "pose": [0, 0, 0.1, 0, 0, 0, 1]},
      {"id": "nan_pose", "pose": [0, null, 0.1, 0, 0, 0, 1]},
      {"id": "wide", "pose": [0, 0, 0.1, 0, 0, 0, 1], "width": -1},
      {"id": "also_good", "pose": [0.01, 0, 0.1, 0, 0, 0, 1]}]})");
  std::vector<RejectedCandidate> rejected;
  const CandidateSet set = ReadCandidates(json, CandidateFormat::kSagat, {}, &rejected);
  ASSERT_EQ(set.candidates.size(), 2u);
  EXPECT_EQ(set.candidates[1].id, "also_good");
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_EQ(rejected[0].id, "nan_pose");
  EXPECT_EQ(rejected[0].position, 1u);
  EXPECT_NE(rejected[0].message.find("candidates[1].pose"), std::string::npos)
      << rejected[0].message;
  EXPECT_EQ(rejected[1].id, "wide");
  // strict reading still refuses the file at its first fault
  EXPECT_NE(
      test::ErrorOf([&] { ReadCandidates(json, CandidateFormat::kSagat); }).find("candidates[1]"),
      std::string::npos);

  const std::string gpd = test::Write("lenient.gpd",
                                      "0 0 0.1  0 0 -1  0 1 0  1 0 0  0.05 0.9\n"
                                      "0 0 nan  0 0 -1  0 1 0  1 0 0  0.05 0.8\n");
  rejected.clear();
  const CandidateSet from_gpd = ReadCandidates(gpd, CandidateFormat::kGpd, {}, &rejected);
  EXPECT_EQ(from_gpd.candidates.size(), 1u);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].id, "det2");
  EXPECT_NE(rejected[0].message.find("line 2"), std::string::npos) << rejected[0].message;
  EXPECT_NE(rejected[0].message.find("'nan'"), std::string::npos) << rejected[0].message;
}

}  // namespace
}  // namespace sagat::scenarios
