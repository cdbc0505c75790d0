// The Panda arm file, its forward kinematics against hand-computed poses, and path reachability:
// round trips, the taught demonstrations, a wrist past its limit, a pose out of reach,
// continuity, determinism and bad input.
#include "sagat/kinematics/arm.h"

#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/kinematics/arm_file.h"
#include "sagat/kinematics/reach.h"

namespace sagat::kinematics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate = 240.0;  // Hz, the control rate

const std::string kPanda = std::string(SAGAT_SOURCE_DIR) + "/scenarios/robots/panda.yaml";

const ArmModel& Panda() {
  static const ArmModel arm = LoadArmModel(kPanda);
  return arm;
}

Pose MakeTestPose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// The hand pointing straight down (z_E = −z_W), closing along the world's y.
Eigen::Matrix3d TopDown() { return Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix(); }

// A path sampled at the control rate: X(s) for s = t / duration in [0, 1].
template <typename PoseAt>
void SamplePath(double duration, PoseAt pose_at, std::vector<double>* times,
                std::vector<Pose>* poses) {
  const int n = static_cast<int>(std::round(duration * kRate));
  for (int k = 0; k <= n; ++k) {
    times->push_back(k / kRate);
    poses->push_back(pose_at(static_cast<double>(k) / n));
  }
}

void ExpectPoseNear(const Pose& expected, const Pose& actual, double position_tolerance,
                    double angle_tolerance) {
  EXPECT_LE((expected.translation() - actual.translation()).norm(), position_tolerance)
      << "expected " << expected.translation().transpose() << ", got "
      << actual.translation().transpose();
  const Eigen::Quaterniond a(expected.linear()), b(actual.linear());
  EXPECT_LE(AngleBetween(a, b), angle_tolerance);
}

void ExpectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

