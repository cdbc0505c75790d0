#pragma once
// The arm as an orocos KDL chain from its base B to the hand E, with the KDL solvers that
// CheckPathReachable uses. KDL types stay in this header and its source.

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv_givens.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "sagat/common/pose.h"
#include "sagat/kinematics/arm.h"

namespace sagat::kinematics::internal {

// How hard KdlArm's solvers try, and when a solution counts.
struct KdlSettings {
  int max_iterations = 100;             // per solve
  int quick_iterations = 10;            // the first limited attempt near a good seed
  int seed_iterations = 30;             // each solve from a seed of the first sample
  double position_tolerance = 1e-4;     // m
  double orientation_tolerance = 1e-4;  // rad
};

// The KDL chain of an arm (B to E: a fixed segment, then one segment per joint whose tip
// carries the next joint's offsets, the last one the flange and the hand) and its solvers.
// Not copyable or movable: KDL's solvers keep references to the chain. Not thread-safe: each
// call of CheckPathReachable builds its own.
class KdlArm {
 public:
  KdlArm(const ArmModel& arm, const KdlSettings& settings);
  KdlArm(const KdlArm&) = delete;
  KdlArm& operator=(const KdlArm&) = delete;

  // Sets the goal X_BE (the hand in the base frame) for the solves that follow.
  void SetGoal(const Pose& X_BE);

  // Solves the goal from `seed` ignoring the limits (Levenberg–Marquardt,
  // ChainIkSolverPos_LMA) into *q. `from_seed` caps the iterations at seed_iterations.
  void SolveFree(const Eigen::VectorXd& seed, bool from_seed, Eigen::VectorXd* q);

  // Solves the goal from `seed` within the limits into *q, with KDL's joint-limited
  // Newton–Raphson solver (ChainIkSolverPos_NR_JL, every iterate clamped to the limits):
  //  1. quick_iterations steps from the Jacobian's pseudo-inverse by Givens rotations
  //     (ChainIkSolverVel_pinv_givens, 3-4 times faster than the Householder one): enough near
  //     a seed from the previous sample;
  //  2. if that stalls with joints at their limits, those joints are locked (zero joint-space
  //     weight in the weighted damped least-squares step, ChainIkSolverVel_wdls) and the rest
  //     solved: clamping alone converges only linearly there, so a path along a limit would
  //     cost a hundred iterations a sample;
  //  3. failing that, the plain limited solver runs on to max_iterations.
  // `from_seed` instead runs step 1 alone, with seed_iterations. Returns true if *q is within
  // the tolerances (and, by construction, within the limits).
  bool SolveLimited(const Eigen::VectorXd& seed, bool from_seed, Eigen::VectorXd* q);

  // The hand's distance from the goal at q: position (m) and rotation angle (rad).
  void Residual(const Eigen::VectorXd& q, double* position_error, double* orientation_error);
  // True if the hand at q is within the tolerances of the goal.
  bool WithinTolerance(const Eigen::VectorXd& q);

 private:
  static KDL::Chain BuildChain(const ArmModel& arm);
  bool Run(KDL::ChainIkSolverPos_NR_JL* solver, const Eigen::VectorXd& seed, Eigen::VectorXd* q);

  int num_joints_;
  KdlSettings settings_;
  KDL::Chain chain_;
  KDL::JntArray lower_, upper_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainIkSolverVel_pinv_givens pinv_;
  KDL::ChainIkSolverVel_wdls weighted_;
  KDL::ChainIkSolverPos_NR_JL quick_, from_seed_, patient_, locked_;
  KDL::ChainIkSolverPos_LMA free_, free_from_seed_;
  // scratch for the solves
  KDL::Frame goal_, frame_;
  KDL::JntArray seed_, out_;
  Eigen::MatrixXd weights_;
};

// KDL's frame for an Eigen pose, and back.
KDL::Frame ToKdl(const Pose& X);
Pose FromKdl(const KDL::Frame& F);

}  // namespace sagat::kinematics::internal
