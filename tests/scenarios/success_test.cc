#include "sagat/scenarios/success.h"

#include <gtest/gtest.h>

#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";
constexpr double kDeg = M_PI / 180;

const ObjectModel& Mug() {
  static const auto* mug =
      new std::shared_ptr<const ObjectModel>(LoadObject(kScenarios + "objects/blue_mug.yaml"));
  return **mug;
}

TaskSpec Task(const std::string& name) {
  return LoadTaskSpec(kScenarios + "tasks/" + name + ".yaml");
}

GraspCandidate Grasp(const std::string& name) {
  return LoadGraspFile(kScenarios + "grasps/" + name + ".yaml");
}

void SetFates(RolloutFrame* f, int source, int target, int table, int floor, int flight = 0) {
  f->fates = {source, target, table, floor, flight};
}

// A crafted record: frames at 30 Hz from t = 0 to `end`, the task starting at 0.8 s, the hand
// holding the object at the grasp pose X_OG; `object_at(t)` gives the object's pose.
template <typename F>
RolloutRecord Craft(const TaskSpec& task, const GraspCandidate& grasp, int particles, double end,
                    F object_at) {
  RolloutRecord r;
  r.task = task;
  r.grasp = grasp;
  r.num_particles = particles;
  r.task_start_time = 0.8;
  for (int i = 0; i * (1.0 / 30) <= end + 1e-9; ++i) {
    RolloutFrame f;
    f.t = i / 30.0;
    f.phase = f.t < 0.5         ? Phase::kSettle
              : f.t < 0.8       ? Phase::kClose
              : f.t < end - 0.5 ? Phase::kTask
                                : Phase::kHold;
    f.X_WO = object_at(f.t);
    f.X_WE = f.X_WO * grasp.X_OG;
    SetFates(&f, particles, 0, 0, 0);
    r.frames.push_back(f);
  }
  return r;
}

Pose At(const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return MakePose(p, q);
}

// --- pour ---

TEST(Success, PourPassesWithMostLiquidInTheTarget) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  SetFates(&r.frames.back(), 20, 250, 20, 10);
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_TRUE(s.success);
  EXPECT_TRUE(s.reasons.empty());
  ASSERT_NE(s.Find("in_target"), nullptr);
  EXPECT_NEAR(s.Find("in_target")->value, 250.0 / 300, 1e-12);
  EXPECT_NEAR(s.Find("spilled")->value, 0.1, 1e-12);  // exactly at the threshold passes
}

TEST(Success, PourFailsWhenTooMuchIsSpilled) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  SetFates(&r.frames.back(), 10, 220, 50, 20);
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "spilled 23.3 % > 10 %");
  EXPECT_TRUE(s.Find("in_target")->passed);  // 73 %
}

// The object leaves the hand at 3.1 s, in the middle of the pour: the liquid is still in flight.
TEST(Success, PourFailsWhenTheObjectDropsDuringThePour) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  for (RolloutFrame& f : r.frames) {
    if (f.t >= 3.0) SetFates(&f, 100, 150, 0, 0, 50);
    if (f.t >= 3.5) SetFates(&f, 0, 300, 0, 0);
  }
  r.status = RolloutStatus::kObjectDropped;
  r.drop_time = 3.1;
  r.message = "the object left the hand at t = 3.1 s";
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_GE(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "status object_dropped (the object left the hand at t = 3.1 s)");
}

// A complete pour (everything in the target and at rest at 3.5 s), then the object slips out
// at 4.2 s and lands in the target: the pour is judged when it was over, a success.
TEST(Success, PourSucceedsWhenTheObjectDropsAfterACompletePour) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  for (RolloutFrame& f : r.frames) {
    if (f.t >= 3.0) SetFates(&f, 100, 150, 0, 0, 50);
    if (f.t >= 3.5) SetFates(&f, 0, 300, 0, 0);
    if (f.t >= 4.3) SetFates(&f, 0, 240, 40, 20);  // the falling object splashes the target
  }
  r.status = RolloutStatus::kObjectDropped;
  r.drop_time = 4.2;
  r.message = "the object left the hand at t = 4.2 s";
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_TRUE(s.success) << s.reasons.front();
  EXPECT_NEAR(s.judged_at, 3.5, 1.0 / 30 + 1e-9);
  EXPECT_DOUBLE_EQ(s.Find("in_target")->value, 1.0);
  EXPECT_NE(s.Find("status")->text.find("after the pour was over"), std::string::npos);
}