std::string LoadError(const std::string& path) {
  try {
    LoadArmModel(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmFile, PandaHasSevenLimitedJoints) {
  const ArmModel& arm = Panda();
  ASSERT_EQ(arm.num_joints(), 7);
  EXPECT_EQ(arm.name(), "panda");
  EXPECT_EQ(arm.joint_name(0), "panda_joint1");
  EXPECT_EQ(arm.joint_name(6), "panda_joint7");
  EXPECT_DOUBLE_EQ(arm.lower_limits()[3], -3.0718);
  EXPECT_DOUBLE_EQ(arm.upper_limits()[5], 3.7525);
  EXPECT_DOUBLE_EQ(arm.flange_d(), 0.107);
  EXPECT_NEAR(arm.X_FE().translation().z(), 0.1034, 1e-15);
  EXPECT_NEAR(arm.X_WB().translation().x(), -0.45, 1e-15);
}

// q = 0: the arm stands straight up, every offset adds along the base's x or z, and the
// hand points down turned by −45° about the flange: p_BE = (a₄ + a₅ + a₇, 0, d₁ + d₃ + d₅ −
// d_F − 0.1034) = (0.088, 0, 0.8226), R_BE = RotX(π) · RotZ(−π/4).
TEST(ForwardKinematics, ZeroPostureByHand) {
  const ArmModel& arm = Panda();
  const Pose X_WE = CalcForwardKinematics(arm, Eigen::VectorXd::Zero(7));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix() *
                            Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ()).matrix();
  const Pose expected = arm.X_WB() * MakeTestPose({0.088, 0, 0.8226}, R);
  ExpectPoseNear(expected, X_WE, 1e-12, 1e-12);
}

// The home ("ready") posture q = (0, −π/4, 0, −3π/4, 0, π/2, π/4) is planar in the base's x–z
// plane. With r = 1/√2: the upper arm leans back by π/4 (0.316 along (−r, r)), the elbow
// offset 0.0825 points along (r, r); after joint 4 the forearm is horizontal (q₂ − q₄ = π/2):
// −0.0825 along −z, then 0.384 along +x; joint 6 turns the wrist down (q₂ − q₄ − q₆ = 0):
// 0.088 along +x, then the flange 0.107 and the hand 0.1034 along −z. So
//   x = 0.384 + 0.088 + (0.0825 − 0.316) r = 0.30689,
//   z = 0.333 + (0.316 + 0.0825) r + 0.0825 − 0.107 − 0.1034 = 0.48689,
// and R_BE = RotX(π): the hand points down, closing along the base's y (Franka's published
// ready pose with the Franka Hand: 0.307, 0, 0.487).
TEST(ForwardKinematics, HomePostureByHand) {
  const ArmModel& arm = Panda();
  const double r = std::sqrt(0.5);
  const Eigen::Vector3d p(0.384 + 0.088 + (0.0825 - 0.316) * r, 0,
                          0.333 + (0.316 + 0.0825) * r + 0.0825 - 0.107 - 0.1034);
  const Pose expected = arm.X_WB() * MakeTestPose(p, TopDown());
  ExpectPoseNear(expected, CalcForwardKinematics(arm, arm.q_home()), 1e-12, 1e-12);
  EXPECT_NEAR(p.x(), 0.30689, 1e-5);
  EXPECT_NEAR(p.z(), 0.48689, 1e-5);
}

TEST(ForwardKinematics, FramesEndAtTheHand) {
  const ArmModel& arm = Panda();
  const std::vector<Pose> frames = CalcArmFrames(arm, arm.q_home());
  ASSERT_EQ(frames.size(), 10u);  // base, 7 joints, flange, hand
  EXPECT_TRUE(frames.front().isApprox(arm.X_WB()));
  EXPECT_TRUE(frames.back().isApprox(CalcForwardKinematics(arm, arm.q_home())));
  // the flange sits 0.1034 m behind the hand, along the approach
  const Eigen::Vector3d d = frames.back().translation() - frames[8].translation();
  EXPECT_NEAR(d.norm(), 0.1034, 1e-12);
}

// FK(IK(X)) == X within 0.1 mm and 0.01°, for hand poses of postures across the joint box.
TEST(Reach, InverseKinematicsRoundTrip) {
  const ArmModel& arm = Panda();
  const Eigen::VectorXd lower = arm.lower_limits(), upper = arm.upper_limits();
  const double fractions[][7] = {{0.5, 0.6, 0.5, 0.5, 0.5, 0.5, 0.5},
                                 {0.3, 0.7, 0.6, 0.4, 0.2, 0.6, 0.8},
                                 {0.7, 0.4, 0.3, 0.7, 0.6, 0.3, 0.2},
                                 {0.55, 0.8, 0.45, 0.25, 0.7, 0.45, 0.65}};
  for (const auto& f : fractions) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = lower[i] + f[i] * (upper[i] - lower[i]);
    const Pose X_WE = CalcForwardKinematics(arm, q);
    const ReachResult result = CheckPoseReachable(arm, X_WE);
    ASSERT_TRUE(result.reachable) << result.message;
    ASSERT_EQ(result.q.cols(), 1);
    const Eigen::VectorXd solved = result.q.col(0);
    EXPECT_TRUE((solved.array() >= lower.array()).all() && (solved.array() <= upper.array()).all());
    ExpectPoseNear(X_WE, CalcForwardKinematics(arm, solved), 1e-4, 0.01 * kPi / 180);
  }
}

TEST(Reach, TopDownGraspOverTheObject) {
  const ArmModel& arm = Panda();
  const Pose X_WE = MakeTestPose({0, 0, 0.1}, TopDown());
  const ReachResult result = CheckPoseReachable(arm, X_WE);
  ASSERT_TRUE(result.reachable) << result.message;
  EXPECT_EQ(result.status, ReachStatus::kReachable);
  EXPECT_EQ(result.message, "reachable");
  EXPECT_TRUE(std::isnan(result.first_failure_time));
  ExpectPoseNear(X_WE, CalcForwardKinematics(arm, result.q.col(0)), 1e-4, 0.01 * kPi / 180);
}

// The hand spins about its approach axis by 2π over a top-down grasp: joint 7 spans 5.79 rad,
// and the rest of the arm cannot make up the difference.
TEST(Reach, WristSpinPastJoint7Limit) {
  const ArmModel& arm = Panda();
  std::vector<double> times;
  std::vector<Pose> poses;
  const Pose X0 = MakeTestPose({0, 0, 0.1}, TopDown());
  SamplePath(
      4.0,
      [&](double s) { return Pose(X0 * Eigen::AngleAxisd(2 * kPi * s, Eigen::Vector3d::UnitZ())); },
      &times, &poses);
  const ReachResult result = CheckPathReachable(arm, times, poses);
  EXPECT_FALSE(result.reachable);
  EXPECT_EQ(result.status, ReachStatus::kJointLimit);
  EXPECT_EQ(result.joint, 6);
  EXPECT_EQ(result.joint_name, "panda_joint7");
  EXPECT_GT(result.first_failure_time, 0.5);
  EXPECT_LT(result.first_failure_time, 4.0);
  EXPECT_GT(std::abs(result.joint_value), 2.8973);
  EXPECT_EQ(std::abs(result.joint_bound), 2.8973);
  ExpectContains(result.message, "unreachable at t = ");
  ExpectContains(result.message, "panda_joint7 past its limit");
  // the samples solved before the failure
  EXPECT_EQ(result.q.cols(), result.failure_sample);
  EXPECT_GT(result.failure_sample, 0);
}

