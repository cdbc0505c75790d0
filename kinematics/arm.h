#pragma once
/// @file
/// A serial arm standing beside the table: its kinematics, joint limits, hand and base, and its
/// forward kinematics. Physics carries only the floating hand; this model (with reach.h)
/// decides whether a real arm could have carried the hand along its path.
///
/// Frames (monogram notation): W the world, B the arm's base, Jᵢ the frame of joint i
/// (i = 1..n), F the flange, E the sagat hand frame (origin between the pads, z_E the approach,
/// y_E the closing axis). The hand's pose in the world is
///
///     X_WE(q) = X_WB · X_BJ₁(q₁) · X_J₁J₂(q₂) ⋯ X_Jₙ₋₁Jₙ(qₙ) · X_JₙF · X_FE,
///
/// with each joint step in the modified Denavit–Hartenberg convention (Craig 1989), the one
/// Franka publishes for the Panda:
///
///     X_Jᵢ₋₁Jᵢ(qᵢ) = RotX(αᵢ) · TransX(aᵢ) · RotZ(qᵢ) · TransZ(dᵢ),    X_JₙF = TransZ(d_F),
///
/// (J₀ = B). Joint i turns about z_Jᵢ, within [lowerᵢ, upperᵢ].

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"

namespace sagat::kinematics {

/// One revolute joint in the modified DH convention: the step from the previous joint's frame
/// (or the base) to this joint's frame is RotX(alpha) · TransX(a) · RotZ(q) · TransZ(d).
struct ArmJoint {
  std::string name;  ///< e.g. "panda_joint1"
  double a = 0;      ///< m, along x of the previous frame
  double d = 0;      ///< m, along this joint's z
  double alpha = 0;  ///< rad, about x of the previous frame
  double lower = 0;  ///< rad, lowest joint position
  double upper = 0;  ///< rad, highest joint position
};

/// Everything an arm file holds; plain data, validated by ArmModel.
struct ArmParameters {
  std::string name;              ///< e.g. "panda"
  std::vector<ArmJoint> joints;  ///< base to tip (at least one)
  double flange_d = 0;           ///< m, X_JₙF = TransZ(flange_d)
  Pose X_FE = Pose::Identity();  ///< the hand frame E in the flange frame F
  Pose X_WB = Pose::Identity();  ///< the arm's base in the world
  /// The home posture (rad, one per joint, within the limits): the first seed of a path's first
  /// sample, and the centre of the seeds around it (see CheckPathReachable).
  Eigen::VectorXd q_home;
};

/// A validated, immutable arm. Value type (copyable and movable); holds no solver state, so it
/// is safe to share read-only between threads.
class ArmModel {
 public:
  /// @throws InputError if there are no joints, a value is not finite, a joint's limits are
  ///   empty (lower ≥ upper), a name is empty or repeated, or q_home has the wrong size or lies
  ///   outside the limits.
  explicit ArmModel(ArmParameters parameters);

  int num_joints() const { return static_cast<int>(parameters_.joints.size()); }
  const std::string& name() const { return parameters_.name; }
  const std::vector<ArmJoint>& joints() const { return parameters_.joints; }
  const std::string& joint_name(int i) const { return parameters_.joints.at(i).name; }
  /// Lowest and highest joint positions (rad, dim num_joints()).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  double flange_d() const { return parameters_.flange_d; }
  const Pose& X_FE() const { return parameters_.X_FE; }
  const Pose& X_WB() const { return parameters_.X_WB; }
  const Eigen::VectorXd& q_home() const { return parameters_.q_home; }
  const ArmParameters& parameters() const { return parameters_; }

  /// The same arm standing at another base pose X_WB.
  ArmModel WithBase(const Pose& X_WB) const;

 private:
  ArmParameters parameters_;
};

/// The hand's pose X_WE at joint positions q (rad, dim arm.num_joints()); limits are not
/// checked.
/// @throws InputError if q has the wrong size or is not finite.
Pose CalcForwardKinematics(const ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& q);

/// The frames along the arm at q, in the world: X_WB, X_WJ₁ … X_WJₙ, X_WF, X_WE
/// (num_joints() + 3 poses), for drawing the links between them.
/// @throws InputError if q has the wrong size or is not finite.
std::vector<Pose> CalcArmFrames(const ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace sagat::kinematics
