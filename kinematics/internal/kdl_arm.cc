#include "sagat/kinematics/internal/kdl_arm.h"

#include <cmath>

#include <kdl/segment.hpp>

namespace sagat::kinematics::internal {

KDL::Frame ToKdl(const Pose& X) {
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d p = X.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Pose FromKdl(const KDL::Frame& F) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p(r);
  }
  return X;
}

KDL::Chain KdlArm::BuildChain(const ArmModel& arm) {
  // each joint's modified DH step RotX(α) · TransX(a) · RotZ(q) · TransZ(d) splits at the joint:
  // the part before RotZ(q) closes the previous segment, TransZ(d) opens this one's tip
  KDL::Chain chain;
  const std::vector<ArmJoint>& joints = arm.joints();
  auto before_joint = [](const ArmJoint& j) {
    return KDL::Frame(KDL::Rotation::RotX(j.alpha)) * KDL::Frame(KDL::Vector(j.a, 0, 0));
  };
  chain.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), before_joint(joints[0])));
  for (size_t i = 0; i < joints.size(); ++i) {
    KDL::Frame tip(KDL::Vector(0, 0, joints[i].d));
    if (i + 1 < joints.size()) {
      tip = tip * before_joint(joints[i + 1]);
    } else {
      // the last joint carries the flange and the hand
      tip = tip * KDL::Frame(KDL::Vector(0, 0, arm.flange_d())) * ToKdl(arm.X_FE());
    }
    chain.addSegment(
        KDL::Segment(joints[i].name, KDL::Joint(joints[i].name, KDL::Joint::RotZ), tip));
  }
  return chain;
}

KdlArm::KdlArm(const ArmModel& arm, const KdlSettings& settings)
    : num_joints_(arm.num_joints()),
      settings_(settings),
      chain_(BuildChain(arm)),
      lower_(num_joints_),
      upper_(num_joints_),
      fk_(chain_),
      pinv_(chain_),
      weighted_(chain_),
      // KDL's own stopping tolerance: a tenth of the acceptance tolerances
      quick_(chain_, fk_, pinv_, settings.quick_iterations,
             0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance)),
      from_seed_(chain_, fk_, pinv_, settings.seed_iterations,
                 0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance)),
      patient_(chain_, fk_, pinv_, settings.max_iterations,
               0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance)),
      locked_(chain_, fk_, weighted_, settings.max_iterations,
              0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance)),
      free_(chain_, Eigen::Matrix<double, 6, 1>::Ones(),
            0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance),
            settings.max_iterations),
      free_from_seed_(chain_, Eigen::Matrix<double, 6, 1>::Ones(),
                      0.1 * std::min(settings.position_tolerance, settings.orientation_tolerance),
                      settings.seed_iterations),
      seed_(num_joints_),
      out_(num_joints_),
      weights_(Eigen::MatrixXd::Identity(num_joints_, num_joints_)) {
  lower_.data = arm.lower_limits();
  upper_.data = arm.upper_limits();
  for (KDL::ChainIkSolverPos_NR_JL* s : {&quick_, &from_seed_, &patient_, &locked_}) {
    s->setJointLimits(lower_, upper_);
  }
}

void KdlArm::SetGoal(const Pose& X_BE) { goal_ = ToKdl(X_BE); }

void KdlArm::SolveFree(const Eigen::VectorXd& seed, bool from_seed, Eigen::VectorXd* q) {
  seed_.data = seed;
  (from_seed ? free_from_seed_ : free_).CartToJnt(seed_, goal_, out_);
  *q = out_.data;
}

bool KdlArm::Run(KDL::ChainIkSolverPos_NR_JL* solver, const Eigen::VectorXd& seed,
                 Eigen::VectorXd* q) {
  seed_.data = seed;
  solver->CartToJnt(seed_, goal_, out_);
  *q = out_.data;
  return WithinTolerance(*q);
}

bool KdlArm::SolveLimited(const Eigen::VectorXd& seed, bool from_seed, Eigen::VectorXd* q) {
  if (from_seed) return Run(&from_seed_, seed, q);
  // a few steps: enough from the previous sample's solution
  if (Run(&quick_, seed, q)) return true;
  // stalled against limits: lock the joints at them and solve the rest
  bool any_locked = false;
  for (int i = 0; i < num_joints_; ++i) {
    const bool at_limit = (*q)[i] <= lower_(i) || (*q)[i] >= upper_(i);
    weights_(i, i) = at_limit ? 0.0 : 1.0;
    any_locked = any_locked || at_limit;
  }
  if (any_locked) {
    weighted_.setWeightJS(weights_);
    const Eigen::VectorXd start = *q;
    if (Run(&locked_, start, q)) return true;
  }
  // otherwise keep going with every joint free
  return Run(&patient_, seed, q);
}

void KdlArm::Residual(const Eigen::VectorXd& q, double* position_error, double* orientation_error) {
  seed_.data = q;
  fk_.JntToCart(seed_, frame_);
  *position_error = (frame_.p - goal_.p).Norm();
  // the angle of R_goalᵀ · R, through its quaternion (accurate for small angles)
  const KDL::Rotation R = goal_.M.Inverse() * frame_.M;
  double x, y, z, w;
  R.GetQuaternion(x, y, z, w);
  *orientation_error = 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
}

bool KdlArm::WithinTolerance(const Eigen::VectorXd& q) {
  double p = 0, r = 0;
  Residual(q, &p, &r);
  return p <= settings_.position_tolerance && r <= settings_.orientation_tolerance;
}

}  // namespace sagat::kinematics::internal