TEST(Reach, FarPointOutOfReach) {
  const ArmModel& arm = Panda();
  // 1.5 m ahead of the base, at the shoulder's height
  const Pose X_WE = arm.X_WB() * MakeTestPose({1.5, 0, 0.333}, TopDown());
  const ReachResult result = CheckPoseReachable(arm, X_WE);
  EXPECT_FALSE(result.reachable);
  EXPECT_EQ(result.status, ReachStatus::kOutOfReach);
  EXPECT_EQ(result.first_failure_time, 0.0);
  EXPECT_EQ(result.joint, -1);
  EXPECT_GT(result.position_error, 0.4);
  ExpectContains(result.message, "unreachable at t = 0.000 s: out of reach");
  EXPECT_EQ(result.q.cols(), 0);
}

// A smooth lift with a quarter turn about the approach gives a joint path that moves a little
// at each sample and puts the hand where asked at every sample.
TEST(Reach, ContinuousPathGivesContinuousJoints) {
  const ArmModel& arm = Panda();
  std::vector<double> times;
  std::vector<Pose> poses;
  const Pose X0 = MakeTestPose({0, 0, 0.1}, TopDown());
  SamplePath(
      3.0,
      [&](double s) {
        const double w = 0.5 - 0.5 * std::cos(kPi * s);  // smooth start and stop
        Pose X = X0 * Eigen::AngleAxisd(0.5 * kPi * w, Eigen::Vector3d::UnitZ());
        X.translation() += Eigen::Vector3d(-0.1 * w, 0.15 * w, 0.25 * w);
        return X;
      },
      &times, &poses);
  const ReachResult result = CheckPathReachable(arm, times, poses);
  ASSERT_TRUE(result.reachable) << result.message;
  ASSERT_EQ(result.q.cols(), static_cast<int>(times.size()));
  double largest_step = 0;
  for (int k = 1; k < result.q.cols(); ++k) {
    largest_step =
        std::max(largest_step, (result.q.col(k) - result.q.col(k - 1)).cwiseAbs().maxCoeff());
  }
  // the hand moves at most ~0.7 rad/s and 0.25 m/s: a few mrad per sample, far from a jump
  EXPECT_LT(largest_step, 0.01);
  EXPECT_LE(result.max_speed_used, ReachOptions().max_joint_speed);
  for (int k = 0; k < result.q.cols(); k += 37) {
    ExpectPoseNear(poses[k], CalcForwardKinematics(arm, result.q.col(k)), 1e-4, 0.01 * kPi / 180);
  }
}

// The hand turns a quarter turn about its approach between two samples: within the limits,
// but joint 7 would have to move 1.6 rad in 1/240 s.
TEST(Reach, JumpBetweenSamplesIsDiscontinuous) {
  const ArmModel& arm = Panda();
  std::vector<double> times;
  std::vector<Pose> poses;
  const Pose X0 = MakeTestPose({0, 0, 0.1}, TopDown());
  SamplePath(
      1.0,
      [&](double s) {
        return s < 0.5 ? X0 : Pose(X0 * Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitZ()));
      },
      &times, &poses);
  const ReachResult result = CheckPathReachable(arm, times, poses);
  EXPECT_FALSE(result.reachable);
  EXPECT_EQ(result.status, ReachStatus::kDiscontinuous) << result.message;
  EXPECT_EQ(result.joint_name, "panda_joint7");
  EXPECT_EQ(result.failure_sample, 120);
  EXPECT_GT(result.first_failure_time, times[119]);
  EXPECT_LE(result.first_failure_time, times[120]);
  EXPECT_GT(result.joint_value, result.joint_bound);
  ExpectContains(result.message, "panda_joint7 would move at");
}