// Liquid that spills after the pour is over (the source had stopped emptying and everything
// was at rest) is not the pour's: a status-ok rollout is judged then too.
TEST(Success, PourIsJudgedWhenTheSourceHasStoppedEmptyingAndTheLiquidRests) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  for (RolloutFrame& f : r.frames) {
    if (f.t >= 3.0) SetFates(&f, 100, 150, 0, 0, 50);
    if (f.t >= 3.4) SetFates(&f, 20, 270, 10, 0, 0);
  }
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_TRUE(s.success);
  EXPECT_NEAR(s.judged_at, 3.4, 1.0 / 30 + 1e-9);
  // a drop before any liquid left the source is a failure, whenever it happens
  RolloutRecord early = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                              [](double) { return Pose::Identity(); });
  early.status = RolloutStatus::kObjectDropped;
  early.drop_time = 2.0;
  EXPECT_FALSE(EvaluateSuccess(early, early.task, Mug()).success);
}

TEST(Success, RecordWithoutFramesFails) {
  RolloutRecord r;
  r.message = "nothing ran";
  const SuccessReport s = EvaluateSuccess(r, Task("pour"), Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "no frames (nothing ran)");
}

TEST(Success, RecordWithoutFramesFailsByItsStatus) {
  RolloutRecord r;
  r.status = RolloutStatus::kIntegratorFailed;
  r.message = "CVODE failed";
  const SuccessReport s = EvaluateSuccess(r, Task("pour"), Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "status integrator_failed (CVODE failed)");
}

// --- shake ---

// The object at 12 cm, shaking along y with amplitude `a` at 2 Hz from 1.25 s to 3.5 s of the task.
auto Shaking(double a) {
  return [a](double t) {
    const double s = t - 0.8;
    const double y = s > 1.0 && s < 3.75 ? a * std::sin(2 * M_PI * 2 * (s - 1.0)) : 0.0;
    return At(Eigen::Vector3d(0, y, s > 0 ? 0.12 : 0));
  };
}

TEST(Success, ShakePassesWithTheDemonstratedAmplitude) {
  const RolloutRecord r = Craft(Task("shake"), Grasp("blue_mug_handle"), 60, 5.55, Shaking(0.048));
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_TRUE(s.success) << (s.reasons.empty() ? "" : s.reasons[0]);
  EXPECT_NEAR(s.Find("amplitude_ratio")->value, 0.048 / 0.05, 0.01);
}

TEST(Success, ShakeFailsWithTooSmallAnOscillation) {
  const RolloutRecord r = Craft(Task("shake"), Grasp("blue_mug_handle"), 60, 5.55, Shaking(0.02));
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0].substr(0, 10), "amplitude ");
  EXPECT_NEAR(s.Find("amplitude_ratio")->value, 0.4, 0.01);  // 30 Hz frames sample the peaks
}

TEST(Success, ShakeFailsOnSlipAndSpill) {
  RolloutRecord r = Craft(Task("shake"), Grasp("blue_mug_handle"), 60, 5.55, Shaking(0.05));
  r.frames[150].in_hand_angle = 25 * kDeg;
  r.frames[151].in_hand_offset = 0.004;  // within 10 mm
  SetFates(&r.frames.back(), 54, 0, 6, 0);
  const SuccessReport s = EvaluateSuccess(r, r.task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 2u);
  EXPECT_EQ(s.reasons[0], "left the source 10 % > 5 %");
  EXPECT_EQ(s.reasons[1], "turned in the hand 25 deg > 10 deg");
  EXPECT_TRUE(s.Find("in_hand_offset")->passed);
}

// --- handover ---

// The mug lifted from the table to the handover position, turned by `tilt` at the end.
auto Handing(const Eigen::Vector3d& goal, double tilt) {
  return [goal, tilt](double t) {
    const double s = std::clamp((t - 0.8) / 2.2, 0.0, 1.0);
    return At(s * goal, Eigen::Quaterniond(Eigen::AngleAxisd(s * tilt, Eigen::Vector3d::UnitX())));
  };
}