// The shipped demonstrations (world-frame hand paths), at the control rate, are within the
// Panda's reach from its base on the table's edge.
TEST(Reach, TaughtDemonstrationsAreReachable) {
  const ArmModel& arm = Panda();
  for (const char* task : {"pour", "shake", "handover"}) {
    const PoseTrajectory demo =
        ReadTrajectoryCsv(std::string(SAGAT_SOURCE_DIR) + "/scenarios/demos/" + task + ".csv");
    std::vector<double> times;
    std::vector<Pose> poses;
    SamplePath(
        demo.duration(),
        [&](double s) { return demo.Sample(demo.start_time() + s * demo.duration()); }, &times,
        &poses);
    const ReachResult result = CheckPathReachable(arm, times, poses);
    EXPECT_TRUE(result.reachable) << task << ": " << result.message;
  }
}

// Twice, and on two threads at once: bit-identical joint paths and messages.
TEST(Reach, Deterministic) {
  const ArmModel& arm = Panda();
  std::vector<double> times;
  std::vector<Pose> poses;
  const Pose X0 = MakeTestPose({0, 0, 0.1}, TopDown());
  SamplePath(
      2.0,
      [&](double s) { return Pose(X0 * Eigen::AngleAxisd(2 * kPi * s, Eigen::Vector3d::UnitZ())); },
      &times, &poses);
  const ReachResult a = CheckPathReachable(arm, times, poses);
  const ReachResult b = CheckPathReachable(arm, times, poses);
  ReachResult c, d;
  std::thread first([&] { c = CheckPathReachable(arm, times, poses); });
  std::thread second([&] { d = CheckPathReachable(arm, times, poses); });
  first.join();
  second.join();
  for (const ReachResult* other :
       {&b, static_cast<const ReachResult*>(&c), static_cast<const ReachResult*>(&d)}) {
    EXPECT_EQ(a.message, other->message);
    EXPECT_EQ(a.first_failure_time, other->first_failure_time);
    EXPECT_EQ(a.joint_value, other->joint_value);
    ASSERT_EQ(a.q.cols(), other->q.cols());
    EXPECT_TRUE(a.q == other->q);
  }
}

TEST(Reach, RefusesBadPaths) {
  const ArmModel& arm = Panda();
  const Pose X = MakeTestPose({0, 0, 0.1}, TopDown());
  auto error_of = [&](const std::vector<double>& times, const std::vector<Pose>& poses,
                      const ReachOptions& options) {
    try {
      CheckPathReachable(arm, times, poses, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ExpectContains(error_of({}, {}, {}), "at least one sample");
  ExpectContains(error_of({0.0, 0.1}, {X}, {}), "2 times but 1 poses");
  ExpectContains(error_of({0.0, 0.0}, {X, X}, {}), "times must increase");
  ReachOptions bad;
  bad.max_joint_speed = 0;
  ExpectContains(error_of({0.0}, {X}, bad), "max_joint_speed must be positive");
}

// A valid arm file with one line replaced.
std::string WriteArm(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kPanda);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!from.empty()) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ArmFile, ErrorsNameFileFieldAndValue) {
  EXPECT_EQ(LoadError(WriteArm("arm_valid.yaml", "", "")), "");
  ExpectContains(LoadError("/nonexistent/arm.yaml"), "/nonexistent/arm.yaml: no such file");
  std::string path = WriteArm("arm_convention.yaml", "convention: modified_dh", "convention: dh");
  ExpectContains(LoadError(path), path + ": field 'convention': expected 'modified_dh', got 'dh'");
  path = WriteArm("arm_limits.yaml", "lower: -3.0718, upper: -0.0698", "lower: -3.0718, upper: -4");
  ExpectContains(LoadError(path), path + ": field 'joints[3].upper': must exceed lower");
  path = WriteArm("arm_number.yaml", "d: 0.316", "d: far");
  ExpectContains(LoadError(path), path + ": field 'joints[2].d': expected a number, got 'far'");
  path = WriteArm("arm_home.yaml", "[0.0, -0.7853981633974483, 0.0, -2.356194490192345",
                  "[0.0, -0.7853981633974483, 0.0, 0.5");
  ExpectContains(LoadError(path), path + ": field 'home': arm 'panda': panda_joint4 = 0.5 rad");
  path = WriteArm("arm_unknown.yaml", "flange: {d: 0.107}", "flange: {d: 0.107}\ntool: 1");
  ExpectContains(LoadError(path), path + ": field 'tool': unknown field");
  path = WriteArm("arm_quaternion.yaml", "orientation: [0.0, 0.0, 0.0, 1.0]",
                  "orientation: [0.0, 0.0, 0.0, 2.0]");
  ExpectContains(LoadError(path), path + ": field 'base.orientation'");
}

}  // namespace
}  // namespace sagat::kinematics