TEST(Success, HandoverPassesUprightWithTheHandleFree) {
  const TaskSpec task = Task("handover");
  const RolloutRecord r =
      Craft(task, Grasp("blue_mug_body_top"), 100, 4.3, Handing(task.handover.p_WO_goal, 0));
  const SuccessReport s = EvaluateSuccess(r, task, Mug());
  EXPECT_TRUE(s.success) << (s.reasons.empty() ? "" : s.reasons[0]);
  // the pads close on the body (radius 4 cm) 3.5 cm from the handle's box; the palm is higher
  EXPECT_NEAR(s.Find("clearance")->value, 0.0375, 0.002);
}

TEST(Success, HandoverFailsTiltedOrFarFromThePose) {
  const TaskSpec task = Task("handover");
  const RolloutRecord r =
      Craft(task, Grasp("blue_mug_body_top"), 100, 4.3,
            Handing(task.handover.p_WO_goal + Eigen::Vector3d(0.1, 0, 0), 30 * kDeg));
  const SuccessReport s = EvaluateSuccess(r, task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 2u);
  EXPECT_EQ(s.reasons[0], "off the handover position 100 mm > 50 mm");
  EXPECT_EQ(s.reasons[1], "tilted 30 deg > 15 deg");
}

TEST(Success, HandoverFailsWhenTheHandIsOnTheHandle) {
  const TaskSpec task = Task("handover");
  const RolloutRecord r =
      Craft(task, Grasp("blue_mug_handle"), 100, 4.3, Handing(task.handover.p_WO_goal, 0));
  const SuccessReport s = EvaluateSuccess(r, task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "gripper to the handle 0 mm < 10 mm");
}

TEST(Success, HandoverFailsWhenTheObjectStillMovesInTheHandOrSpills) {
  const TaskSpec task = Task("handover");
  RolloutRecord r =
      Craft(task, Grasp("blue_mug_body_top"), 100, 4.3, Handing(task.handover.p_WO_goal, 0));
  // the object slides 5 mm down the pads during the last 0.3 s
  for (RolloutFrame& f : r.frames) {
    if (f.t > 4.0) f.X_WO.translation().z() -= 0.005 * (f.t - 4.0) / 0.3;
  }
  SetFates(&r.frames.back(), 99, 0, 1, 0);
  const SuccessReport s = EvaluateSuccess(r, task, Mug());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.reasons.size(), 2u);
  EXPECT_EQ(s.reasons[0], "moved in the hand at the end 5 mm > 2 mm");
  EXPECT_EQ(s.reasons[1], "left the source 1 % > 0 %");
}

// Without a handle the receiver takes the body from its base up to kReceiverGap below the band
// the robot holds (the handover G*).
TEST(Success, ReceiverOfAHandlelessCupIsTheBodyBelowTheRobotsBand) {
  const auto cup = LoadObject(kScenarios + "objects/cup.yaml");
  const ObjectPart part = CalcReceiverPart(*cup);
  EXPECT_EQ(part.name, "lower body");
  const ObjectPart* body = cup->spec.FindPart("body");
  ASSERT_NE(body, nullptr);
  const OrientedBox& g = cup->spec.GraspRegion("handover");
  EXPECT_NEAR(part.X_OP.translation().z() + part.half_size.z(),
              g.X_OB.translation().z() - g.half_size.z() - kReceiverGap, 1e-12);
  EXPECT_NEAR(part.X_OP.translation().z() - part.half_size.z(),
              body->X_OP.translation().z() - body->half_size.z(), 1e-12);  // same bottom
  EXPECT_GE(2 * part.half_size.z(), kMinReceiverHeight);
}

// Every catalogue object either has no handover G*, or some sampled grasp in its G*, closed on
// the object at rest, keeps the criterion's clearance to the receiver's part.
TEST(Success, EveryCatalogueHandoverGStarAdmitsAGraspClearOfTheReceiver) {
  const TaskSpec task = Task("handover");
  int with_region = 0;
  for (const std::string& file : ListObjectFiles(kScenarios + "objects")) {
    const auto object = LoadObject(file);
    const auto region = object->spec.grasp_region.find("handover");
    if (region == object->spec.grasp_region.end()) continue;
    ++with_region;
    CandidateOptions options;
    options.num_candidates = 60;
    options.max_surface_points =
        8000;  // the spoon is small: most of its surface points are refused
    const auto in_region =
        PruneToRegion(SampleAntipodalCandidates(*object, task, options, 1), region->second);
    double best = -1;
    const ObjectPart receiver = CalcReceiverPart(*object);
    for (const GraspCandidate& g : in_region) {
      const Pose X_WE = task.X_WO * g.X_OG;
      const physics::GripperGeometry gripper = CalcClosedGripper(
          *object, X_WE, task.X_WO, task.gripper, g.width > 0 ? g.width : task.gripper.max_opening);
      best = std::max(best, CalcClearance(gripper, receiver, task.X_WO));
    }
    EXPECT_GE(best, task.handover.min_clearance)
        << file << ": " << in_region.size() << " grasps in G*";
  }
  EXPECT_GE(with_region, 9);
}

TEST(Success, JsonHasTheVerdictReasonsAndMeasurements) {
  RolloutRecord r = Craft(Task("pour"), Grasp("blue_mug_handle"), 300, 5.3,
                          [](double) { return Pose::Identity(); });
  SetFates(&r.frames.back(), 10, 220, 50, 20);
  const std::string json = SuccessToJson(EvaluateSuccess(r, r.task, Mug()));
  EXPECT_NE(json.find("\"success\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("spilled 23.3 % > 10 %"), std::string::npos);
  EXPECT_NE(json.find("\"name\": \"in_target\""), std::string::npos);
}

// --- end to end: each task's policy from the demonstrated grasp and from a bad one ---

struct Runs {
  TaskRun run;
  physics::GripperGeometry last_gripper;
};

Runs RunWith(const std::string& task_name, const GraspCandidate& grasp,
             TaskSpec* override_task = nullptr) {
  const TaskSpec task = override_task ? *override_task : Task(task_name);
  Runs out;
  RolloutOptions options;
  options.observer = [&out](const SceneState& s) {
    if (s.has_gripper) out.last_gripper = s.gripper;
  };
  out.run = RunTask(Mug(), task, FitTaskPolicy(task), grasp, 1, options);
  return out;
}

// 150 particles: the pour criteria are fractions, and half the liquid halves the cost. With the
// object-frame policy the mug follows the demonstrated pour whatever the grasp: the flipped
// pinch pours too. The hand-frame policy turns the mug with the grasp: the flipped pinch spills.
TEST(Success, FlippedHandlePinchPoursInObjectModeAndSpillsInHandMode) {
  TaskSpec task = Task("pour");
  task.particles = 150;
  ASSERT_EQ(task.policy.frame, PolicyFrame::kObject);
  const Runs good = RunWith("pour", Grasp("blue_mug_handle"), &task);
  EXPECT_TRUE(good.run.success.success) << good.run.record.message;
  EXPECT_GE(good.run.success.Find("in_target")->value, 0.9);
  const Runs flipped = RunWith("pour", Grasp("blue_mug_handle_flipped"), &task);
  EXPECT_TRUE(flipped.run.success.success) << flipped.run.success.reasons.front();
  TaskSpec hand = task;
  hand.policy.frame = PolicyFrame::kHand;
  const Runs hand_good = RunWith("pour", Grasp("blue_mug_handle"), &hand);
  EXPECT_TRUE(hand_good.run.success.success);
  const Runs hand_flipped = RunWith("pour", Grasp("blue_mug_handle_flipped"), &hand);
  EXPECT_FALSE(hand_flipped.run.success.success);
  EXPECT_FALSE(hand_flipped.run.success.Find("spilled")->passed);
}

// A pinch of the handle 2 cm lower and turned 30° about the closing axis, a grasp the
// demonstration never used, still pours with the object-frame policy.
TEST(Success, OffDemonstrationHandleGraspPoursInObjectMode) {
  TaskSpec task = Task("pour");
  task.particles = 150;
  GraspCandidate grasp = Grasp("blue_mug_handle");
  grasp.id = "handle_low_turned";
  Pose X_GD = Pose::Identity();
  X_GD.translation() = Eigen::Vector3d(-0.012, 0, 0);
  X_GD.linear() = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  grasp.X_OG = grasp.X_OG * X_GD;
  const Runs run = RunWith("pour", grasp, &task);
  EXPECT_TRUE(run.run.success.success) << run.run.success.reasons.front();
  TaskSpec hand = task;
  hand.policy.frame = PolicyFrame::kHand;
  EXPECT_FALSE(RunWith("pour", grasp, &hand).run.success.success);
}

// In the physics: a rim pinch of the 46 g cup (a sampler candidate) pours all 258 particles
// into the target, then the cup slips out of the fingers on the way back (t = 3.75 s). The pour
// was over before it fell: a success, judged at the frame the liquid had come to rest.
TEST(Success, CupThatDropsAfterACompletePourIsASuccessfulPour) {
  const auto cup = LoadObject(kScenarios + "objects/cup.yaml");
  const TaskSpec task = WithFill(*cup, Task("pour"));
  ASSERT_EQ(task.particles, 258);
  GraspCandidate grasp;
  grasp.id = "s0191-0-3";
  grasp.X_OG = PoseFromXyzQxyzw((Vector7d() << 0.030000040705107266, 0.0243016090487818,
                                 0.08651526385708343, 0.9045886199423322, -0.33802606778602495,
                                 0.16316829609612987, 0.20207402929874563)
                                    .finished());
  grasp.width = 0.014042193854028863;
  const TaskRun run = RunTask(*cup, task, FitTaskPolicy(task), grasp, 1);
  ASSERT_EQ(run.record.status, RolloutStatus::kObjectDropped);
  EXPECT_TRUE(run.success.success) << run.success.reasons.front();
  EXPECT_LT(run.success.judged_at, run.record.drop_time);
  EXPECT_DOUBLE_EQ(run.success.Find("in_target")->value, 1.0);
}

TEST(Success, ShakePolicySucceedsFromTheHandlePinchAndFailsWithAWeakGrip) {
  const Runs good = RunWith("shake", Grasp("blue_mug_handle"));
  EXPECT_TRUE(good.run.success.success)
      << (good.run.success.reasons.empty() ? "" : good.run.success.reasons[0]);
  EXPECT_NEAR(good.run.success.Find("amplitude_ratio")->value, 1.0, 0.05);
  TaskSpec weak = Task("shake");
  weak.gripper.grip_force = 4;
  weak.gripper.friction = 0.3;
  const Runs bad = RunWith("shake", Grasp("blue_mug_handle"), &weak);
  EXPECT_FALSE(bad.run.success.success);
  EXPECT_FALSE(bad.run.success.Find("in_hand_angle")->passed);
}

TEST(Success, HandoverPolicySucceedsFromTheTopGraspAndFailsOnTheHandle) {
  const Runs good = RunWith("handover", Grasp("blue_mug_body_top"));
  EXPECT_TRUE(good.run.success.success)
      << (good.run.success.reasons.empty() ? "" : good.run.success.reasons[0]);
  // the pads rebuilt from the gripper parameters are where the physics put them
  const RolloutFrame& f = good.run.record.final_frame();
  const physics::GripperGeometry rebuilt =
      CalcClosedGripper(Mug(), f.X_WE, f.X_WO, good.run.record.task.gripper, 0.09);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(
        (rebuilt.X_W_pad[i].translation() - good.last_gripper.X_W_pad[i].translation()).norm(),
        1.5e-3);
  }
  EXPECT_LT((rebuilt.X_W_palm.translation() - good.last_gripper.X_W_palm.translation()).norm(),
            1e-6);
  EXPECT_TRUE(rebuilt.palm_half_extents.isApprox(good.last_gripper.palm_half_extents,
                                                 1e-6));  // Bullet is float
  // the handle pinch fails: the arm cannot carry the mug that way, and a floating hand carries
  // it upright to the pose (object frame) but holds the part the receiver takes
  const Runs bad = RunWith("handover", Grasp("blue_mug_handle"));
  EXPECT_FALSE(bad.run.success.success);
  TaskSpec floating = Task("handover");
  floating.arm_file.clear();
  const Runs bad_floating = RunWith("handover", Grasp("blue_mug_handle"), &floating);
  EXPECT_FALSE(bad_floating.run.success.success);
  ASSERT_NE(bad_floating.run.success.Find("clearance"), nullptr);
  EXPECT_FALSE(bad_floating.run.success.Find("clearance")->passed);
}

}  // namespace
}  // namespace sagat::scenarios
